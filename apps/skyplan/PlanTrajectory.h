#pragma once
// skyplan plan --trajectory: the vehicle limits from [vehicle] and the command line, and the
// trajectory's text and JSON (docs/formats.md, "skyplan plan --trajectory").
#include "skyplan/config/ConfigFile.h"
#include "skyplan/trajectory/Trajectory.h"

#include <boost/program_options.hpp>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <string>

namespace skyplan_app {

/// The command-line overrides of [vehicle]'s limits: --max-speed, --max-accel, --max-climb,
/// --max-descent (text, parsed by applyLimitOverrides).
struct LimitOverrides {
  std::string speed, accel, climb, descent;

  void addOptions(boost::program_options::options_description& opts) {
    namespace po = boost::program_options;
    opts.add_options()("trajectory",
                       "also make the flyable trajectory of the path under the [vehicle] limits "
                       "(corners blended within 2 m, checked against the map at uav_radius): "
                       "duration, peak speed, acceleration, climb and descent, buffer cost; with "
                       "--json a 'trajectory' object with its samples every 0.1 s")(
        "max-speed", po::value(&speed), "m/s > 0, overrides [vehicle] max_speed (default 10)")(
        "max-accel", po::value(&accel), "m/s^2 > 0, overrides [vehicle] max_accel (default 2.5)")(
        "max-climb", po::value(&climb), "m/s > 0, overrides [vehicle] max_climb (default 3)")(
        "max-descent", po::value(&descent), "m/s > 0, overrides [vehicle] max_descent (default 2)");
  }

  /// Applies the given overrides; false (and the message) for a value that is not finite > 0.
  bool apply(const boost::program_options::variables_map& vm, skyplan::VehicleConfig& v,
             std::string& error) const {
    const struct {
      const char* name;
      const std::string& text;
      double& field;
      const char* unit;
    } items[] = {{"max-speed", speed, v.max_speed, "m/s"},
                 {"max-accel", accel, v.max_accel, "m/s^2"},
                 {"max-climb", climb, v.max_climb, "m/s"},
                 {"max-descent", descent, v.max_descent, "m/s"}};
    for (const auto& it : items) {
      if (!vm.count(it.name)) continue;
      double d = 0.0;
      if (!skyplan::parseFiniteDouble(it.text, d) || !(d > 0.0)) {
        error = std::string("--") + it.name + " must be a finite number > 0 (" + it.unit +
                "), got '" + it.text + "'";
        return false;
      }
      it.field = d;
    }
    return true;
  }
};

inline nlohmann::json trajectoryJson(const skyplan::Trajectory& tr, const skyplan::VehicleLimits& l) {
  nlohmann::json j;
  j["duration"] = tr.duration;
  j["length"] = tr.length;
  j["max_speed"] = tr.max_speed;
  j["max_accel"] = tr.max_accel;
  j["max_climb"] = tr.max_climb;
  j["max_descent"] = tr.max_descent;
  j["buffer_cost"] = tr.buffer_cost;
  j["collision_free"] = tr.collision_free;
  j["limits"] = {{"max_speed", l.max_speed},     {"max_accel", l.max_accel},
                 {"max_climb", l.max_climb},     {"max_descent", l.max_descent},
                 {"uav_radius", l.uav_radius}};
  j["waypoint_times"] = tr.waypoint_times;
  j["waypoint_deviations"] = tr.waypoint_deviations;
  j["leg_speeds"] = tr.leg_speeds;
  nlohmann::json samples = nlohmann::json::array();
  for (const auto& s : tr.samples)
    samples.push_back({{"t", s.t},
                       {"x", s.position.x()}, {"y", s.position.y()}, {"z", s.position.z()},
                       {"vx", s.velocity.x()}, {"vy", s.velocity.y()}, {"vz", s.velocity.z()},
                       {"ax", s.acceleration.x()}, {"ay", s.acceleration.y()},
                       {"az", s.acceleration.z()}});
  j["samples"] = std::move(samples);
  return j;
}

inline void printTrajectory(const skyplan::Trajectory& tr, const skyplan::VehicleLimits& l) {
  std::printf("  trajectory: %.3f s over %.3f m (limits %g m/s, %g m/s^2, climb %g m/s, descent "
              "%g m/s)\n",
              tr.duration, tr.length, l.max_speed, l.max_accel, l.max_climb, l.max_descent);
  std::printf("    peak speed %.3f m/s, acceleration %.3f m/s^2, climb %.3f m/s, descent %.3f m/s\n",
              tr.max_speed, tr.max_accel, tr.max_climb, tr.max_descent);
  std::printf("    buffer cost %.4f, %s at uav_radius %g m, %zu samples\n", tr.buffer_cost,
              tr.collision_free ? "collision free" : "NOT collision free", l.uav_radius,
              tr.samples.size());
}

}  // namespace skyplan_app

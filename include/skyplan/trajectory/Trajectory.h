#pragma once
/// \file Trajectory.h
/// A flyable, time-parameterised trajectory from a planner's waypoints (docs/method.md,
/// "Trajectory"): the method of Kunz & Stilman, "Time-Optimal Trajectory Generation for Path
/// Following with Bounded Acceleration and Velocity" (RSS 2012), for a UAV's limits.
///
///  1. Every corner is replaced by a circular blend tangent to both legs, of deviation at most
///     TrajectoryOptions::max_deviation from the corner, taking at most half of either leg and
///     no larger than the radius that flies the corner at the legs' full speed. A blend is kept
///     only when the flown arc is collision free at the UAV's radius (checked against the map's
///     distance field); otherwise its size is halved, down to none (a stop at the corner, as
///     free as the polyline itself).
///  2. Along the path (lines and arcs, by arc length s) the speed is limited per piece: on a line
///     of unit direction d by max_speed, max_climb / d_z (d_z > 0) and max_descent / -d_z
///     (d_z < 0); on an arc of radius R by max_speed, sqrt(max_accel R) (centripetal
///     acceleration) and the climb / descent limits over all of the arc's tangents.
///  3. The time-optimal speed profile under these limits: forward and backward passes over the
///     piece boundaries (phase plane, v^2 grows by at most 2 max_accel L on a line of length L),
///     from rest to rest; each line is a trapezoidal or triangular profile with tangential
///     acceleration max_accel; each arc is flown at constant speed, so the acceleration there is
///     the centripetal v^2 / R alone and its norm never exceeds max_accel.
///
/// The acceleration is piecewise constant (no jerk limit). skyplan::core: Eigen only.

#include "skyplan/map/UrbanMap.h"
#include "skyplan/map/VoxelGrid.h"

#include <Eigen/Core>

#include <cstddef>
#include <vector>

namespace skyplan {

class DistanceField;

/// The UAV's kinematic limits (docs/formats.md [vehicle]). The defaults are a small multirotor's
/// conservative figures for flying among buildings: 10 m/s, 2.5 m/s^2, 3 m/s up, 2 m/s down
/// (descending into one's own downwash is slower than climbing), a point UAV.
struct VehicleLimits {
  double max_speed = 10.0;   ///< m/s, norm of the velocity
  double max_accel = 2.5;    ///< m/s^2, norm of the acceleration
  double max_climb = 3.0;    ///< m/s, upward vertical speed
  double max_descent = 2.0;  ///< m/s, downward vertical speed
  double uav_radius = 0.0;   ///< metres; the flown curve keeps this far from obstacle cells
  /// Throws std::invalid_argument naming the field unless the four limits are finite and > 0 and
  /// uav_radius is finite and >= 0.
  void validate() const;
};

/// The limits of a config's [vehicle] section (parseVehicleConfig), unvalidated.
VehicleLimits vehicleLimits(const VehicleConfig& vehicle);

/// How the trajectory is made and sampled.
struct TrajectoryOptions {
  double sample_dt = 0.1;      ///< seconds between samples, finite > 0
  /// Metres, finite >= 0: the largest distance a blend may pass from its corner (0: stop at
  /// every corner). Default 2 m, within the 1 m safety buffer and a cell or two of the maps.
  double max_deviation = 2.0;
};

struct TrajectorySample {
  double t = 0.0;  ///< seconds from the start
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();
};

/// One piece of the flown curve: a straight line (trapezoidal or triangular speed profile) or a
/// circular blend (constant speed).
struct TrajectoryPiece {
  enum class Kind { Line, Arc } kind = Kind::Line;
  double t0 = 0.0;        ///< start time, seconds
  double duration = 0.0;  ///< seconds
  double length = 0.0;    ///< metres of curve
  Eigen::Vector3d start = Eigen::Vector3d::Zero();  ///< first point
  Eigen::Vector3d dir = Eigen::Vector3d::Zero();    ///< Line: unit direction; Arc: tangent at start
  // Line profile: speeds at the start, the cruise (peak) and the end; phase durations.
  double v_in = 0.0, v_peak = 0.0, v_out = 0.0;
  double t_accel = 0.0, t_cruise = 0.0, t_decel = 0.0;
  double accel = 0.0;  ///< tangential acceleration of the line's first and last phase, m/s^2
  // Arc: centre, radius, e1 = (start - centre) / radius, turning angle (speed v_peak throughout).
  Eigen::Vector3d centre = Eigen::Vector3d::Zero(), e1 = Eigen::Vector3d::Zero();
  double radius = 0.0, angle = 0.0;
};

struct Trajectory {
  std::vector<TrajectorySample> samples;  ///< every sample_dt from 0, and at `duration`
  double duration = 0.0;     ///< seconds, rest to rest
  double length = 0.0;       ///< metres of flown curve
  double max_speed = 0.0;    ///< peak |v|, m/s (of the pieces, exact)
  double max_accel = 0.0;    ///< peak |a|, m/s^2
  double max_climb = 0.0;    ///< peak upward v_z, m/s (>= 0)
  double max_descent = 0.0;  ///< peak downward speed -v_z, m/s (>= 0)
  /// Per input waypoint: the time the flown curve passes nearest it (0 and duration at the ends;
  /// a blend's middle, where it is nearest its corner).
  std::vector<double> waypoint_times;
  /// Per input waypoint: the distance the flown curve keeps from it (the blend's deviation; 0 at
  /// the ends and at corners flown with a stop).
  std::vector<double> waypoint_deviations;
  std::vector<double> leg_speeds;  ///< per leg i -> i+1: the peak speed flown on it, m/s
  /// Safety cost of the flown curve, 0.5 x metres inside buffer cells (SegmentCost::safety; arcs
  /// measured along chords of at most a quarter cell).
  double buffer_cost = 0.0;
  /// True when every piece is collision free at uav_radius: inside the grid and more than
  /// uav_radius from every obstacle cell (a point UAV: touching no obstacle cell). Blends are made
  /// so; a false value comes from the input polyline's own legs.
  bool collision_free = false;
  std::vector<TrajectoryPiece> pieces;

  /// Position, velocity and acceleration at time t (clamped to [0, duration]).
  TrajectorySample evaluate(double t) const;
};

/// The trajectory through `waypoints` (world metres; consecutive duplicates are flown as one
/// point). `clearance` must be the distance field of `map`; both must outlive the call only.
/// Throws std::invalid_argument for fewer than 2 waypoints, a non-finite coordinate, bad limits
/// (VehicleLimits::validate) or bad options (sample_dt not finite > 0, max_deviation not
/// finite >= 0, more than 10 million samples).
Trajectory planTrajectory(const std::vector<Eigen::Vector3d>& waypoints, const VehicleLimits& limits,
                          const VoxelGrid& map, const DistanceField& clearance,
                          const TrajectoryOptions& options = {});
/// As above, building the map's distance field first (linear in the voxel count: give one
/// built once when planning many trajectories on one map).
Trajectory planTrajectory(const std::vector<Eigen::Vector3d>& waypoints, const VehicleLimits& limits,
                          const VoxelGrid& map, double sample_dt = 0.1);

/// The baseline the benchmark compares with: the same limits, no blends (a stop at every
/// waypoint, each leg its own trapezoid), no collision check or sampling. Returns the duration.
double stopAtEveryWaypointDuration(const std::vector<Eigen::Vector3d>& waypoints,
                                   const VehicleLimits& limits);

}  // namespace skyplan

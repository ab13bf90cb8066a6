#pragma once
// Command-line reading shared by the Boost.ProgramOptions subcommands (plan, probe).
#include <Eigen/Core>
#include <boost/program_options.hpp>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

namespace skyplan_app {

/// Long options only (--name): with Boost's short options a negative number after --start
/// ("-8", "-.5") reads as an unknown option "-8"; without them it is a value. "-h" is still
/// help (wantsHelp).
inline int longOptionStyle() {
  namespace s = boost::program_options::command_line_style;
  return s::unix_style & ~s::allow_short;
}

/// True when an argument is --help or -h.
inline bool wantsHelp(int argc, char** argv) {
  for (int i = 1; i < argc; ++i)
    if (std::strcmp(argv[i], "--help") == 0 || std::strcmp(argv[i], "-h") == 0) return true;
  return false;
}

/// Three finite numbers X Y Z of option --what; boost::program_options::error (a usage error)
/// otherwise.
inline Eigen::Vector3d parsePoint(const std::vector<double>& v, const std::string& what) {
  if (v.size() != 3)
    throw boost::program_options::error("--" + what + " takes three numbers X Y Z, got " +
                                        std::to_string(v.size()));
  for (double x : v)
    if (!std::isfinite(x))
      throw boost::program_options::error("--" + what + " must be three finite numbers");
  return {v[0], v[1], v[2]};
}

/// Three finite numbers LAT LON ALT of option --what (latitude in [-90, 90], longitude in
/// [-180, 180] degrees); boost::program_options::error otherwise.
inline Eigen::Vector3d parseGeoPoint(const std::vector<double>& v, const std::string& what) {
  if (v.size() != 3)
    throw boost::program_options::error("--" + what + " takes three numbers LAT LON ALT, got " +
                                        std::to_string(v.size()));
  for (double x : v)
    if (!std::isfinite(x))
      throw boost::program_options::error("--" + what + " must be three finite numbers");
  if (std::abs(v[0]) > 90.0 || std::abs(v[1]) > 180.0)
    throw boost::program_options::error("--" + what + ": latitude in [-90, 90] and longitude in "
                                        "[-180, 180] degrees, in this order");
  return {v[0], v[1], v[2]};
}

}  // namespace skyplan_app

// The trajectory of Trajectory.h: corner blends checked against the map, then the time-optimal
// speed profile along lines and arcs (Kunz & Stilman 2012, for a speed norm, a climb / descent
// limit and an acceleration norm).
#include "skyplan/trajectory/Trajectory.h"

#include "skyplan/map/DistanceField.h"
#include "skyplan/search/SegmentTraversal.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

namespace skyplan {

namespace {

constexpr double kPi = 3.14159265358979323846;
/// Turns smaller than this (radians) are flown straight through: no blend, no stop.
constexpr double kStraight = 1e-7;
constexpr std::size_t kMaxSamples = 10'000'000;

std::string num(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

void requirePositive(const char* name, double v, const char* unit) {
  if (!(std::isfinite(v) && v > 0.0))
    throw std::invalid_argument(std::string("vehicle limits: ") + name +
                                " must be a finite number > 0 (" + unit + "), got " + num(v));
}

/// Speed limit on a straight line of unit direction d.
double lineLimit(const Eigen::Vector3d& d, const VehicleLimits& lim) {
  double v = lim.max_speed;
  if (d.z() > 0.0) v = std::min(v, lim.max_climb / d.z());
  if (d.z() < 0.0) v = std::min(v, lim.max_descent / -d.z());
  return v;
}

/// Largest and smallest z of the unit tangent cos(phi) d + sin(phi) n over phi in [0, angle].
void tangentZRange(const Eigen::Vector3d& d, const Eigen::Vector3d& n, double angle, double& zmax,
                   double& zmin) {
  zmax = std::max(d.z(), std::cos(angle) * d.z() + std::sin(angle) * n.z());
  zmin = std::min(d.z(), std::cos(angle) * d.z() + std::sin(angle) * n.z());
  const double amp = std::hypot(d.z(), n.z());
  if (amp <= 0.0) return;
  double peak = std::atan2(n.z(), d.z());  // t_z = amp cos(phi - peak)
  if (peak < 0.0) peak += 2.0 * kPi;
  if (peak <= angle) zmax = amp;
  double trough = peak + kPi;
  if (trough >= 2.0 * kPi) trough -= 2.0 * kPi;
  if (trough <= angle) zmin = -amp;
}

/// Collision tests of the flown curve: inside the grid's closed box and more than `radius` from
/// every obstacle cube (a point UAV: touching none). The distance field is exact and
/// 1-Lipschitz, so a piece of curve of length l between points of clearance ca and cb keeps at
/// least min(ca, cb) - l / 2; pieces are halved until that bound proves them free, down to
/// 1/256 of a cell, below which they count as blocked (over-approximating, never under).
class FreeTest {
 public:
  FreeTest(const VoxelGrid& grid, const DistanceField& df, double radius)
      : grid_(grid), df_(df), r_(radius), min_len_(grid.resolution() / 256.0),
        lo_(grid.origin()), hi_(grid.maxCorner()) {}

  bool inBox(const Eigen::Vector3d& p) const {
    return (p.array() >= lo_.array()).all() && (p.array() <= hi_.array()).all();
  }
  double clearance(const Eigen::Vector3d& p) const { return df_.distance(p); }
  bool pointFree(const Eigen::Vector3d& p) const {
    return inBox(p) && clearance(p) > r_ && grid_.atPoint(p) != Voxel::Obstacle;
  }

  bool line(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const {
    if (!lineOfSight(grid_, a, b)) return false;  // the exact walk, as the planner's
    if (r_ <= 0.0) return true;
    return lineBound(a, b, clearance(a), clearance(b));
  }

  /// The arc centre + R (cos phi e1 + sin phi d), phi in [0, angle]; the caller has checked that
  /// its corner triangle lies in the grid's box (the arc lies inside that triangle).
  bool arc(const Eigen::Vector3d& centre, const Eigen::Vector3d& e1, const Eigen::Vector3d& d,
           double radius, double angle) const {
    auto at = [&](double phi) {
      return Eigen::Vector3d(centre + radius * (std::cos(phi) * e1 + std::sin(phi) * d));
    };
    const double ca = clearance(at(0.0)), cb = clearance(at(angle));
    if (ca <= r_ || cb <= r_) return false;
    return arcBound(at, radius, 0.0, angle, ca, cb);
  }

 private:
  bool lineBound(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double ca, double cb) const {
    const double len = (b - a).norm();
    if (std::min(ca, cb) - 0.5 * len > r_) return true;
    if (len < min_len_) return false;
    const Eigen::Vector3d m = 0.5 * (a + b);
    const double cm = clearance(m);
    if (cm <= r_) return false;
    return lineBound(a, m, ca, cm) && lineBound(m, b, cm, cb);
  }
  template <class At>
  bool arcBound(const At& at, double radius, double pa, double pb, double ca, double cb) const {
    const double len = radius * (pb - pa);
    if (std::min(ca, cb) - 0.5 * len > r_) return true;
    if (len < min_len_) return false;
    const double pm = 0.5 * (pa + pb);
    const double cm = clearance(at(pm));
    if (cm <= r_) return false;
    return arcBound(at, radius, pa, pm, ca, cm) && arcBound(at, radius, pm, pb, cm, cb);
  }

  const VoxelGrid& grid_;
  const DistanceField& df_;
  double r_, min_len_;
  Eigen::Vector3d lo_, hi_;
};

/// A corner's blend: tangent length ell along each leg (0: none).
struct Blend {
  double ell = 0.0;
  bool straight = false;  ///< the legs are collinear: flown through without a stop
  Eigen::Vector3d centre = Eigen::Vector3d::Zero(), e1 = Eigen::Vector3d::Zero();
  Eigen::Vector3d n = Eigen::Vector3d::Zero();  ///< in-plane normal toward the turn
  double radius = 0.0, angle = 0.0, deviation = 0.0;
};

/// Metres of the arc inside buffer cells, along chords of at most a quarter cell (each chord's
/// share scaled to the arc length it stands for).
double arcBufferLength(const VoxelGrid& grid, const TrajectoryPiece& p) {
  const double step = 0.25 * grid.resolution();
  const int n = std::max(1, int(std::ceil(p.length / step)));
  const double dphi = p.angle / n;
  const double chord = 2.0 * p.radius * std::sin(0.5 * dphi);
  const double scale = chord > 0.0 ? (p.radius * dphi) / chord : 1.0;
  double sum = 0.0;
  Eigen::Vector3d prev = p.start;
  for (int k = 1; k <= n; ++k) {
    const double phi = dphi * k;
    const Eigen::Vector3d q =
        p.centre + p.radius * (std::cos(phi) * p.e1 + std::sin(phi) * p.dir);
    sum += bufferLengthAlong(grid, prev, q) * scale;
    prev = q;
  }
  return sum;
}

/// Fills a line piece's trapezoidal / triangular profile from v_in, v_out and its limit.
void lineProfile(TrajectoryPiece& p, double v_limit, double a) {
  const double L = p.length, vi = p.v_in, vo = p.v_out;
  double vp = std::min(v_limit, std::sqrt(std::max(0.0, (2.0 * a * L + vi * vi + vo * vo) / 2.0)));
  vp = std::max(vp, std::max(vi, vo));
  const double d1 = (vp * vp - vi * vi) / (2.0 * a), d3 = (vp * vp - vo * vo) / (2.0 * a);
  const double d2 = std::max(0.0, L - d1 - d3);
  p.v_peak = vp;
  p.accel = a;
  p.t_accel = (vp - vi) / a;
  p.t_decel = (vp - vo) / a;
  p.t_cruise = vp > 0.0 ? d2 / vp : 0.0;
  p.duration = p.t_accel + p.t_cruise + p.t_decel;
}

}  // namespace

VehicleLimits vehicleLimits(const VehicleConfig& vehicle) {
  VehicleLimits l;
  l.max_speed = vehicle.max_speed;
  l.max_accel = vehicle.max_accel;
  l.max_climb = vehicle.max_climb;
  l.max_descent = vehicle.max_descent;
  l.uav_radius = vehicle.uav_radius;
  return l;
}

void VehicleLimits::validate() const {
  requirePositive("max_speed", max_speed, "m/s");
  requirePositive("max_accel", max_accel, "m/s^2");
  requirePositive("max_climb", max_climb, "m/s");
  requirePositive("max_descent", max_descent, "m/s");
  if (!(std::isfinite(uav_radius) && uav_radius >= 0.0))
    throw std::invalid_argument("vehicle limits: uav_radius must be a finite number >= 0 (m), got " +
                                num(uav_radius));
}

TrajectorySample Trajectory::evaluate(double t) const {
  TrajectorySample s;
  s.t = t;
  if (pieces.empty()) {
    if (!samples.empty()) s.position = samples.front().position;
    return s;
  }
  t = std::clamp(t, 0.0, duration);
  auto it = std::upper_bound(pieces.begin(), pieces.end(), t,
                             [](double v, const TrajectoryPiece& p) { return v < p.t0; });
  const TrajectoryPiece& p = it == pieces.begin() ? pieces.front() : *(it - 1);
  const double tau = std::clamp(t - p.t0, 0.0, p.duration);
  if (p.kind == TrajectoryPiece::Kind::Line) {
    double dist, v, a;
    if (tau < p.t_accel) {
      dist = p.v_in * tau + 0.5 * p.accel * tau * tau;
      v = p.v_in + p.accel * tau;
      a = p.accel;
    } else if (tau < p.t_accel + p.t_cruise) {
      const double d1 = p.v_in * p.t_accel + 0.5 * p.accel * p.t_accel * p.t_accel;
      dist = d1 + p.v_peak * (tau - p.t_accel);
      v = p.v_peak;
      a = 0.0;
    } else {
      const double d1 = p.v_in * p.t_accel + 0.5 * p.accel * p.t_accel * p.t_accel;
      const double t3 = std::min(tau - p.t_accel - p.t_cruise, p.t_decel);
      dist = d1 + p.v_peak * p.t_cruise + p.v_peak * t3 - 0.5 * p.accel * t3 * t3;
      v = p.v_peak - p.accel * t3;
      a = p.t_decel > 0.0 ? -p.accel : 0.0;
    }
    dist = std::clamp(dist, 0.0, p.length);
    s.position = p.start + dist * p.dir;
    s.velocity = std::max(0.0, v) * p.dir;
    s.acceleration = a * p.dir;
  } else {
    const double v = p.v_peak, phi = std::min(v * tau / p.radius, p.angle);
    const Eigen::Vector3d radial = std::cos(phi) * p.e1 + std::sin(phi) * p.dir;
    s.position = p.centre + p.radius * radial;
    s.velocity = v * (-std::sin(phi) * p.e1 + std::cos(phi) * p.dir);
    s.acceleration = -(v * v / p.radius) * radial;
  }
  return s;
}

Trajectory planTrajectory(const std::vector<Eigen::Vector3d>& waypoints, const VehicleLimits& lim,
                          const VoxelGrid& map, const DistanceField& clearance,
                          const TrajectoryOptions& options) {
  lim.validate();
  if (!(std::isfinite(options.sample_dt) && options.sample_dt > 0.0))
    throw std::invalid_argument("trajectory: sample_dt must be a finite number of seconds > 0, got " +
                                num(options.sample_dt));
  if (!(std::isfinite(options.max_deviation) && options.max_deviation >= 0.0))
    throw std::invalid_argument(
        "trajectory: max_deviation must be a finite number of metres >= 0, got " +
        num(options.max_deviation));
  if (waypoints.size() < 2)
    throw std::invalid_argument("trajectory: needs at least 2 waypoints, got " +
                                std::to_string(waypoints.size()));
  for (std::size_t i = 0; i < waypoints.size(); ++i)
    if (!waypoints[i].allFinite())
      throw std::invalid_argument("trajectory: waypoint " + std::to_string(i) +
                                  " has a non-finite coordinate");

  // Consecutive duplicates are one point of the polyline: q[k], and which k each input maps to.
  std::vector<Eigen::Vector3d> q;
  std::vector<std::size_t> of_input(waypoints.size());
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    if (q.empty() || waypoints[i] != q.back()) q.push_back(waypoints[i]);
    of_input[i] = q.size() - 1;
  }
  const FreeTest free(map, clearance, lim.uav_radius);
  const double a = lim.max_accel;
  Trajectory tr;
  const std::size_t n = q.size();
  tr.waypoint_times.assign(waypoints.size(), 0.0);
  tr.waypoint_deviations.assign(waypoints.size(), 0.0);
  tr.leg_speeds.assign(waypoints.size() - 1, 0.0);
  if (n == 1) {  // every waypoint the same point: a hover of no duration
    tr.collision_free = free.pointFree(q[0]);
    TrajectorySample s;
    s.position = q[0];
    tr.samples.push_back(s);
    return tr;
  }

  // Legs.
  const std::size_t legs = n - 1;
  std::vector<Eigen::Vector3d> dir(legs);
  std::vector<double> len(legs), vline(legs);
  for (std::size_t k = 0; k < legs; ++k) {
    len[k] = (q[k + 1] - q[k]).norm();
    dir[k] = (q[k + 1] - q[k]) / len[k];
    vline[k] = lineLimit(dir[k], lim);
  }

  // 1. Blends at the corners 1 .. n-2, each shrunk (halved) until the flown arc is free.
  std::vector<Blend> blend(n);
  const double ell_min = 1e-3 * map.resolution();
  for (std::size_t k = 1; k + 1 < n; ++k) {
    Blend& b = blend[k];
    const Eigen::Vector3d &din = dir[k - 1], &dout = dir[k];
    const double cosa = std::clamp(din.dot(dout), -1.0, 1.0);
    const double angle = std::acos(cosa);
    if (angle < kStraight) {
      b.straight = true;
      continue;
    }
    if (angle > kPi - kStraight) continue;  // a reversal: stop
    const Eigen::Vector3d perp = dout - cosa * din;
    const Eigen::Vector3d nrm = perp / perp.norm();
    const double half = 0.5 * angle, th = std::tan(half);
    const double v_need = std::min(vline[k - 1], vline[k]);
    double ell = std::min({0.5 * len[k - 1], 0.5 * len[k],
                           options.max_deviation * std::sin(half) / (1.0 - std::cos(half)),
                           (v_need * v_need / a) * th});
    if (!free.inBox(q[k])) ell = 0.0;  // the arc lies in the corner's triangle: keep it in the box
    for (; ell > ell_min; ell *= 0.5) {
      const double radius = ell / th;
      const Eigen::Vector3d t1 = q[k] - ell * din;
      const Eigen::Vector3d centre = t1 + radius * nrm;
      if (!free.inBox(t1) || !free.inBox(q[k] + ell * dout)) continue;
      if (!free.arc(centre, -nrm, din, radius, angle)) continue;
      b.ell = ell;
      b.centre = centre;
      b.e1 = -nrm;
      b.n = nrm;
      b.radius = radius;
      b.angle = angle;
      b.deviation = radius * (1.0 / std::cos(half) - 1.0);
      break;
    }
  }

  // 2. Pieces and their speed limits: line k, then the blend at corner k + 1 if any.
  std::vector<TrajectoryPiece>& pcs = tr.pieces;
  std::vector<double> vlim;
  std::vector<std::size_t> line_of_leg(legs), arc_of_corner(n, std::size_t(-1));
  std::vector<double> vb{0.0};  // speed limit at each piece boundary
  for (std::size_t k = 0; k < legs; ++k) {
    TrajectoryPiece line;
    line.kind = TrajectoryPiece::Kind::Line;
    line.dir = dir[k];
    line.start = q[k] + blend[k].ell * dir[k];
    line.length = std::max(0.0, len[k] - blend[k].ell - blend[k + 1].ell);
    line_of_leg[k] = pcs.size();
    pcs.push_back(line);
    vlim.push_back(vline[k]);
    if (k + 1 == legs) break;
    const Blend& b = blend[k + 1];
    if (b.ell > 0.0) {
      TrajectoryPiece arc;
      arc.kind = TrajectoryPiece::Kind::Arc;
      arc.dir = dir[k];
      arc.start = q[k + 1] - b.ell * dir[k];
      arc.centre = b.centre;
      arc.e1 = b.e1;
      arc.radius = b.radius;
      arc.angle = b.angle;
      arc.length = b.radius * b.angle;
      double zmax = 0.0, zmin = 0.0;
      tangentZRange(dir[k], b.n, b.angle, zmax, zmin);
      double v = std::min(lim.max_speed, std::sqrt(a * b.radius));
      if (zmax > 0.0) v = std::min(v, lim.max_climb / zmax);
      if (zmin < 0.0) v = std::min(v, lim.max_descent / -zmin);
      vb.push_back(std::min(vline[k], v));
      arc_of_corner[k + 1] = pcs.size();
      pcs.push_back(arc);
      vlim.push_back(v);
      vb.push_back(std::min(v, vline[k + 1]));
    } else {
      vb.push_back(b.straight ? std::min(vline[k], vline[k + 1]) : 0.0);
    }
  }
  vb.push_back(0.0);
  const std::size_t P = pcs.size();

  // 3. Forward and backward passes over the boundaries, then each piece's profile.
  auto reach = [&](std::size_t j, double v) {
    return pcs[j].kind == TrajectoryPiece::Kind::Line ? std::sqrt(v * v + 2.0 * a * pcs[j].length)
                                                      : v;
  };
  for (std::size_t j = 0; j < P; ++j) vb[j + 1] = std::min(vb[j + 1], reach(j, vb[j]));
  for (std::size_t j = P; j-- > 0;) vb[j] = std::min(vb[j], reach(j, vb[j + 1]));
  double t = 0.0;
  for (std::size_t j = 0; j < P; ++j) {
    TrajectoryPiece& p = pcs[j];
    p.t0 = t;
    p.v_in = vb[j];
    p.v_out = vb[j + 1];
    if (p.kind == TrajectoryPiece::Kind::Line) {
      lineProfile(p, vlim[j], a);
      tr.max_accel = std::max(tr.max_accel, p.duration > 0.0 && (p.t_accel > 0.0 || p.t_decel > 0.0)
                                                ? a : 0.0);
      tr.max_climb = std::max(tr.max_climb, p.v_peak * p.dir.z());
      tr.max_descent = std::max(tr.max_descent, -p.v_peak * p.dir.z());
    } else {
      const double v = std::min(p.v_in, p.v_out);
      if (!(v > 0.0)) throw std::logic_error("trajectory: a blend with no speed");
      p.v_in = p.v_out = p.v_peak = v;
      p.duration = p.length / v;
      double zmax = 0.0, zmin = 0.0;
      const Eigen::Vector3d nrm = -p.e1;
      tangentZRange(p.dir, nrm, p.angle, zmax, zmin);
      tr.max_accel = std::max(tr.max_accel, v * v / p.radius);
      tr.max_climb = std::max(tr.max_climb, v * zmax);
      tr.max_descent = std::max(tr.max_descent, -v * zmin);
    }
    tr.max_speed = std::max(tr.max_speed, p.v_peak);
    tr.length += p.length;
    t += p.duration;
  }
  tr.duration = t;

  // Collision and buffer figures of the flown curve (the arcs were proven free when made).
  tr.collision_free = true;
  double buffer_m = 0.0;
  for (const TrajectoryPiece& p : pcs) {
    if (p.kind == TrajectoryPiece::Kind::Line) {
      const Eigen::Vector3d end = p.start + p.length * p.dir;
      if (p.length > 0.0) {
        if (!free.line(p.start, end)) tr.collision_free = false;
        buffer_m += bufferLengthAlong(map, p.start, end);
      } else if (!free.pointFree(p.start)) {
        tr.collision_free = false;
      }
    } else {
      buffer_m += arcBufferLength(map, p);
    }
  }
  tr.buffer_cost = 0.5 * buffer_m;  // SegmentCost::safety

  // Waypoint times, deviations and leg speeds, per input waypoint / leg.
  std::vector<double> qtime(n, 0.0);
  qtime[n - 1] = tr.duration;
  for (std::size_t k = 1; k + 1 < n; ++k) {
    if (arc_of_corner[k] != std::size_t(-1)) {
      const TrajectoryPiece& p = pcs[arc_of_corner[k]];
      qtime[k] = p.t0 + 0.5 * p.duration;
    } else {
      qtime[k] = pcs[line_of_leg[k]].t0;
    }
  }
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    tr.waypoint_times[i] = qtime[of_input[i]];
    tr.waypoint_deviations[i] = blend[of_input[i]].deviation;
  }
  for (std::size_t i = 0; i + 1 < waypoints.size(); ++i) {
    const std::size_t k = of_input[i];
    if (of_input[i + 1] == k) continue;  // a duplicate: no leg
    double v = pcs[line_of_leg[k]].v_peak;
    if (arc_of_corner[k] != std::size_t(-1)) v = std::max(v, pcs[arc_of_corner[k]].v_peak);
    if (arc_of_corner[k + 1] != std::size_t(-1)) v = std::max(v, pcs[arc_of_corner[k + 1]].v_peak);
    tr.leg_speeds[i] = v;
  }

  // Samples every sample_dt, and at the end.
  const double dt = options.sample_dt;
  const double count_d = std::floor(tr.duration / dt) + 2.0;
  if (!(count_d <= double(kMaxSamples)))
    throw std::invalid_argument("trajectory: " + num(tr.duration) + " s sampled every " + num(dt) +
                                " s is more than 10 million samples (give a larger sample_dt)");
  const std::size_t count = std::size_t(std::floor(tr.duration / dt));
  tr.samples.reserve(count + 2);
  for (std::size_t k = 0; k <= count; ++k) tr.samples.push_back(tr.evaluate(double(k) * dt));
  if (tr.samples.back().t < tr.duration - 1e-12 * std::max(1.0, tr.duration))
    tr.samples.push_back(tr.evaluate(tr.duration));
  return tr;
}

Trajectory planTrajectory(const std::vector<Eigen::Vector3d>& waypoints, const VehicleLimits& limits,
                          const VoxelGrid& map, double sample_dt) {
  const DistanceField clearance(map);
  TrajectoryOptions options;
  options.sample_dt = sample_dt;
  return planTrajectory(waypoints, limits, map, clearance, options);
}

double stopAtEveryWaypointDuration(const std::vector<Eigen::Vector3d>& waypoints,
                                   const VehicleLimits& limits) {
  limits.validate();
  double t = 0.0;
  for (std::size_t i = 1; i < waypoints.size(); ++i) {
    const Eigen::Vector3d d = waypoints[i] - waypoints[i - 1];
    const double L = d.norm();
    if (!(L > 0.0)) continue;
    const double v = lineLimit(d / L, limits), acc = limits.max_accel;
    t += L >= v * v / acc ? L / v + v / acc : 2.0 * std::sqrt(L / acc);
  }
  return t;
}

}  // namespace skyplan

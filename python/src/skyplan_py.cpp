// The skyplan Python module (skyplan._skyplan; the package skyplan re-exports it, docs/python.md).
// Maps from a config file or from an occupancy array, the voxel classes as a numpy view of the
// grid's own storage, clearance, single and batch planning with the GIL released, query files as
// `skyplan batch` reads them, and the C++ errors as Python exceptions with the same messages.
#include "skyplan/config/AtomicFile.h"
#include "skyplan/config/ConfigFile.h"
#include "skyplan/geo/GeoFrame.h"
#include "skyplan/io/MissionExport.h"
#include "skyplan/io/QueryFile.h"
#include "skyplan/map/DistanceField.h"
#include "skyplan/map/SafetyBuffer.h"
#include "skyplan/map/UrbanMap.h"
#include "skyplan/map/VoxelGrid.h"
#include "skyplan/search/BatchPlanner.h"
#include "skyplan/search/GridSearch.h"
#include "skyplan/search/SearchTypes.h"
#include "skyplan/source/MapGeo.h"
#include "skyplan/source/MapMission.h"
#include "skyplan/source/MapSource.h"
#include "skyplan/trajectory/Trajectory.h"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace py = pybind11;
using namespace skyplan;

namespace {

// ---- errors ----------------------------------------------------------------------------------

// The Python classes of the C++ errors (created in PYBIND11_MODULE, owned by the module).
PyObject* g_error = nullptr;         // skyplan.SkyplanError, the base of all below
PyObject* g_config_error = nullptr;  // ConfigError (file, line, message attributes)
PyObject* g_map_error = nullptr;
PyObject* g_grid_error = nullptr;    // also a ValueError, as the C++ GridError is invalid_argument
PyObject* g_output_error = nullptr;
PyObject* g_query_file_error = nullptr;
PyObject* g_geo_error = nullptr;
PyObject* g_export_error = nullptr;

PyObject* newException(py::module_& m, const char* name, const char* doc, py::tuple bases) {
  const std::string full = std::string("skyplan.") + name;
  PyObject* type = PyErr_NewExceptionWithDoc(full.c_str(), doc, bases.ptr(), nullptr);
  if (!type) throw py::error_already_set();
  m.add_object(name, py::handle(type));  // the module keeps a reference; `type` is borrowed by us
  return type;
}

void raise(PyObject* type, const char* what) { PyErr_SetString(type, what); }

// ---- small helpers ---------------------------------------------------------------------------

std::string didYouMean(const std::string& name, const std::vector<std::string>& candidates) {
  const std::string best = nearestName(name, candidates);
  return best.empty() ? std::string() : " (did you mean '" + best + "'?)";
}

std::string joinOr(const std::vector<std::string>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i) s += i + 1 == v.size() ? " or " : ", ";
    s += v[i];
  }
  return s;
}

/// A point from any sequence of three finite numbers (list, tuple, numpy array).
Eigen::Vector3d toPoint(const py::handle& h, const char* what) {
  // Fast path, no numpy array: a tuple or list of three Python floats or ints.
  PyObject* seq = h.ptr();
  if ((PyTuple_Check(seq) || PyList_Check(seq)) && PySequence_Fast_GET_SIZE(seq) == 3) {
    double v[3];
    bool ok = true;
    for (int i = 0; i < 3 && ok; ++i) {
      PyObject* o = PySequence_Fast_GET_ITEM(seq, i);
      if (PyFloat_Check(o)) {
        v[i] = PyFloat_AS_DOUBLE(o);
      } else if (PyLong_Check(o)) {
        v[i] = PyLong_AsDouble(o);
        if (v[i] == -1.0 && PyErr_Occurred()) {
          PyErr_Clear();
          ok = false;
        }
      } else {
        ok = false;
      }
    }
    if (ok) {
      const Eigen::Vector3d p(v[0], v[1], v[2]);
      if (!p.allFinite()) throw py::value_error(std::string(what) + " must be finite");
      return p;
    }
  }
  py::array_t<double, py::array::c_style | py::array::forcecast> a;
  try {
    a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(h);
  } catch (const py::error_already_set&) {
  }
  if (!a || a.ndim() != 1 || a.shape(0) != 3)
    throw py::value_error(std::string(what) + " must be three numbers (x, y, z)");
  const double* d = a.data();
  const Eigen::Vector3d p(d[0], d[1], d[2]);
  if (!p.allFinite()) throw py::value_error(std::string(what) + " must be finite");
  return p;
}

/// Points from an (n, 3) array-like (a single point (3,) is one row).
std::vector<Eigen::Vector3d> toPoints(const py::handle& h, const char* what) {
  auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(h);
  if (!a) throw py::value_error(std::string(what) + " must be an (n, 3) array of numbers");
  if (a.ndim() == 1 && a.shape(0) == 3) return {toPoint(h, what)};
  if (a.ndim() != 2 || a.shape(1) != 3)
    throw py::value_error(std::string(what) + " must be an (n, 3) array of numbers");
  std::vector<Eigen::Vector3d> out(static_cast<std::size_t>(a.shape(0)));
  const double* d = a.data();
  for (std::size_t i = 0; i < out.size(); ++i) {
    out[i] = Eigen::Vector3d(d[3 * i], d[3 * i + 1], d[3 * i + 2]);
    if (!out[i].allFinite())
      throw py::value_error(std::string(what) + "[" + std::to_string(i) + "] is not finite");
  }
  return out;
}

/// An (n, 3) float64 array owning `points` (moved, no copy: the array's base is a capsule).
py::array pointsArray(std::vector<Eigen::Vector3d>&& points) {
  static_assert(sizeof(Eigen::Vector3d) == 3 * sizeof(double), "Vector3d must be 3 packed doubles");
  auto* owner = new std::vector<Eigen::Vector3d>(std::move(points));
  py::capsule base(owner, [](void* p) { delete static_cast<std::vector<Eigen::Vector3d>*>(p); });
  const auto n = static_cast<py::ssize_t>(owner->size());
  return py::array_t<double>({n, py::ssize_t(3)},
                             {py::ssize_t(3 * sizeof(double)), py::ssize_t(sizeof(double))},
                             owner->empty() ? nullptr : owner->front().data(), base);
}

py::tuple tuple3(const Eigen::Vector3d& p) { return py::make_tuple(p.x(), p.y(), p.z()); }

// ---- search parameters -----------------------------------------------------------------------

const std::vector<std::string> kPresets = {"fast", "paper", "precise", "traditional"};

SearchParams presetParams(const std::string& name) {
  if (name == "fast") return SearchParams::fast();
  if (name == "paper") return SearchParams::paper();
  if (name == "precise") return SearchParams::precise();
  if (name == "traditional") return SearchParams::traditional();
  throw py::value_error("preset must be " + joinOr(kPresets) + ", got '" + name + "'" +
                        didYouMean(name, kPresets));
}

std::string losName(LineOfSightMode m) {
  return m == LineOfSightMode::Off ? "off" : m == LineOfSightMode::Eager ? "eager" : "lazy";
}
LineOfSightMode losMode(const std::string& s) {
  if (s == "lazy") return LineOfSightMode::Lazy;
  if (s == "eager") return LineOfSightMode::Eager;
  if (s == "off") return LineOfSightMode::Off;
  throw py::value_error("line_of_sight must be lazy, eager or off, got '" + s + "'");
}
std::string heuristicName(HeuristicType h) { return h == HeuristicType::Octile ? "octile" : "euclidean"; }
HeuristicType heuristicType(const std::string& s) {
  if (s == "euclidean") return HeuristicType::Euclidean;
  if (s == "octile") return HeuristicType::Octile;
  throw py::value_error("heuristic must be euclidean or octile, got '" + s + "'");
}
std::string safetyName(SafetyCostMode m) { return m == SafetyCostMode::PerNode ? "per_node" : "per_metre"; }
SafetyCostMode safetyMode(const std::string& s) {
  if (s == "per_metre") return SafetyCostMode::PerMetre;
  if (s == "per_node") return SafetyCostMode::PerNode;
  throw py::value_error("safety_mode must be per_metre or per_node, got '" + s + "'");
}

const std::vector<std::string> kParamFields = {
    "alpha0", "beta0", "alpha_max", "beta_min", "gamma", "adaptive_weights", "line_of_sight",
    "shortcut", "refine", "goal_line_of_sight", "heuristic", "safety_mode", "stride"};

/// The search parameters of a plan call: `params` when given, else the preset; then validated.
SearchParams chooseParams(const std::string& preset, const std::optional<SearchParams>& params) {
  SearchParams p = params ? *params : presetParams(preset);
  p.validate();  // std::invalid_argument -> ValueError, the C++ message
  return p;
}

SearchLimits chooseLimits(const std::optional<double>& time_limit) {
  SearchLimits limits;
  if (time_limit) {
    if (!isValidTimeLimit(*time_limit)) {
      char b[64];
      std::snprintf(b, sizeof b, "%g", *time_limit);
      throw py::value_error(std::string("time_limit must be a finite number of seconds > 0, got ") + b);
    }
    limits.time_limit_seconds = *time_limit;
  }
  return limits;
}

/// Timeout messages as `skyplan plan` writes them.
void timeoutMessage(SearchResult& r, const SearchLimits& limits) {
  if (r.status != SearchStatus::Timeout) return;
  char b[64];
  std::snprintf(b, sizeof b, "%g", limits.time_limit_seconds);
  r.message = std::string("time limit of ") + b + " s reached after " +
              std::to_string(r.expansions) + " expansions";
}

// ---- results ---------------------------------------------------------------------------------

/// One plan's result: the C++ SearchResult, its waypoints as an (n, 3) float64 array.
struct PlanResult {
  SearchResult r;  // waypoints moved into `waypoints`
  py::array waypoints;
};

PlanResult makeResult(SearchResult&& r) {
  PlanResult out;
  out.waypoints = pointsArray(std::move(r.waypoints));
  r.waypoints.clear();
  out.r = std::move(r);
  return out;
}

// ---- the map ---------------------------------------------------------------------------------

/// A built map, shared read-only by every plan (numpy views keep it alive). Searches are pooled:
/// each plan call takes a GridSearch (its per-query memory is reused, answers never depend on it)
/// and gives it back, so Python threads plan concurrently. Two pools: searches that fill
/// PathMetrics::min_clearance from the distance field (as the tools do) and searches that skip it
/// (the clearance samples the path every r/4, which can cost more than a fast search).
class Map {
 public:
  explicit Map(UrbanMap&& m) : map_(std::move(m)) {}

  const UrbanMap& map() const { return map_; }
  const VoxelGrid& grid() const { return map_.grid; }

  // What a config file said about the problem and vehicle (from_config only).
  std::string config_path;
  ProblemConfig problem;
  VehicleConfig vehicle;
  std::vector<std::string> warnings;

  /// The distance field, built on first use (thread-safe).
  const DistanceField& clearance() const {
    std::call_once(clearance_once_, [this] { clearance_ = std::make_unique<DistanceField>(map_.grid); });
    return *clearance_;
  }

  void checkPointUav() const {
    if (vehicle.uav_radius > 0.0) {
      char b[64];
      std::snprintf(b, sizeof b, "%g", vehicle.uav_radius);
      throw py::value_error(config_path + ": [vehicle] uav_radius " + b +
                            " m: Map.plan plans for a point UAV (the swept-sphere check runs in "
                            "skyplan plan); the safety buffer ([map] buffer) is the margin here");
    }
  }

  SearchResult plan(const Eigen::Vector3d& start, const Eigen::Vector3d& goal,
                    const SearchParams& params, const SearchLimits& limits, bool with_clearance) const {
    const DistanceField* df = with_clearance ? &clearance() : nullptr;
    auto& pool = pool_[with_clearance ? 1 : 0];
    std::unique_ptr<GridSearch> search;
    {
      std::lock_guard<std::mutex> lock(pool_mutex_);
      if (!pool.empty()) {
        search = std::move(pool.back());
        pool.pop_back();
      }
    }
    if (!search) search = std::make_unique<GridSearch>(map_.grid, df);
    SearchResult r = search->plan(start, goal, params, limits);
    std::lock_guard<std::mutex> lock(pool_mutex_);
    pool.push_back(std::move(search));
    return r;
  }

  std::optional<GeoFrame> geoFrame() const { return mapGeoFrame(map_); }

 private:
  UrbanMap map_;
  mutable std::once_flag clearance_once_;
  mutable std::unique_ptr<DistanceField> clearance_;
  mutable std::mutex pool_mutex_;
  mutable std::vector<std::unique_ptr<GridSearch>> pool_[2];  // [0] without, [1] with clearance
};

std::shared_ptr<Map> mapFromConfig(const std::string& path) {
  std::shared_ptr<Map> out;
  {
    py::gil_scoped_release release;
    const ConfigFile cfg = ConfigFile::load(path);
    const MapConfig mc = parseMapConfig(cfg);
    const ProblemConfig pc = parseProblemConfig(cfg);
    const VehicleConfig vehicle = parseVehicleConfig(cfg);
    std::vector<std::string> warnings = unknownMapProblemKeys(cfg);
    UrbanMap m = buildConfigMap(mc, pc);
    warnings.insert(warnings.end(), m.warnings.begin(), m.warnings.end());
    out = std::make_shared<Map>(std::move(m));
    out->config_path = path;
    out->problem = pc;
    out->vehicle = vehicle;
    out->warnings = std::move(warnings);
  }
  return out;
}

std::shared_ptr<Map> mapFromOccupancy(const py::handle& occupancy, double resolution,
                                      const py::handle& origin_h, double buffer, unsigned threads) {
  // Fortran order: the grid's x-fastest storage, so the copy below is one pass.
  auto occ = py::array_t<std::uint8_t, py::array::f_style | py::array::forcecast>::ensure(occupancy);
  if (!occ || occ.ndim() != 3)
    throw py::value_error("occupancy must be a 3-D array (nx, ny, nz) of bool or integers");
  const Eigen::Vector3d origin = toPoint(origin_h, "origin");
  if (!(std::isfinite(buffer) && buffer >= 0.0))
    throw py::value_error("buffer must be a finite number of metres >= 0");
  const auto nx = occ.shape(0), ny = occ.shape(1), nz = occ.shape(2);
  if (nx < 1 || ny < 1 || nz < 1) throw py::value_error("occupancy must have at least one cell per axis");
  if (nx > INT32_MAX || ny > INT32_MAX || nz > INT32_MAX)
    throw py::value_error("occupancy is too large for a voxel grid");
  UrbanMap m;
  const std::uint8_t* src = occ.data();
  {
    py::gil_scoped_release release;
    const auto t0 = std::chrono::steady_clock::now();
    m.grid = VoxelGrid(int(nx), int(ny), int(nz), resolution, origin);  // GridError for a bad one
    std::uint8_t* dst = m.grid.data();
    const std::size_t n = m.grid.size();
    for (std::size_t i = 0; i < n; ++i)
      dst[i] = static_cast<std::uint8_t>(src[i] ? Voxel::Obstacle : Voxel::Free);
    applySafetyBuffer(m.grid, buffer, threads);
    m.config.source = "array";
    m.config.nx = int(nx);
    m.config.ny = int(ny);
    m.config.nz = int(nz);
    m.config.resolution = resolution;
    m.config.buffer = buffer;
    m.density = footprintDensity(m.grid);
    m.build_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    char b[96];
    std::snprintf(b, sizeof b, "array %ldx%ldx%ld, %g m cells, buffer %g m", long(nx), long(ny),
                  long(nz), resolution, buffer);
    m.description = b;
  }
  auto out = std::make_shared<Map>(std::move(m));
  return out;
}

/// The voxel classes as an (nx, ny, nz) uint8 view of the grid's storage (x fastest: Fortran
/// strides), read-only; the view keeps the map alive.
py::array classesView(const std::shared_ptr<Map>& self, py::object owner) {
  const VoxelGrid& g = self->grid();
  py::array a(py::dtype::of<std::uint8_t>(),
              {py::ssize_t(g.nx()), py::ssize_t(g.ny()), py::ssize_t(g.nz())},
              {py::ssize_t(1), py::ssize_t(g.nx()), py::ssize_t(g.nx()) * py::ssize_t(g.ny())},
              g.data(), owner);
  a.attr("flags").attr("writeable") = false;  // the map is shared read-only by every plan
  return a;
}

py::array distancesAt(const Map& self, const py::object& points) {
  const DistanceField* df = nullptr;
  {
    py::gil_scoped_release release;
    df = &self.clearance();
  }
  const VoxelGrid& g = self.grid();
  if (points.is_none()) {
    py::array_t<double, py::array::f_style> out({g.nx(), g.ny(), g.nz()});
    double* d = out.mutable_data();
    py::gil_scoped_release release;
    std::size_t idx = 0;
    for (int k = 0; k < g.nz(); ++k)
      for (int j = 0; j < g.ny(); ++j)
        for (int i = 0; i < g.nx(); ++i) d[idx++] = df->distance(g.cellCenter(i, j, k));
    return out;
  }
  const std::vector<Eigen::Vector3d> pts = toPoints(points, "points");
  py::array_t<double> out(static_cast<py::ssize_t>(pts.size()));
  double* d = out.mutable_data();
  py::gil_scoped_release release;
  for (std::size_t i = 0; i < pts.size(); ++i) d[i] = df->distance(pts[i]);
  return out;
}

// ---- query files (as skyplan batch reads them) -------------------------------------------------

/// One line of a query file, resolved to world points on a map as `skyplan batch` does.
struct Query {
  std::string id;
  std::size_t line = 0;
  bool valid = false;
  std::string error;  // "FILE:LINE: why" for an invalid line
  Eigen::Vector3d start = Eigen::Vector3d::Zero(), goal = Eigen::Vector3d::Zero();
};

/// The queries of a file with their points resolved on the map (resolveQueryPoint, the rule of
/// skyplan batch); an invalid line keeps its place with its reason.
std::vector<Query> readQueries(const Map& map, const std::string& path, const std::string& altitude) {
  if (altitude != "agl" && altitude != "amsl")
    throw py::value_error("altitude must be agl or amsl, got '" + altitude + "'");
  py::gil_scoped_release release;
  const std::vector<QueryLine> lines = readQueryFile(path);
  std::optional<GeoFrame> frame;
  bool any_geo = false;
  for (const QueryLine& q : lines) any_geo = any_geo || (q.valid() && (q.start.geo || q.goal.geo));
  if (any_geo) frame = map.geoFrame();
  std::vector<Query> out;
  out.reserve(lines.size());
  for (const QueryLine& q : lines) {
    Query r;
    r.id = q.id;
    r.line = q.line;
    if (!q.valid()) {
      r.error = q.error;
    } else {
      std::string why = resolveQueryPoint(q.start, map.problem, map.map(), frame, altitude, r.start);
      if (why.empty()) why = resolveQueryPoint(q.goal, map.problem, map.map(), frame, altitude, r.goal);
      if (why.empty()) r.valid = true;
      else r.error = path + ":" + std::to_string(q.line) + ": " + why;
    }
    out.push_back(std::move(r));
  }
  return out;
}

/// A query point as a plain dict (picklable: Dask sends these to its workers).
py::dict pointDict(const QueryPoint& p) {
  py::dict d;
  d["geo"] = p.geo;
  if (p.geo) {
    d["lat"] = p.lat;
    d["lon"] = p.lon;
    d["alt"] = p.alt;
  } else {
    d["x"] = p.xyz.x();
    d["y"] = p.xyz.y();
    d["z"] = p.xyz.z();
  }
  return d;
}

QueryPoint pointFromDict(const py::dict& d) {
  QueryPoint p;
  try {
    p.geo = d.contains("geo") && d["geo"].cast<bool>();
    if (p.geo) {
      p.lat = d["lat"].cast<double>();
      p.lon = d["lon"].cast<double>();
      p.alt = d["alt"].cast<double>();
    } else {
      p.xyz = Eigen::Vector3d(d["x"].cast<double>(), d["y"].cast<double>(), d["z"].cast<double>());
    }
  } catch (const py::error_already_set&) {
    throw py::value_error("a query point is a dict {'x', 'y', 'z'} or {'geo': True, 'lat', 'lon', 'alt'}");
  } catch (const py::cast_error&) {
    throw py::value_error("a query point is a dict {'x', 'y', 'z'} or {'geo': True, 'lat', 'lon', 'alt'}");
  }
  return p;
}

/// Every line of a query file as dicts {id, line, error, start, goal} (no map needed).
py::list readQueryFileDicts(const std::string& path) {
  std::vector<QueryLine> lines;
  {
    py::gil_scoped_release release;
    lines = readQueryFile(path);
  }
  py::list out;
  for (const QueryLine& q : lines) {
    py::dict d;
    d["id"] = q.id;
    d["line"] = q.line;
    d["error"] = q.error;
    d["start"] = pointDict(q.start);
    d["goal"] = pointDict(q.goal);
    out.append(d);
  }
  return out;
}

// ---- trajectories and mission exports --------------------------------------------------------

const std::vector<std::string> kLimitFields = {"max_speed", "max_accel", "max_climb", "max_descent",
                                               "uav_radius"};

/// A trajectory made by Map.trajectory: the C++ Trajectory (kept for Map.export), the waypoints it
/// was made for and its limits, and the samples as numpy arrays (built once).
struct PyTrajectory {
  std::shared_ptr<const Trajectory> tr;
  std::vector<Eigen::Vector3d> waypoints;
  VehicleLimits limits;
  py::array t, positions, velocities, accelerations;
};

/// The waypoints of a route: a PlanResult (solved) or an (n, 3) array-like.
std::vector<Eigen::Vector3d> routePoints(const py::handle& h, const char* what) {
  if (py::isinstance<PlanResult>(h)) {
    const PlanResult& p = h.cast<const PlanResult&>();
    if (!p.r.solved())
      throw py::value_error(std::string(what) + ": the PlanResult is not solved (status '" +
                            toString(p.r.status) + "': " + p.r.message + ")");
    return toPoints(p.waypoints, what);
  }
  return toPoints(h, what);
}

py::array doublesArray(const std::vector<double>& v) {
  py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
  if (!v.empty()) std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

PyTrajectory makeTrajectory(const Map& self, const py::handle& waypoints_h,
                            const std::optional<VehicleLimits>& limits_arg, double sample_dt,
                            double max_deviation) {
  PyTrajectory out;
  out.waypoints = routePoints(waypoints_h, "waypoints");
  out.limits = limits_arg ? *limits_arg : vehicleLimits(self.vehicle);
  TrajectoryOptions options;
  options.sample_dt = sample_dt;
  options.max_deviation = max_deviation;
  std::vector<Eigen::Vector3d> pos, vel, acc;
  std::vector<double> t;
  {
    py::gil_scoped_release release;
    // The map's own distance field (built once per map, shared with plan and distances).
    auto tr = std::make_shared<Trajectory>(
        planTrajectory(out.waypoints, out.limits, self.grid(), self.clearance(), options));
    const std::size_t n = tr->samples.size();
    t.resize(n);
    pos.resize(n);
    vel.resize(n);
    acc.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const TrajectorySample& s = tr->samples[i];
      t[i] = s.t;
      pos[i] = s.position;
      vel[i] = s.velocity;
      acc[i] = s.acceleration;
    }
    out.tr = std::move(tr);
  }
  out.t = doublesArray(t);
  out.positions = pointsArray(std::move(pos));
  out.velocities = pointsArray(std::move(vel));
  out.accelerations = pointsArray(std::move(acc));
  // Read-only: they show the trajectory Map.export writes, which a change here would not alter.
  for (py::array* a : {&out.t, &out.positions, &out.velocities, &out.accelerations})
    a->attr("flags").attr("writeable") = false;
  return out;
}

void exportMission(const Map& self, const std::string& path, const py::handle& waypoints_h,
                   const PyTrajectory* trajectory, const std::string& altitude,
                   const std::optional<std::string>& name_arg) {
  if (altitude != "home" && altitude != "amsl")
    throw py::value_error("altitude must be home or amsl, got '" + altitude + "'");
  const std::vector<Eigen::Vector3d> waypoints = routePoints(waypoints_h, "waypoints");
  if (waypoints.empty()) throw py::value_error("waypoints: a mission needs at least one waypoint");
  if (trajectory && trajectory->waypoints != waypoints)
    throw py::value_error("trajectory: made for other waypoints (" +
                          std::to_string(trajectory->waypoints.size()) + ") than the " +
                          std::to_string(waypoints.size()) + " exported");
  // As `skyplan plan --export`: the config's [problem] name, else the config's path.
  const std::string name = name_arg          ? *name_arg
                           : !self.problem.name.empty() ? self.problem.name
                           : !self.config_path.empty()  ? self.config_path
                                                        : std::string("skyplan route");
  py::gil_scoped_release release;
  const Mission mission =
      missionOf(self.map(), waypoints, trajectory ? trajectory->tr.get() : nullptr,
                altitude == "amsl" ? MissionAltitude::Amsl : MissionAltitude::Home, name);
  writeMission(mission, path);  // ExportError for the content, OutputError for the write
}

// ---- the benchmark helper --------------------------------------------------------------------

/// Seconds the C++ loop takes for the same queries as Map.plan (one pooled GridSearch, the
/// map's distance field), for python/benchmarks/python_overhead.py.
double timePlansCpp(const Map& map, const std::vector<Eigen::Vector3d>& starts,
                    const std::vector<Eigen::Vector3d>& goals, const SearchParams& params,
                    const SearchLimits& limits, bool with_clearance) {
  py::gil_scoped_release release;
  const auto t0 = std::chrono::steady_clock::now();
  std::size_t solved = 0;
  for (std::size_t i = 0; i < starts.size(); ++i) solved += map.plan(starts[i], goals[i], params, limits, with_clearance).solved();
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  (void)solved;
  return s;
}

}  // namespace

PYBIND11_MODULE(_skyplan, m) {
  m.doc() = "skyplan's native module; import the package `skyplan` instead (docs/python.md).";

  // ---- exceptions ----
  g_error = newException(m, "SkyplanError", "Base class of skyplan's errors.",
                         py::make_tuple(py::handle(PyExc_Exception)));
  g_config_error = newException(
      m, "ConfigError",
      "A bad config file: missing, unreadable, a bad value or key (the message names file:line).",
      py::make_tuple(py::handle(g_error)));
  g_map_error = newException(m, "MapError", "A map source that cannot be read or built (the message names the file).",
                             py::make_tuple(py::handle(g_error)));
  g_grid_error = newException(m, "GridError", "A voxel grid that cannot exist (size, resolution, origin).",
                              py::make_tuple(py::handle(g_error), py::handle(PyExc_ValueError)));
  g_output_error = newException(m, "OutputError", "A file that cannot be written.",
                                py::make_tuple(py::handle(g_error)));
  g_query_file_error = newException(
      m, "QueryFileError", "A query file that cannot be read as a whole (missing, unknown extension, bad header).",
      py::make_tuple(py::handle(g_error)));
  g_geo_error = newException(m, "GeoError", "A CRS or WGS84 transform that PROJ refuses.",
                             py::make_tuple(py::handle(g_error)));
  g_export_error = newException(
      m, "ExportError",
      "A mission that cannot be written in the format of its extension (unknown extension, a "
      "geographic format on a map without CRS, bad values); the message names the file.",
      py::make_tuple(py::handle(g_error)));
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ConfigError& e) {
      py::object exc = py::reinterpret_steal<py::object>(
          PyObject_CallFunction(g_config_error, "s", e.what()));
      if (!exc) return;  // the call's own error stays set
      exc.attr("file") = e.file();
      exc.attr("line") = e.line();
      exc.attr("message") = e.message();
      PyErr_SetObject(g_config_error, exc.ptr());
    } catch (const MapError& e) {
      raise(g_map_error, e.what());
    } catch (const GridError& e) {
      raise(g_grid_error, e.what());
    } catch (const OutputError& e) {
      raise(g_output_error, e.what());
    } catch (const QueryFileError& e) {
      raise(g_query_file_error, e.what());
    } catch (const GeoError& e) {
      raise(g_geo_error, e.what());
    } catch (const ExportError& e) {
      raise(g_export_error, e.what());
    }
  });

  // ---- SearchParams ----
  py::class_<SearchParams> sp(m, "SearchParams", R"doc(
Every tunable of the search (C++ skyplan::SearchParams, docs/method.md §3).

SearchParams(**fields) starts from the paper's improved A* (the field defaults) and sets the given
fields; SearchParams.preset(name) or SearchParams.fast() etc. give the presets. Unknown fields
raise TypeError; validate() raises ValueError with the C++ message.)doc");
  sp.def(py::init([](const py::kwargs& kwargs) {
           SearchParams p;
           py::object self = py::cast(p);
           for (const auto& kv : kwargs) {
             const std::string key = py::str(kv.first);
             bool known = false;
             for (const auto& f : kParamFields) known = known || f == key;
             if (!known)
               throw py::type_error("SearchParams has no field '" + key + "'" + didYouMean(key, kParamFields) +
                                    "; fields: " + joinOr(kParamFields));
             self.attr(key.c_str()) = kv.second;
           }
           return self.cast<SearchParams>();
         }),
         "SearchParams(**fields): the paper's parameters with the given fields replaced.")
      .def_static("preset", &presetParams, py::arg("name"),
                  "The parameters of a preset: 'fast', 'paper', 'precise' or 'traditional'.")
      .def_static("paper", &SearchParams::paper, "The paper's improved A* (the field defaults).")
      .def_static("fast", &SearchParams::fast,
                  "skyplan's fast preset: alpha 1, beta 1.2, stride 2, with the refinement.")
      .def_static("precise", &SearchParams::precise, "fast() with beta = beta_min = 1.1.")
      .def_static("traditional", &SearchParams::traditional,
                  "The paper's baseline A*: F = G + gamma S + H, no line of sight, no shortcut.")
      .def_readwrite("alpha0", &SearchParams::alpha0, "alpha(n) = min(alpha0^(1 - H/D), alpha_max)")
      .def_readwrite("beta0", &SearchParams::beta0, "beta(n) = max(beta0^(H/D), beta_min)")
      .def_readwrite("alpha_max", &SearchParams::alpha_max, "cap of alpha(n)")
      .def_readwrite("beta_min", &SearchParams::beta_min, "floor of beta(n)")
      .def_readwrite("gamma", &SearchParams::gamma, "weight of the safety cost")
      .def_readwrite("adaptive_weights", &SearchParams::adaptive_weights, "False: alpha = beta = 1")
      .def_property(
          "line_of_sight", [](const SearchParams& p) { return losName(p.line_of_sight); },
          [](SearchParams& p, const std::string& s) { p.line_of_sight = losMode(s); },
          "'lazy' (Lazy Theta*), 'eager' (Theta*) or 'off'")
      .def_readwrite("shortcut", &SearchParams::shortcut, "the cost-aware shortcut post-processing")
      .def_readwrite("refine", &SearchParams::refine, "skyplan's waypoint refinement after the shortcut")
      .def_readwrite("goal_line_of_sight", &SearchParams::goal_line_of_sight,
                     "an expanded node that sees the goal through free space connects to it")
      .def_property(
          "heuristic", [](const SearchParams& p) { return heuristicName(p.heuristic); },
          [](SearchParams& p, const std::string& s) { p.heuristic = heuristicType(s); },
          "'euclidean' or 'octile'")
      .def_property(
          "safety_mode", [](const SearchParams& p) { return safetyName(p.safety_mode); },
          [](SearchParams& p, const std::string& s) { p.safety_mode = safetyMode(s); },
          "'per_metre' (default) or 'per_node'")
      .def_readwrite("stride", &SearchParams::stride, "node spacing in cells: 1 or 2")
      .def("validate", &SearchParams::validate, "Raises ValueError naming the bad field.")
      .def("copy", [](const SearchParams& p) { return p; }, "A copy.")
      .def("to_dict",
           [](const py::object& self) {
             py::dict d;
             for (const auto& f : kParamFields) d[f.c_str()] = self.attr(f.c_str());
             return d;
           },
           "The fields as a dict.")
      .def("__eq__",
           [](const py::object& a, const py::object& b) {
             if (!py::isinstance<SearchParams>(b)) return false;
             for (const auto& f : kParamFields)
               if (!a.attr(f.c_str()).equal(b.attr(f.c_str()))) return false;
             return true;
           })
      .def("__repr__", [](const py::object& self) {
        std::string s = "SearchParams(";
        for (std::size_t i = 0; i < kParamFields.size(); ++i) {
          if (i) s += ", ";
          s += kParamFields[i] + "=" + std::string(py::repr(self.attr(kParamFields[i].c_str())));
        }
        return s + ")";
      });
  sp.attr("__hash__") = py::none();

  // ---- PlanResult ----
  py::class_<PlanResult>(m, "PlanResult", "The result of one plan (C++ skyplan::SearchResult).")
      .def_property_readonly("status", [](const PlanResult& p) { return std::string(toString(p.r.status)); },
                             "'solved', 'invalid_start', 'invalid_goal', 'no_path', 'timeout' or 'cancelled'")
      .def_property_readonly("solved", [](const PlanResult& p) { return p.r.solved(); })
      .def_property_readonly("message", [](const PlanResult& p) { return p.r.message; },
                             "why, for anything but Solved ('' when solved)")
      .def_readonly("waypoints", &PlanResult::waypoints,
                    "(n, 3) float64 array from the start to the goal (empty unless solved)")
      .def_property_readonly("length", [](const PlanResult& p) { return p.r.metrics.length; }, "metres")
      .def_property_readonly("flight_cost", [](const PlanResult& p) { return p.r.metrics.flight_cost; },
                             "length + gamma x safety cost")
      .def_property_readonly("safety_cost", [](const PlanResult& p) { return p.r.metrics.safety_cost; },
                             "0.5 x metres inside buffer cells")
      .def_property_readonly("path_nodes", [](const PlanResult& p) { return p.r.metrics.path_nodes; })
      .def_property_readonly("turns", [](const PlanResult& p) { return p.r.metrics.turns; })
      .def_property_readonly("total_turn_deg", [](const PlanResult& p) { return p.r.metrics.total_turn_deg; })
      .def_property_readonly("max_turn_deg", [](const PlanResult& p) { return p.r.metrics.max_turn_deg; })
      .def_property_readonly("min_clearance", [](const PlanResult& p) { return p.r.metrics.min_clearance; },
                             "metres to the nearest obstacle along the path (inf without obstacles)")
      .def_property_readonly("expansions", [](const PlanResult& p) { return p.r.expansions; })
      .def_property_readonly("los_checks", [](const PlanResult& p) { return p.r.los_checks; })
      .def_property_readonly("planning_seconds", [](const PlanResult& p) { return p.r.planning_seconds; },
                             "search + post-processing")
      .def("__bool__", [](const PlanResult& p) { return p.r.solved(); })
      .def("__repr__", [](const PlanResult& p) {
        char b[256];
        std::snprintf(b, sizeof b,
                      "PlanResult(status='%s', length=%.4f, flight_cost=%.4f, waypoints=%zu, "
                      "expansions=%zu, planning_seconds=%.6f)",
                      toString(p.r.status), p.r.metrics.length, p.r.metrics.flight_cost,
                      static_cast<std::size_t>(p.waypoints.shape(0)), p.r.expansions,
                      p.r.planning_seconds);
        return std::string(b);
      });

  // ---- Query ----
  py::class_<Query>(m, "Query", "One line of a query file, resolved to world points (Map.read_queries).")
      .def_readonly("id", &Query::id)
      .def_readonly("line", &Query::line, "1-based line of the file")
      .def_readonly("valid", &Query::valid)
      .def_readonly("error", &Query::error, "'FILE:LINE: why' for an invalid line, else ''")
      .def_property_readonly("start", [](const Query& q) { return tuple3(q.start); }, "world (x, y, z)")
      .def_property_readonly("goal", [](const Query& q) { return tuple3(q.goal); }, "world (x, y, z)")
      .def("__repr__", [](const Query& q) {
        return "Query(id='" + q.id + "', line=" + std::to_string(q.line) +
               (q.valid ? std::string(")") : ", error='" + q.error + "')");
      });

  // ---- VehicleLimits ----
  py::class_<VehicleLimits> vl(m, "VehicleLimits", R"doc(
The UAV's kinematic limits for Map.trajectory (C++ skyplan::VehicleLimits, docs/formats.md
[vehicle]).

VehicleLimits(**fields) starts from the defaults (10 m/s, 2.5 m/s^2, climb 3 m/s, descent 2 m/s,
a point UAV) and sets the given fields; Map.vehicle_limits is a config's [vehicle]. Unknown fields
raise TypeError; validate() raises ValueError with the C++ message.)doc");
  vl.def(py::init([](const py::kwargs& kwargs) {
           py::object self = py::cast(VehicleLimits{});
           for (const auto& kv : kwargs) {
             const std::string key = py::str(kv.first);
             bool known = false;
             for (const auto& f : kLimitFields) known = known || f == key;
             if (!known)
               throw py::type_error("VehicleLimits has no field '" + key + "'" + didYouMean(key, kLimitFields) +
                                    "; fields: " + joinOr(kLimitFields));
             self.attr(key.c_str()) = kv.second;
           }
           return self.cast<VehicleLimits>();
         }),
         "VehicleLimits(**fields): the default limits with the given fields replaced.")
      .def_readwrite("max_speed", &VehicleLimits::max_speed, "m/s, norm of the velocity")
      .def_readwrite("max_accel", &VehicleLimits::max_accel, "m/s^2, norm of the acceleration")
      .def_readwrite("max_climb", &VehicleLimits::max_climb, "m/s, upward vertical speed")
      .def_readwrite("max_descent", &VehicleLimits::max_descent, "m/s, downward vertical speed")
      .def_readwrite("uav_radius", &VehicleLimits::uav_radius,
                     "metres; the flown curve keeps this far from obstacle cells")
      .def("validate", &VehicleLimits::validate, "Raises ValueError naming the bad field.")
      .def("to_dict",
           [](const py::object& self) {
             py::dict d;
             for (const auto& f : kLimitFields) d[f.c_str()] = self.attr(f.c_str());
             return d;
           },
           "The fields as a dict.")
      .def("__eq__",
           [](const py::object& a, const py::object& b) {
             if (!py::isinstance<VehicleLimits>(b)) return false;
             for (const auto& f : kLimitFields)
               if (!a.attr(f.c_str()).equal(b.attr(f.c_str()))) return false;
             return true;
           })
      .def("__repr__", [](const py::object& self) {
        std::string s = "VehicleLimits(";
        for (std::size_t i = 0; i < kLimitFields.size(); ++i) {
          if (i) s += ", ";
          s += kLimitFields[i] + "=" + std::string(py::repr(self.attr(kLimitFields[i].c_str())));
        }
        return s + ")";
      });
  vl.attr("__hash__") = py::none();

  // ---- Trajectory ----
  py::class_<PyTrajectory>(m, "Trajectory", R"doc(
A flyable, time-parameterised trajectory (C++ skyplan::Trajectory, docs/method.md "Trajectory"),
made by Map.trajectory: corners blended within max_deviation, the time-optimal speed profile under
the limits, from rest to rest. The samples are numpy arrays t (n,), positions, velocities and
accelerations (n, 3), every sample_dt seconds and at the end.)doc")
      .def_readonly("t", &PyTrajectory::t, "(n,) float64: sample times, seconds from the start")
      .def_readonly("positions", &PyTrajectory::positions, "(n, 3) float64: world metres")
      .def_readonly("velocities", &PyTrajectory::velocities, "(n, 3) float64: m/s")
      .def_readonly("accelerations", &PyTrajectory::accelerations, "(n, 3) float64: m/s^2")
      .def_property_readonly("limits", [](const PyTrajectory& p) { return p.limits; },
                             "the VehicleLimits it was made under (a copy)")
      .def_property_readonly("waypoints", [](const PyTrajectory& p) {
        return pointsArray(std::vector<Eigen::Vector3d>(p.waypoints));
      }, "(n, 3) float64: the waypoints it was made for")
      .def_property_readonly("duration", [](const PyTrajectory& p) { return p.tr->duration; }, "seconds, rest to rest")
      .def_property_readonly("length", [](const PyTrajectory& p) { return p.tr->length; }, "metres of flown curve")
      .def_property_readonly("max_speed", [](const PyTrajectory& p) { return p.tr->max_speed; }, "peak |v|, m/s")
      .def_property_readonly("max_accel", [](const PyTrajectory& p) { return p.tr->max_accel; }, "peak |a|, m/s^2")
      .def_property_readonly("max_climb", [](const PyTrajectory& p) { return p.tr->max_climb; }, "peak upward v_z, m/s")
      .def_property_readonly("max_descent", [](const PyTrajectory& p) { return p.tr->max_descent; },
                             "peak downward speed -v_z, m/s")
      .def_property_readonly("waypoint_times", [](const PyTrajectory& p) { return doublesArray(p.tr->waypoint_times); },
                             "per waypoint: the time the curve passes nearest it, seconds")
      .def_property_readonly("waypoint_deviations",
                             [](const PyTrajectory& p) { return doublesArray(p.tr->waypoint_deviations); },
                             "per waypoint: the distance the curve keeps from it, metres")
      .def_property_readonly("leg_speeds", [](const PyTrajectory& p) { return doublesArray(p.tr->leg_speeds); },
                             "per leg i -> i+1: the peak speed flown on it, m/s")
      .def_property_readonly("buffer_cost", [](const PyTrajectory& p) { return p.tr->buffer_cost; },
                             "0.5 x metres of flown curve inside buffer cells")
      .def_property_readonly("collision_free", [](const PyTrajectory& p) { return p.tr->collision_free; },
                             "every piece inside the grid and more than uav_radius from obstacle cells")
      .def("evaluate",
           [](const PyTrajectory& p, double t) {
             const TrajectorySample s = p.tr->evaluate(t);
             return py::make_tuple(tuple3(s.position), tuple3(s.velocity), tuple3(s.acceleration));
           },
           py::arg("t"),
           "(position, velocity, acceleration) at time t seconds (clamped to [0, duration]).")
      .def("__repr__", [](const PyTrajectory& p) {
        char b[256];
        std::snprintf(b, sizeof b,
                      "Trajectory(duration=%.4f, length=%.4f, max_speed=%.4f, samples=%zu, "
                      "collision_free=%s)",
                      p.tr->duration, p.tr->length, p.tr->max_speed, p.tr->samples.size(),
                      p.tr->collision_free ? "True" : "False");
        return std::string(b);
      });

  // ---- Map ----
  py::class_<Map, std::shared_ptr<Map>>(m, "Map", R"doc(
A built safety map: the voxel grid (free 0, buffer 1, obstacle 2) and what it came from.

Make one with Map.from_config(path) or Map.from_occupancy(array, resolution). Plans run with the
GIL released; one map may be shared by any number of Python threads.)doc")
      .def_static("from_config", &mapFromConfig, py::arg("path"),
                  "The map of a config file's [map] section (and its [problem] start and goal), as "
                  "`skyplan plan` builds it. Raises ConfigError, MapError or GridError.")
      .def_static("from_occupancy", &mapFromOccupancy, py::arg("occupancy"), py::arg("resolution"),
                  py::arg("origin") = py::make_tuple(0.0, 0.0, 0.0), py::arg("buffer") = 1.0,
                  py::arg("threads") = 0u,
                  "A map from an (nx, ny, nz) array (nonzero: obstacle), cells of `resolution` "
                  "metres from `origin`; the safety buffer of `buffer` metres is computed as the C++ "
                  "maps do (applySafetyBuffer). Raises GridError or ValueError.")
      .def_property_readonly(
          "classes", [](const py::object& self) { return classesView(self.cast<std::shared_ptr<Map>>(), self); },
          "(nx, ny, nz) uint8 read-only view of the grid's storage (0 free, 1 buffer, 2 obstacle); "
          "no copy, the view keeps the map alive")
      .def("distances", &distancesAt, py::arg("points") = py::none(),
           "Exact distance (metres) to the nearest obstacle cube: at each cell centre as an (nx, ny, "
           "nz) array when `points` is None, else at each row of an (n, 3) array.")
      .def_property_readonly("shape", [](const Map& self) {
        return py::make_tuple(self.grid().nx(), self.grid().ny(), self.grid().nz());
      })
      .def_property_readonly("resolution", [](const Map& self) { return self.grid().resolution(); }, "metres per cell")
      .def_property_readonly("origin", [](const Map& self) { return tuple3(self.grid().origin()); },
                             "world (x, y, z) of the grid's corner")
      .def_property_readonly("max_corner", [](const Map& self) { return tuple3(self.grid().maxCorner()); })
      .def_property_readonly("description", [](const Map& self) { return self.map().description; })
      .def_property_readonly("buffer", [](const Map& self) { return self.map().config.buffer; },
                             "safety buffer width, metres")
      .def_property_readonly("density", [](const Map& self) { return self.map().density; })
      .def_property_readonly("build_seconds", [](const Map& self) { return self.map().build_seconds; })
      .def_property_readonly("warnings", [](const Map& self) { return self.warnings; },
                             "the config's and the source's warnings, as `skyplan map` prints them")
      .def_property_readonly("config_path", [](const Map& self) { return self.config_path; })
      .def_property_readonly("crs", [](const Map& self) { return self.map().georef.crs; },
                             "the map's CRS ('' when it has none)")
      .def_property_readonly(
          "start", [](const Map& self) -> py::object {
            if (!self.problem.has_start) return py::none();
            return tuple3(resolveProblemPoint(self.problem, self.map(), self.problem.start));
          },
          "the config's [problem] start in world coordinates, or None")
      .def_property_readonly(
          "goal", [](const Map& self) -> py::object {
            if (!self.problem.has_goal) return py::none();
            return tuple3(resolveProblemPoint(self.problem, self.map(), self.problem.goal));
          },
          "the config's [problem] goal in world coordinates, or None")
      .def("counts", [](const Map& self) {
        const VoxelGrid::Counts c = self.grid().counts();
        py::dict d;
        d["free"] = c.free;
        d["buffer"] = c.buffer;
        d["obstacle"] = c.obstacle;
        return d;
      }, "voxels per class")
      .def("to_world", [](const Map& self, const py::handle& p) {
            return tuple3(resolveProblemPoint(self.problem, self.map(), toPoint(p, "point")));
          }, py::arg("point"),
          "A point of the config's problem frame ([problem] frame) in world coordinates.")
      .def("plan",
           [](const Map& self, const py::handle& start_h, const py::handle& goal_h, const std::string& preset,
              const std::optional<SearchParams>& params, const std::optional<double>& time_limit,
              bool clearance) {
             self.checkPointUav();
             const Eigen::Vector3d start = toPoint(start_h, "start"), goal = toPoint(goal_h, "goal");
             const SearchParams p = chooseParams(preset, params);
             const SearchLimits limits = chooseLimits(time_limit);
             SearchResult r;
             {
               py::gil_scoped_release release;
               r = self.plan(start, goal, p, limits, clearance);
             }
             timeoutMessage(r, limits);
             return makeResult(std::move(r));
           },
           py::arg("start"), py::arg("goal"), py::kw_only(), py::arg("preset") = "fast",
           py::arg("params") = py::none(), py::arg("time_limit") = kDefaultPlanTimeLimit,
           py::arg("clearance") = true,
           "Plans from start to goal (world coordinates) with a preset or SearchParams (params wins); "
           "time_limit in seconds (None: no limit); clearance=False skips the min_clearance figure "
           "(inf then; it samples the path and can cost more than a fast search). Releases the "
           "GIL. A bad query is a result (status), not an exception.")
      .def("plan_many",
           [](const Map& self, const py::handle& starts_h, const py::handle& goals_h, unsigned threads,
              const std::string& preset, const std::optional<SearchParams>& params,
              const std::optional<double>& time_limit, bool clearance) {
             self.checkPointUav();
             const std::vector<Eigen::Vector3d> starts = toPoints(starts_h, "starts");
             const std::vector<Eigen::Vector3d> goals = toPoints(goals_h, "goals");
             if (starts.size() != goals.size())
               throw py::value_error("starts and goals must have as many rows (" + std::to_string(starts.size()) +
                                     " and " + std::to_string(goals.size()) + ")");
             BatchOptions options;
             options.threads = threads;
             options.params = chooseParams(preset, params);
             options.limits = chooseLimits(time_limit);
             std::vector<PlanQuery> queries(starts.size());
             for (std::size_t i = 0; i < queries.size(); ++i) queries[i] = {starts[i], goals[i]};
             std::vector<SearchResult> results;
             {
               py::gil_scoped_release release;
               results = planMany(self.grid(), queries, options, clearance ? &self.clearance() : nullptr);
             }
             py::list out;
             for (SearchResult& r : results) {
               timeoutMessage(r, options.limits);
               out.append(py::cast(makeResult(std::move(r))));
             }
             return out;
           },
           py::arg("starts"), py::arg("goals"), py::kw_only(), py::arg("threads") = 0u,
           py::arg("preset") = "fast", py::arg("params") = py::none(),
           py::arg("time_limit") = kDefaultPlanTimeLimit, py::arg("clearance") = true,
           "Plans every row of starts / goals ((n, 3) arrays) on `threads` threads (0: every core) "
           "with C++ planMany; results in input order, identical for any thread count. Releases the GIL.")
      .def("read_queries", &readQueries, py::arg("path"), py::arg("altitude") = "agl",
           "The queries of a .csv / .jsonl query file (docs/formats.md) resolved to world points as "
           "`skyplan batch` does; invalid lines are kept with their error. Raises QueryFileError.")
      .def("resolve_point",
           [](const Map& self, const py::dict& point, const std::string& altitude) {
             if (altitude != "agl" && altitude != "amsl")
               throw py::value_error("altitude must be agl or amsl, got '" + altitude + "'");
             const QueryPoint p = pointFromDict(point);
             std::optional<GeoFrame> frame;
             if (p.geo) frame = self.geoFrame();
             Eigen::Vector3d out;
             const std::string why = resolveQueryPoint(p, self.problem, self.map(), frame, altitude, out);
             if (!why.empty()) throw py::value_error(why);
             return tuple3(out);
           },
           py::arg("point"), py::arg("altitude") = "agl",
           "A query point of read_query_file (a dict) in world coordinates, as `skyplan batch` "
           "resolves it; ValueError with the reason when it cannot be (a WGS84 point on a map "
           "without CRS, ...).")
      .def("to_wgs84",
           [](const Map& self, const py::handle& points) {
             const std::vector<Eigen::Vector3d> pts = toPoints(points, "points");
             const std::optional<GeoFrame> frame = self.geoFrame();
             if (!frame) throw py::value_error("the map has no CRS (set [map] crs, see docs/formats.md)");
             py::array_t<double> out({py::ssize_t(pts.size()), py::ssize_t(4)});
             auto o = out.mutable_unchecked<2>();
             for (std::size_t i = 0; i < pts.size(); ++i) {
               const GeoWaypoint g = toGeoWaypoint(*frame, self.map().georef, pts[i]);
               o(py::ssize_t(i), 0) = g.lat;
               o(py::ssize_t(i), 1) = g.lon;
               o(py::ssize_t(i), 2) = g.alt_amsl;
               o(py::ssize_t(i), 3) = g.alt_agl;
             }
             return out;
           },
           py::arg("points"),
           "World points ((n, 3)) as an (n, 4) array of lat, lon, alt_amsl, alt_agl (maps with a CRS).")
      .def_property_readonly("vehicle_limits", [](const Map& self) { return vehicleLimits(self.vehicle); },
                             "the config's [vehicle] limits (defaults for a map without config); "
                             "Map.trajectory's default")
      .def("trajectory", &makeTrajectory, py::arg("waypoints"), py::arg("limits") = py::none(),
           py::arg("sample_dt") = 0.1, py::arg("max_deviation") = 2.0,
           "The flyable trajectory through `waypoints` (an (n, 3) array of world points or a solved "
           "PlanResult) under `limits` (None: Map.vehicle_limits), sampled every `sample_dt` "
           "seconds, corners blended within `max_deviation` metres, checked against the map's "
           "distance field: what `skyplan plan --trajectory` makes. Releases the GIL. Raises "
           "ValueError for bad waypoints, limits or options.")
      .def("export", &exportMission, py::arg("path"), py::arg("waypoints"),
           py::arg("trajectory") = py::none(), py::arg("altitude") = "home", py::arg("name") = py::none(),
           "Writes the route (an (n, 3) array of world points or a solved PlanResult) as a mission "
           "in the format of the extension (docs/formats.md, Exports): .plan, .waypoints, .geojson, "
           ".kml (maps with a CRS) or .csv. `trajectory` (Map.trajectory of the same waypoints) "
           "gives the leg speeds and the samples; `altitude` 'home' or 'amsl'; `name` defaults to "
           "the config's [problem] name. With the trajectory this is the file `skyplan plan "
           "--export` writes. Releases the GIL. Raises ExportError (unknown extension, no CRS for "
           "a geographic format), OutputError (the write) or GeoError.")
      .def("_time_plans_cpp",
           [](const Map& self, const py::handle& starts_h, const py::handle& goals_h, const std::string& preset,
              const std::optional<double>& time_limit, bool clearance) {
             const auto starts = toPoints(starts_h, "starts"), goals = toPoints(goals_h, "goals");
             if (starts.size() != goals.size()) throw py::value_error("starts and goals differ in length");
             return timePlansCpp(self, starts, goals, chooseParams(preset, std::nullopt), chooseLimits(time_limit),
                                 clearance);
           },
           py::arg("starts"), py::arg("goals"), py::arg("preset") = "fast",
           py::arg("time_limit") = kDefaultPlanTimeLimit, py::arg("clearance") = true,
           "Benchmark helper: seconds a C++ loop of Map.plan's search takes for these queries.")
      .def("__repr__", [](const Map& self) { return "<skyplan.Map " + self.map().description + ">"; });

  m.def("read_query_file", &readQueryFileDicts, py::arg("path"),
        "Every line of a .csv / .jsonl query file (docs/formats.md) as a dict {'id', 'line', "
        "'error', 'start', 'goal'} ('error' '' for a valid line); points are {'geo': False, 'x', "
        "'y', 'z'} (problem frame) or {'geo': True, 'lat', 'lon', 'alt'}. Map.resolve_point makes "
        "them world points. Raises QueryFileError.");
  m.attr("PRESETS") = py::cast(kPresets);
  m.attr("DEFAULT_TIME_LIMIT") = kDefaultPlanTimeLimit;
}

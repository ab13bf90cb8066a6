#pragma once
/// \file QueryFile.h
/// Query files of `skyplan batch` (docs/formats.md, "Query files"): many start / goal pairs for
/// one map, as CSV or JSON Lines (by the extension: .csv, .jsonl / .ndjson).
///
/// - CSV: a header naming the columns, then one query per line. The header is
///   `id,start_x,start_y,start_z,goal_x,goal_y,goal_z` (the problem frame, metres) or, for a
///   map with a CRS, `id,start_lat,start_lon,start_alt,goal_lat,goal_lon,goal_alt` (WGS84
///   degrees, altitude in metres); columns may come in any order, start and goal may use
///   different forms, and extra columns are ignored. Blank lines and lines starting with '#'
///   are skipped. No quoting: an id holds no comma.
/// - JSON Lines: one object per line, `{"id": ..., "start": [x, y, z], "goal": [x, y, z]}`, or
///   `"start": {"lat": ..., "lon": ..., "alt": ...}` for WGS84; `id` is a string or a number.
///
/// A line that is not a valid query does not stop the file: it becomes a QueryLine with `error`
/// set ("Q.csv:7: start_x is not a number: 'abc'"), so the batch reports it in place. A file
/// that cannot be read as a whole (missing, unknown extension, a CSV header without the needed
/// columns) throws QueryFileError naming the file.

#include <Eigen/Core>

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace skyplan {

class QueryFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A query's start or goal as the file gave it.
struct QueryPoint {
  bool geo = false;  ///< true: lat / lon / alt (WGS84); false: xyz in the problem frame
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero();
  double lat = 0.0, lon = 0.0, alt = 0.0;
};

struct QueryLine {
  std::string id;         ///< as written (a JSON number's text for a numeric id)
  std::size_t line = 0;   ///< 1-based line of the file
  QueryPoint start, goal;
  std::string error;      ///< "" for a valid query, else "FILE:LINE: what is wrong"
  bool valid() const { return error.empty(); }
};

/// Reads every query of a .csv or .jsonl / .ndjson file, in file order.
std::vector<QueryLine> readQueryFile(const std::string& path);
/// The same from text, the format named by `name`'s extension (for tests and stdin).
std::vector<QueryLine> parseQueryText(const std::string& text, const std::string& name);

}  // namespace skyplan

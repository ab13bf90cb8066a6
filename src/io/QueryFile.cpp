#include "skyplan/io/QueryFile.h"

#include "config/InputFile.h"
#include "skyplan/config/ConfigFile.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <map>
#include <optional>
#include <sstream>

namespace skyplan {

namespace {

using json = nlohmann::json;

/// What is wrong with one line: the line becomes an invalid query, the file goes on.
struct LineError {
  std::string message;
};
[[noreturn]] void bad(const std::string& message) { throw LineError{message}; }

/// Query files are text: 1 GB is far more queries than a batch holds in memory.
constexpr std::uint64_t kMaxQueryFileBytes = 1ull << 30;

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

enum class Format { Csv, Jsonl };

Format formatOf(const std::string& name) {
  const std::string n = lower(name);
  if (endsWith(n, ".csv")) return Format::Csv;
  if (endsWith(n, ".jsonl") || endsWith(n, ".ndjson")) return Format::Jsonl;
  throw QueryFileError(name + ": unknown query file type (use .csv, .jsonl or .ndjson)");
}

std::vector<std::string> splitLines(const std::string& text) {
  std::vector<std::string> lines;
  std::string line;
  std::istringstream in(text);
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) out.push_back(trim(field));
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

bool skipped(const std::string& line) {
  const std::string t = trim(line);
  return t.empty() || t[0] == '#';
}

/// The columns of one end (start or goal) of a CSV header: xyz, lat/lon/alt, or neither.
struct EndColumns {
  std::optional<std::size_t> x, y, z, lat, lon, alt;
  bool metric() const { return x && y && z; }
  bool geo() const { return lat && lon && alt; }
};

class CsvReader {
 public:
  explicit CsvReader(const std::string& name) : name_(name) {}

  std::vector<QueryLine> read(const std::vector<std::string>& lines) {
    std::vector<QueryLine> out;
    std::size_t n = 0;
    while (n < lines.size() && skipped(lines[n])) ++n;
    if (n == lines.size()) return out;  // no header, no queries
    header(lines[n], n + 1);
    for (++n; n < lines.size(); ++n) {
      if (skipped(lines[n])) continue;
      out.push_back(query(lines[n], n + 1));
    }
    return out;
  }

 private:
  void header(const std::string& line, std::size_t number) {
    std::string text = line;
    if (text.rfind("\xEF\xBB\xBF", 0) == 0) text.erase(0, 3);  // a UTF-8 BOM
    const std::vector<std::string> names = splitCsv(text);
    for (std::size_t i = 0; i < names.size(); ++i) {
      const std::string c = lower(names[i]);
      if (!columns_.emplace(c, i).second)
        throw QueryFileError(where(number) + "the header names column '" + names[i] + "' twice");
    }
    if (!columns_.count("id"))
      throw QueryFileError(where(number) + "the header has no 'id' column (expected " +
                           "id,start_x,start_y,start_z,goal_x,goal_y,goal_z or the _lat,_lon,_alt form)");
    for (const char* end : {"start", "goal"}) {
      EndColumns& e = std::string(end) == "start" ? start_ : goal_;
      auto col = [&](const char* axis) -> std::optional<std::size_t> {
        const auto it = columns_.find(std::string(end) + "_" + axis);
        if (it == columns_.end()) return std::nullopt;
        return it->second;
      };
      e = {col("x"), col("y"), col("z"), col("lat"), col("lon"), col("alt")};
      if (e.metric() == e.geo())
        throw QueryFileError(where(number) + "the header must give " + end + "_x," + end + "_y," +
                             end + "_z or " + end + "_lat," + end + "_lon," + end +
                             "_alt (exactly one of the two forms)");
    }
    width_ = names.size();
  }

  QueryLine query(const std::string& line, std::size_t number) {
    QueryLine q;
    q.line = number;
    const std::vector<std::string> f = splitCsv(line);
    if (columns_.at("id") < f.size()) q.id = f[columns_.at("id")];
    if (f.size() != width_) {
      q.error = where(number) + std::to_string(f.size()) + " fields, the header has " +
                std::to_string(width_);
      return q;
    }
    try {
      q.start = point(f, start_, "start", number);
      q.goal = point(f, goal_, "goal", number);
    } catch (const LineError& e) {
      q.error = e.message;
    }
    return q;
  }

  QueryPoint point(const std::vector<std::string>& f, const EndColumns& e, const std::string& end,
                   std::size_t number) const {
    auto num = [&](std::size_t col, const char* axis) {
      double v = 0.0;
      if (!parseFiniteDouble(f[col], v))
        bad(where(number) + end + "_" + axis + " is not a finite number: '" + f[col] + "'");
      return v;
    };
    QueryPoint p;
    if (e.metric()) {
      p.xyz = {num(*e.x, "x"), num(*e.y, "y"), num(*e.z, "z")};
    } else {
      p.geo = true;
      p.lat = num(*e.lat, "lat");
      p.lon = num(*e.lon, "lon");
      p.alt = num(*e.alt, "alt");
    }
    return p;
  }

  std::string where(std::size_t number) const { return name_ + ":" + std::to_string(number) + ": "; }

  std::string name_;
  std::map<std::string, std::size_t> columns_;
  EndColumns start_, goal_;
  std::size_t width_ = 0;
};

QueryPoint jsonPoint(const json& j, const std::string& end, const std::string& where) {
  QueryPoint p;
  auto finite = [&](const json& v, const std::string& what) {
    if (!v.is_number() || !std::isfinite(v.get<double>()))
      bad(where + end + what + " must be a finite number");
    return v.get<double>();
  };
  if (j.is_array()) {
    if (j.size() != 3) bad(where + "'" + end + "' must be [x, y, z], got " + std::to_string(j.size()) + " values");
    p.xyz = {finite(j[0], "[0]"), finite(j[1], "[1]"), finite(j[2], "[2]")};
    return p;
  }
  if (j.is_object()) {
    for (const char* k : {"lat", "lon", "alt"})
      if (!j.contains(k)) bad(where + "'" + end + "' has no '" + k + "' (give lat, lon and alt)");
    p.geo = true;
    p.lat = finite(j["lat"], ".lat");
    p.lon = finite(j["lon"], ".lon");
    p.alt = finite(j["alt"], ".alt");
    return p;
  }
  bad(where + "'" + end + "' must be [x, y, z] or {\"lat\", \"lon\", \"alt\"}");
}

std::vector<QueryLine> readJsonl(const std::vector<std::string>& lines, const std::string& name) {
  std::vector<QueryLine> out;
  for (std::size_t n = 0; n < lines.size(); ++n) {
    if (skipped(lines[n])) continue;
    QueryLine q;
    q.line = n + 1;
    const std::string where = name + ":" + std::to_string(n + 1) + ": ";
    try {
      const json j = json::parse(lines[n]);
      if (!j.is_object()) bad(where + "not a JSON object");
      if (const auto id = j.find("id"); id != j.end()) {
        if (id->is_string()) q.id = id->get<std::string>();
        else if (id->is_number()) q.id = id->dump();
        else bad(where + "'id' must be a string or a number");
      } else {
        bad(where + "no 'id'");
      }
      for (const char* k : {"start", "goal"})
        if (!j.contains(k)) bad(where + "no '" + k + "'");
      q.start = jsonPoint(j["start"], "start", where);
      q.goal = jsonPoint(j["goal"], "goal", where);
    } catch (const json::parse_error& e) {
      q.error = where + "not valid JSON (" + std::string(e.what()) + ")";
    } catch (const LineError& e) {
      q.error = e.message;
    }
    out.push_back(std::move(q));
  }
  return out;
}

}  // namespace

std::vector<QueryLine> parseQueryText(const std::string& text, const std::string& name) {
  const std::vector<std::string> lines = splitLines(text);
  return formatOf(name) == Format::Csv ? CsvReader(name).read(lines) : readJsonl(lines, name);
}

std::vector<QueryLine> readQueryFile(const std::string& path) {
  formatOf(path);  // an unknown extension fails before the file is read
  const std::string text = detail::readInputFile(path, "query file", kMaxQueryFileBytes,
                                         [&](const std::string& m) { throw QueryFileError(path + ": " + m); },
                                         /*allow_empty=*/true);
  return parseQueryText(text, path);
}

}  // namespace skyplan

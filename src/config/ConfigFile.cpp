#include "skyplan/config/ConfigFile.h"

#include "config/Text.h"
#include "config/InputFile.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <map>
#include <sstream>

namespace skyplan {

namespace {

using text::lower;
using text::trim;

std::string lineText(int line) { return "line " + std::to_string(line); }

}  // namespace

ConfigError::ConfigError(const std::string& file, int line, const std::string& what)
    : std::runtime_error(file + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " +
                         what),
      file_(file),
      line_(line),
      message_(what) {}

std::string ConfigNote::text() const {
  return file + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " + message;
}

const std::vector<std::string>& knownConfigSections() {
  static const std::vector<std::string> s{"problem", "map", "vehicle", "benchmark", "planner",
                                                 "geofence", "airspace"};
  return s;
}

const std::vector<std::string>& knownConfigKeys() {
  // The parsers: parseProblemConfig, parseVehicleConfig (skyplan/map/UrbanMap.h), parseMapConfig
  // (skyplan/source/MapSource.h, with parseCityMapKeys), parseBenchmarkConfig
  // (skyplan/bench/BenchmarkConfig.h). A test reads every key through them and checks that none
  // is left unread and none read is missing here.
  static const std::vector<std::string> k{
      "problem.name", "problem.start.x", "problem.start.y", "problem.start.z",
      "problem.goal.x", "problem.goal.y", "problem.goal.z", "problem.objective",
      "problem.frame",
      "problem.start.lat", "problem.start.lon", "problem.start.alt", "problem.goal.lat",
      "problem.goal.lon", "problem.goal.alt", "problem.altitude",
      "map.crs", "map.origin", "map.vertical_datum", "map.ground_z", "map.ground_altitude",
      "map.source", "map.size", "map.resolution", "map.density", "map.seed", "map.footprint",
      "map.height", "map.spacing", "map.buffer", "map.unknown", "map.mem_limit",
      "map.extent", "map.margin", "map.headroom", "map.ground", "map.lod", "map.level_height",
      "map.storey_height", "map.height_key", "map.missing_height", "map.max_height",
      "benchmark.time_limit", "benchmark.mem_limit", "benchmark.run_count",
      "benchmark.simplify", "benchmark.save_paths", "benchmark.output",
      "benchmark.update_interval", "benchmark.seed", "benchmark.export_paths",
      "vehicle.uav_radius", "vehicle.max_speed", "vehicle.max_accel", "vehicle.max_climb",
      "vehicle.max_descent",
      "airspace.ceiling", "airspace.floor", "airspace.altitude"};
  return k;
}

std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] != b[j - 1] ? 1u : 0u)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string nearestName(const std::string& name, const std::vector<std::string>& candidates,
                        std::size_t max_distance) {
  std::string best;
  std::size_t bestD = max_distance + 1;
  const std::string low = lower(name);
  for (const auto& c : candidates) {
    const std::size_t d = editDistance(low, lower(c));
    if (d < bestD) {
      bestD = d;
      best = c;
    }
  }
  return best;
}

std::vector<ConfigNote> unknownConfigKeys(const ConfigFile& cfg) {
  const auto& sections = knownConfigSections();
  const auto& keys = knownConfigKeys();
  auto known = [](const std::vector<std::string>& v, const std::string& s) {
    return std::find(v.begin(), v.end(), s) != v.end();
  };
  auto sectionOf = [](const std::string& name) { return name.substr(0, name.find('.')); };
  std::vector<ConfigNote> out;
  std::string list;
  for (const auto& s : sections)
    list += (list.empty() ? "[" : ", [") + (s == "geofence" ? std::string("geofence.NAME") : s) + "]";
  for (const ConfigSection& h : cfg.headers()) {
    const std::string s = sectionOf(h.name);
    if (known(sections, s)) continue;
    const std::string near = nearestName(s, sections);
    out.push_back({cfg.name(), h.line,
                   "unknown section [" + h.name + "] (ignored, with its keys); " +
                       (near.empty() ? "the sections are " + list : "did you mean [" + near + "]?")});
  }
  for (const ConfigEntry& e : cfg.entries()) {
    if (e.line == 0) continue;  // command-line overrides are the tools' own keys
    const auto dot = e.key.find('.');
    if (dot == std::string::npos) {
      out.push_back({cfg.name(), e.line,
                     "key '" + e.key + "' is outside any section (ignored); put it under one of " +
                         list});
      continue;
    }
    const std::string s = e.key.substr(0, dot);
    // [geofence.NAME] keys are checked by their parser (skyplan/source/Geofence.h), which refuses
    // an unknown one: a misspelt fence key must not be dropped with a warning.
    if (s == "planner" || s == "geofence" || !known(sections, s) || known(keys, e.key)) continue;
    std::string near = nearestName(e.key, keys);
    if (near.empty()) {
      // The same key in another section ("map.time_limit" for "benchmark.time_limit").
      const std::string bare = e.key.substr(dot + 1);
      for (const auto& k : keys)
        if (k.substr(k.find('.') + 1) == bare) near = k;
    }
    out.push_back({cfg.name(), e.line,
                   "unknown key '" + e.key + "' (ignored)" +
                       (near.empty() ? std::string() : "; did you mean '" + near + "'?")});
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const ConfigNote& a, const ConfigNote& b) { return a.line < b.line; });
  return out;
}

bool parseFiniteDouble(const std::string& text, double& out) {
  const std::string t = trim(text);
  if (t.empty()) return false;
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(t.c_str(), &end);
  if (end != t.c_str() + t.size() || errno == ERANGE || !std::isfinite(v)) return false;
  out = v;
  return true;
}

ConfigFile ConfigFile::load(const std::string& path) {
  // Regular files only, at most detail::kMaxTextFileBytes (docs/formats.md).
  const std::string text = detail::readInputFile(
      path, "config file", detail::kMaxTextFileBytes,
      [&](const std::string& m) { throw ConfigError(path, 0, m); }, /*allow_empty=*/true);
  if (trim(text).empty()) throw ConfigError(path, 0, "config file is empty");
  return parse(text, path);
}

ConfigFile ConfigFile::parse(const std::string& text_in, const std::string& name) {
  std::string text = text_in;
  // A UTF-8 byte-order mark (editors on Windows write one) is not part of the first line.
  if (text.compare(0, 3, "\xEF\xBB\xBF") == 0) text.erase(0, 3);
  if (text.compare(0, 2, "\xFF\xFE") == 0 || text.compare(0, 2, "\xFE\xFF") == 0) {
    throw ConfigError(name, 0, "config file is UTF-16 (it starts with a UTF-16 byte-order mark): "
                               "save it as UTF-8 or ASCII");
  }
  if (text.find('\0') != std::string::npos) {
    throw ConfigError(name, 0, "config file contains a NUL byte: not a text file");
  }
  ConfigFile cfg;
  cfg.name_ = name;
  std::map<std::string, int> firstKeyLine;      // key -> first line (outside [planner])
  std::map<std::string, int> firstSectionLine;  // section -> header line
  // [planner]: "type =" starts an instance; its parameters must not repeat within it.
  std::map<std::string, std::map<std::string, int>> instanceParams;  // type -> key -> line
  std::istringstream in(text);
  std::string raw, section;
  int n = 0;
  while (std::getline(in, raw)) {
    ++n;
    std::string s = raw;
    const auto hash = s.find('#');
    if (hash != std::string::npos) s.erase(hash);
    s = trim(s);
    if (s.empty()) continue;
    if (s.front() == '[') {
      if (s.back() != ']') {
        throw ConfigError(name, n, "invalid section header '" + trim(raw) +
                                       "': expected '[name]'");
      }
      section = lower(trim(s.substr(1, s.size() - 2)));
      while (!section.empty() && section.back() == '.') section.pop_back();
      if (section.empty()) throw ConfigError(name, n, "empty section name '" + s + "'");
      const auto [it, fresh] = firstSectionLine.emplace(section, n);
      if (!fresh) {
        throw ConfigError(name, n, "section [" + section + "] given twice (first at " +
                                       lineText(it->second) + "); merge the two");
      }
      cfg.headers_.push_back({section, n});
      continue;
    }
    const auto eq = s.find('=');
    if (eq == std::string::npos) {
      throw ConfigError(name, n, "invalid line '" + trim(raw) +
                                     "': expected '[section]', 'key = value' or a '#' comment");
    }
    const std::string key = trim(s.substr(0, eq));
    if (key.empty()) throw ConfigError(name, n, "invalid line '" + trim(raw) + "': no key before '='");
    ConfigEntry e;
    e.key = section.empty() ? key : section + "." + key;
    e.value = trim(s.substr(eq + 1));
    e.line = n;
    const bool planner = e.key.compare(0, 8, "planner.") == 0;
    if (planner) {
      const std::string rest = e.key.substr(8);
      const auto dot = rest.find('.');
      if (dot == std::string::npos) {
        instanceParams[rest].clear();  // a new instance of this type
      } else {
        const auto [it, fresh] = instanceParams[rest.substr(0, dot)].emplace(e.key, n);
        if (!fresh) {
          throw ConfigError(name, n, e.key + " given twice for one planner instance (first at " +
                                         lineText(it->second) + ")");
        }
      }
    } else {
      const auto [it, fresh] = firstKeyLine.emplace(e.key, n);
      if (!fresh) {
        throw ConfigError(name, n, e.key + " given twice (first at " + lineText(it->second) +
                                       "); keep one");
      }
    }
    cfg.entries_.push_back(std::move(e));
  }
  cfg.used_.assign(cfg.entries_.size(), false);
  return cfg;
}

const ConfigEntry* ConfigFile::find(const std::string& key) const {
  asked_.insert(key);
  for (auto it = entries_.rbegin(); it != entries_.rend(); ++it)
    if (it->key == key) return &*it;
  return nullptr;
}

std::vector<ConfigEntry> ConfigFile::section(const std::string& section) const {
  std::vector<ConfigEntry> out;
  const std::string prefix = section + ".";
  for (const auto& e : entries_)
    if (e.key.compare(0, prefix.size(), prefix) == 0) out.push_back(e);
  return out;
}

std::vector<std::string> ConfigFile::sections() const {
  std::vector<std::string> out;
  for (const auto& e : entries_) {
    const auto dot = e.key.find('.');
    const std::string s = dot == std::string::npos ? std::string() : e.key.substr(0, dot);
    if (std::find(out.begin(), out.end(), s) == out.end()) out.push_back(s);
  }
  return out;
}

void ConfigFile::set(const std::string& key, const std::string& value) {
  entries_.push_back({key, trim(value), 0});
  used_.push_back(false);
}

void ConfigFile::markUsed(const std::string& key) const {
  for (std::size_t i = 0; i < entries_.size(); ++i)
    if (entries_[i].key == key) used_[i] = true;
}

std::vector<ConfigEntry> ConfigFile::unused() const {
  std::vector<ConfigEntry> out;
  for (std::size_t i = 0; i < entries_.size(); ++i)
    if (!used_[i]) out.push_back(entries_[i]);
  return out;
}

std::vector<std::string> ConfigFile::askedKeys() const {
  return std::vector<std::string>(asked_.begin(), asked_.end());
}

std::string ConfigFile::where(const std::string& key) const {
  const ConfigEntry* e = find(key);
  if (e && e->line > 0) return name_ + ":" + std::to_string(e->line);
  return name_;
}

void ConfigFile::fail(const std::string& key, const std::string& message) const {
  const ConfigEntry* e = find(key);
  const bool fromCli = e && e->line == 0;
  throw ConfigError(name_, e ? e->line : 0,
                    "key '" + key + "'" + (fromCli ? " (from the command line)" : "") + ": " +
                        message);
}

std::string ConfigFile::getString(const std::string& key) const {
  const ConfigEntry* e = find(key);
  if (!e) fail(key, "missing required key");
  markUsed(key);
  return e->value;
}

std::string ConfigFile::getStringOr(const std::string& key, const std::string& fallback) const {
  return has(key) ? getString(key) : fallback;
}

double ConfigFile::getDouble(const std::string& key) const {
  const std::string v = getString(key);
  double d = 0.0;
  if (!parseFiniteDouble(v, d)) fail(key, "expected a finite number, got '" + v + "'");
  return d;
}

double ConfigFile::getDoubleOr(const std::string& key, double fallback) const {
  return has(key) ? getDouble(key) : fallback;
}

long long ConfigFile::getInt(const std::string& key) const {
  const std::string v = getString(key);
  errno = 0;
  char* end = nullptr;
  const long long n = std::strtoll(v.c_str(), &end, 10);
  if (v.empty() || end != v.c_str() + v.size() || errno == ERANGE)
    fail(key, "expected an integer, got '" + v + "'");
  return n;
}

long long ConfigFile::getIntOr(const std::string& key, long long fallback) const {
  return has(key) ? getInt(key) : fallback;
}

bool ConfigFile::getBool(const std::string& key) const {
  const std::string v = lower(getString(key));
  if (v == "1" || v == "true" || v == "yes" || v == "on") return true;
  if (v == "0" || v == "false" || v == "no" || v == "off") return false;
  fail(key, "expected a boolean (1/0, true/false, yes/no, on/off), got '" + v + "'");
}

bool ConfigFile::getBoolOr(const std::string& key, bool fallback) const {
  return has(key) ? getBool(key) : fallback;
}

std::vector<double> ConfigFile::getDoubles(const std::string& key, std::size_t count) const {
  std::string v = getString(key);
  std::replace(v.begin(), v.end(), ',', ' ');
  std::istringstream in(v);
  std::vector<double> out;
  std::string tok;
  while (in >> tok) {
    double d = 0.0;
    if (!parseFiniteDouble(tok, d)) fail(key, "expected finite numbers, got '" + tok + "'");
    out.push_back(d);
  }
  if (count != 0 && out.size() != count) {
    fail(key, "expected " + std::to_string(count) + " numbers, got " + std::to_string(out.size()));
  }
  if (out.empty()) fail(key, "expected numbers, got an empty value");
  return out;
}

}  // namespace skyplan

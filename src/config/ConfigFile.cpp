#include "skyplan/config/ConfigFile.h"

#include "config/Text.h"
#include "map/MapFileUtil.h"

#include <boost/program_options/options_description.hpp>
#include <boost/program_options/parsers.hpp>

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

/// The line of each occurrence of each key, in order, found by the same rules Boost applies
/// (comments from '#', [section] prefixes, "name = value").
std::map<std::string, std::vector<int>> keyLines(const std::string& text,
                                                 std::vector<std::pair<int, std::string>>& bad) {
  std::map<std::string, std::vector<int>> lines;
  std::istringstream in(text);
  std::string raw, prefix;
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
        bad.emplace_back(n, raw);
        continue;
      }
      prefix = trim(s.substr(1, s.size() - 2)) + ".";
      continue;
    }
    const auto eq = s.find('=');
    if (eq == std::string::npos) {
      bad.emplace_back(n, raw);
      continue;
    }
    lines[prefix + trim(s.substr(0, eq))].push_back(n);
  }
  return lines;
}

}  // namespace

ConfigError::ConfigError(const std::string& file, int line, const std::string& what)
    : std::runtime_error(file + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " +
                         what),
      file_(file),
      line_(line),
      message_(what) {}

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

ConfigFile ConfigFile::parse(const std::string& text, const std::string& name) {
  if (text.find('\0') != std::string::npos) {
    throw ConfigError(name, 0, "config file contains a NUL byte: not a text file");
  }
  std::vector<std::pair<int, std::string>> bad;
  auto lines = keyLines(text, bad);
  if (!bad.empty()) {
    throw ConfigError(name, bad.front().first,
                      "invalid line '" + trim(bad.front().second) +
                          "': expected '[section]', 'key = value' or a '#' comment");
  }
  namespace po = boost::program_options;
  po::options_description none;
  std::istringstream in(text);
  po::parsed_options parsed(&none);
  try {
    parsed = po::parse_config_file(in, none, /*allow_unregistered=*/true);
  } catch (const std::exception& e) {
    throw ConfigError(name, 0, std::string("cannot parse config: ") + e.what());
  }
  ConfigFile cfg;
  cfg.name_ = name;
  std::map<std::string, std::size_t> seen;
  for (const auto& opt : parsed.options) {
    ConfigEntry e;
    e.key = opt.string_key;
    e.value = opt.value.empty() ? std::string() : trim(opt.value.front());
    const auto it = lines.find(e.key);
    const std::size_t nth = seen[e.key]++;
    if (it != lines.end() && nth < it->second.size()) e.line = it->second[nth];
    cfg.entries_.push_back(std::move(e));
  }
  cfg.used_.assign(cfg.entries_.size(), false);
  return cfg;
}

const ConfigEntry* ConfigFile::find(const std::string& key) const {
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

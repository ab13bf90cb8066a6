#pragma once
/// \file ConfigFile.h
/// OMPL.app-style INI configuration files ([problem], [benchmark], [planner], [map] ...): the one
/// reader every skyplan tool uses (skyplan map / plan / probe, planbench), with the line of every
/// key so that every error names the file and the line. Keys are "section.key"
/// ("problem.start.x"); values are strings; typed getters validate and throw ConfigError.
///
/// The syntax is Boost.ProgramOptions' config-file syntax (as OMPL.app reads it), made strict:
/// - `#` starts a comment anywhere on a line; blank lines are skipped; a UTF-8 byte-order mark at
///   the start of the file is skipped (a UTF-16 file is refused, naming the encoding);
/// - `[name]` starts a section; section names are case-insensitive and blanks inside the
///   brackets are ignored (`[ MAP ]` is `[map]`); `[]` is an error;
/// - `key = value`: key and value are trimmed; an empty key is an error;
/// - a section given twice is an error naming both lines; a key given twice is an error naming
///   both lines, except in [planner], where `type =` makes a new instance (so `rrtstar =` may
///   come twice) and a parameter given twice for one instance is the error.
/// Unknown sections and keys are warnings, reported by unknownConfigKeys (and, with the keys a
/// map source ignores, by skyplan::configWarnings in skyplan/map/UrbanMap.h).

#include <cstddef>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace skyplan {

/// A configuration error with the file and line it concerns (line 0: no particular line).
class ConfigError : public std::runtime_error {
 public:
  ConfigError(const std::string& file, int line, const std::string& what);
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  /// The bare message, without the "file:line: " prefix that what() carries.
  const std::string& message() const { return message_; }

 private:
  std::string file_;
  int line_;
  std::string message_;
};

struct ConfigEntry {
  std::string key;    ///< "section.key"
  std::string value;  ///< trimmed, comments removed; may be empty
  int line = 0;       ///< 1-based line in the file; 0 for an override from the command line
};

/// A non-fatal finding about a config file (an unknown key, a key the source ignores).
struct ConfigNote {
  std::string file;
  int line = 0;  ///< 0: no particular line
  std::string message;
  /// "file:line: message" ("file: message" when the line is 0)
  std::string text() const;
};

/// A `[section]` header of a file: its name as read (lower case, trimmed) and its line.
struct ConfigSection {
  std::string name;
  int line = 0;
};

class ConfigFile {
 public:
  ConfigFile() = default;
  /// Reads and parses a file. Throws ConfigError for a missing, unreadable or empty file, a
  /// directory, or a syntax error (with its line).
  static ConfigFile load(const std::string& path);
  /// Parses text; `name` stands for the file in messages.
  static ConfigFile parse(const std::string& text, const std::string& name);

  const std::string& name() const { return name_; }
  const std::vector<ConfigEntry>& entries() const { return entries_; }

  bool has(const std::string& key) const { return find(key) != nullptr; }
  /// The last entry with this key (later keys override earlier ones), or nullptr.
  const ConfigEntry* find(const std::string& key) const;
  /// Entries of one section in file order ("planner" gives "planner.rrtstar", ...).
  std::vector<ConfigEntry> section(const std::string& section) const;
  /// Names of all sections that appear.
  std::vector<std::string> sections() const;
  /// The `[section]` headers in file order (also those without keys).
  const std::vector<ConfigSection>& headers() const { return headers_; }

  /// Adds or replaces a key (a command-line override, line 0).
  void set(const std::string& key, const std::string& value);

  // Typed getters. Each marks the key as used; the *Or forms return the fallback when absent.
  // Errors (wrong type, NaN/infinity, trailing garbage, wrong count) throw ConfigError naming
  // the file, the line and the key.
  std::string getString(const std::string& key) const;
  std::string getStringOr(const std::string& key, const std::string& fallback) const;
  double getDouble(const std::string& key) const;
  double getDoubleOr(const std::string& key, double fallback) const;
  long long getInt(const std::string& key) const;
  long long getIntOr(const std::string& key, long long fallback) const;
  bool getBool(const std::string& key) const;  ///< 1/0, true/false, yes/no, on/off
  bool getBoolOr(const std::string& key, bool fallback) const;
  /// Whitespace- or comma-separated finite numbers, exactly `count` of them (count 0: any).
  std::vector<double> getDoubles(const std::string& key, std::size_t count = 0) const;

  /// Throws a ConfigError located at `key`'s line (or line 0 when the key is absent).
  [[noreturn]] void fail(const std::string& key, const std::string& message) const;
  /// "file:line" for a key (just "file" when absent or from the command line).
  std::string where(const std::string& key) const;

  /// Marks a key as known without reading it.
  void markUsed(const std::string& key) const;
  /// Entries never read nor marked: the unknown keys a tool should warn about.
  std::vector<ConfigEntry> unused() const;
  /// Every key looked up so far (has, find, the getters), present or not, sorted: what the
  /// parsers ask for (a test checks it against knownConfigKeys).
  std::vector<std::string> askedKeys() const;

 private:
  std::string name_;
  std::vector<ConfigEntry> entries_;
  std::vector<ConfigSection> headers_;
  mutable std::vector<bool> used_;
  mutable std::set<std::string> asked_;
};

/// The sections the skyplan tools read: problem, map, vehicle, benchmark, planner, geofence
/// ([geofence.NAME], one per fence) and airspace (skyplan/source/Geofence.h).
const std::vector<std::string>& knownConfigSections();
/// Every key of [problem], [map] and [benchmark] that a skyplan tool reads ("map.seed", ...;
/// docs/formats.md lists them). [planner] is open: its keys are planner types and their
/// parameters, which planbench checks against its registry (an unknown planner is an error).
const std::vector<std::string>& knownConfigKeys();

/// Warnings for what no tool reads, the same for every tool: an unknown section (once, at its
/// header: "unknown section [maps] (ignored); did you mean [map]?"), a key outside any section,
/// and an unknown key of [problem] / [map] / [benchmark] ("unknown key 'map.resoluton'
/// (ignored); did you mean 'map.resolution'?"). Suggestions: the known name at edit distance
/// <= 2 (ignoring case), or the same key in another section.
std::vector<ConfigNote> unknownConfigKeys(const ConfigFile& cfg);

/// Levenshtein distance (insertions, deletions, substitutions).
std::size_t editDistance(const std::string& a, const std::string& b);
/// The candidate nearest to `name` at edit distance <= max_distance (ignoring ASCII case; the
/// first of equals), or "" when none is that near.
std::string nearestName(const std::string& name, const std::vector<std::string>& candidates,
                        std::size_t max_distance = 2);

/// Parses a double from a whole string (no trailing garbage); false for NaN, infinity or junk.
bool parseFiniteDouble(const std::string& text, double& out);

}  // namespace skyplan

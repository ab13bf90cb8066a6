#pragma once
/// \file ConfigFile.h
/// OMPL.app-style INI configuration files ([problem], [benchmark], [planner], [map] ...), read
/// with Boost.ProgramOptions as OMPL.app reads them, plus what Boost does not keep: the line of
/// every key, so that every error names the file and the line. Keys are "section.key"
/// ("problem.start.x"); values are strings; typed getters validate and throw ConfigError.

#include <cstddef>
#include <optional>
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

 private:
  std::string name_;
  std::vector<ConfigEntry> entries_;
  mutable std::vector<bool> used_;
};

/// Parses a double from a whole string (no trailing garbage); false for NaN, infinity or junk.
bool parseFiniteDouble(const std::string& text, double& out);

}  // namespace skyplan

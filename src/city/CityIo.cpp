#include "city/CityIo.h"

#include <cctype>
#include <fstream>
#include <sstream>
#include <sys/stat.h>

namespace skyplan {
namespace city_detail {

void fail(const std::string& name, const std::string& what) {
  throw MapError(name + ": " + what);
}

std::string baseName(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

std::string readWholeFile(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) fail(path, "cannot open file (no such file)");
  if (S_ISDIR(st.st_mode)) fail(path, "is a directory, not a city model file");
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "cannot open file for reading");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) fail(path, "read error");
  std::string s = text.str();
  bool blank = true;
  for (char c : s) {
    if (!std::isspace(static_cast<unsigned char>(c))) {
      blank = false;
      break;
    }
  }
  if (blank) fail(path, "empty file");
  return s;
}

nlohmann::json parseJson(const std::string& text, const std::string& name) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    std::string what = e.what();
    // Drop nlohmann's "[json.exception.parse_error.101] " tag; keep "parse error at line L, ...".
    const auto close = what.find("] ");
    if (what.rfind("[json.exception", 0) == 0 && close != std::string::npos)
      what = what.substr(close + 2);
    fail(name, "invalid JSON: " + what);
  } catch (const nlohmann::json::exception& e) {
    // E.g. out_of_range.406 "number overflow parsing '1E999'": also bad input, not a crash.
    std::string what = e.what();
    const auto close = what.find("] ");
    if (what.rfind("[json.exception", 0) == 0 && close != std::string::npos)
      what = what.substr(close + 2);
    fail(name, "invalid JSON: " + what);
  }
}

}  // namespace city_detail
}  // namespace skyplan

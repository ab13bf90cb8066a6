#include "map/MapFileUtil.h"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <sys/stat.h>

namespace skyplan::detail {

std::string readWholeFile(const std::string& path, const std::string& what, bool allow_empty) {
  struct stat st {};
  if (path.empty()) throw MapError("no " + what + " file given (empty path)");
  if (::stat(path.c_str(), &st) != 0) {
    throw MapError(path + ": cannot open " + what + ": " + std::strerror(errno));
  }
  if (S_ISDIR(st.st_mode)) throw MapError(path + ": is a directory, not a " + what);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw MapError(path + ": cannot open " + what + " for reading");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw MapError(path + ": read error in " + what);
  std::string text = ss.str();
  if (!allow_empty && text.empty()) throw MapError(path + ": " + what + " is empty");
  return text;
}

}  // namespace skyplan::detail

#include "map/MapFileUtil.h"

#include <fstream>
#include <sstream>
#include <string>

#include <sys/stat.h>

namespace skyplan::detail {

std::string readWholeFile(const std::string& path, const std::string& what, bool allow_empty,
                          std::uint64_t max_bytes) {
  return readInputFile(path, what, max_bytes,
                       [&](const std::string& m) { throw MapError(path + ": " + m); }, allow_empty);
}

std::uint64_t inputFileSize(const std::string& path, const std::string& what) {
  return regularInputFileSize(path, what,
                              [&](const std::string& m) { throw MapError(path + ": " + m); });
}

std::string regularFileHead(const std::string& path, std::size_t max_bytes) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) return {};
  std::ifstream in(path, std::ios::binary);
  std::string head(max_bytes, '\0');
  in.read(&head[0], static_cast<std::streamsize>(max_bytes));
  head.resize(static_cast<std::size_t>(in.gcount()));
  return head;
}

std::string outOfMemoryMessage(const std::string& path, const std::string& what) {
  std::string size;
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode)) {
    size = " (a " + megabytes(double(st.st_size)) + " file";
    // A Moving AI .3dmap declares its grid on its first line: say how large that grid is.
    std::istringstream words(regularFileHead(path));
    std::string word;
    double x = 0, y = 0, z = 0;
    if (words >> word >> x >> y >> z && word == "voxel")
      size += ", whose " + std::to_string(static_cast<long long>(x)) + "x" +
              std::to_string(static_cast<long long>(y)) + "x" + std::to_string(static_cast<long long>(z)) +
              " grid needs about " + megabytes(x * y * z);
    size += ")";
  }
  return path + ": out of memory while reading the " + what + size +
         ": lower the resolution or the extent, or free memory";
}

}  // namespace skyplan::detail

#include "skyplan/config/AtomicFile.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <unistd.h>

namespace skyplan {

namespace {
std::string tempNameFor(const std::string& path) {
  return path + ".tmp." + std::to_string(::getpid());
}
}  // namespace

void writePathAtomically(const std::string& path,
                         const std::function<bool(const std::string&)>& write) {
  const std::string tmp = tempNameFor(path);
  bool ok = false;
  try {
    ok = write(tmp);
  } catch (...) {
    std::remove(tmp.c_str());
    throw;
  }
  if (!ok) {
    std::remove(tmp.c_str());
    throw OutputError("cannot write '" + path + "'");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(tmp.c_str());
    throw OutputError("cannot write '" + path + "': " + why);
  }
}

void writeFileAtomically(const std::string& path,
                         const std::function<void(std::ostream&)>& write) {
  writePathAtomically(path, [&](const std::string& tmp) {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw OutputError("cannot open '" + path + "' for writing: " + std::strerror(errno));
    write(out);
    out.flush();
    return static_cast<bool>(out);
  });
}

void writeFileAtomically(const std::string& path, const std::string& content) {
  writeFileAtomically(path, [&](std::ostream& out) { out << content; });
}

}  // namespace skyplan

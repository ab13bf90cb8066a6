#pragma once
// Helpers of the hardening tests: temporary files, file slurping, running a tool.
#include "common/TestUtil.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace skyplan {
namespace hardening {

inline std::string data(const std::string& f) { return std::string(SKYPLAN_DATA_DIR) + "/" + f; }
inline std::string tmp(const std::string& f) {
  return std::string(SKYPLAN_BINARY_DIR) + "/hardening_" + f;
}
inline std::string slurp(const std::string& p) { return testutil::readFile(p); }
inline std::string write(const std::string& name, const std::string& bytes) {
  const std::string p = tmp(name);
  std::ofstream(p, std::ios::binary | std::ios::trunc) << bytes;
  return p;
}

using testutil::expectThrowWith;

struct ToolRun {
  int code = -1;
  std::string out, err;
};

/// Runs `tool args` with stdout and stderr captured.
inline ToolRun runTool(const std::string& tool, const std::string& args) {
  // Per process: ctest runs the tests of one binary in parallel processes.
  const std::string id = std::to_string(::getpid());
  const std::string o = tmp("tool_stdout_" + id), e = tmp("tool_stderr_" + id);
  const std::string cmd = tool + " " + args + " >" + o + " 2>" + e;
  const int st = std::system(cmd.c_str());
  ToolRun r;
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  r.out = slurp(o);
  r.err = slurp(e);
  return r;
}

}  // namespace hardening
}  // namespace skyplan

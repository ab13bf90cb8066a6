// planbench: benchmarks skyplan's improved A*, the traditional A* and OMPL's planners on one city
// (see skyplan/bench/PlanbenchCli.h and docs/planbench.md). A thin main over the library.
#include "skyplan/bench/PlanbenchCli.h"

#include <iostream>
#include <string>
#include <vector>

#include <unistd.h>

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  return skyplan::planbenchMain(args, std::cout, std::cerr, ::isatty(STDERR_FILENO) != 0);
}

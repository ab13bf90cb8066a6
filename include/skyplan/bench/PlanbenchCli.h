#pragma once
/// \file PlanbenchCli.h
/// The `planbench` command line, as a library function so that the executable stays a thin
/// main and the tests can run it in-process.
///
///   planbench FILE.cfg [--runs N] [--time-limit S] [--output DIR] [--planners a,b,...]
///             [--seed N] [--quiet]
///   planbench --paper FILE.cfg... [--runs N]
///   planbench --list-planners
///
/// Exit codes: 0 ok, 1 bad input (`planbench: error: FILE:LINE: ...`) or an output folder that
/// cannot be written or is locked by another planbench, 2 usage, 128 + signal after SIGINT /
/// SIGTERM (the runs done so far are written, see RunOptions::stop).

#include <iosfwd>
#include <string>
#include <vector>

namespace skyplan {

/// Runs planbench with `args` (without the program name). The summary goes to `out`; progress,
/// warnings and errors go to `err`. `err_is_terminal` makes the progress line update in place.
int planbenchMain(const std::vector<std::string>& args, std::ostream& out, std::ostream& err,
                  bool err_is_terminal = false);

}  // namespace skyplan

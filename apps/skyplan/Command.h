#pragma once
// The `skyplan` tool's subcommands register themselves here; main.cpp dispatches on argv[1].
#include <functional>
#include <map>
#include <string>

namespace skyplan_app {

struct Command {
  std::string summary;
  std::function<int(int argc, char** argv)> run;  ///< argv[0] is the subcommand name
};

std::map<std::string, Command>& commands();

struct RegisterCommand {
  RegisterCommand(const std::string& name, const std::string& summary,
                  std::function<int(int, char**)> run) {
    commands()[name] = Command{summary, std::move(run)};
  }
};

}  // namespace skyplan_app

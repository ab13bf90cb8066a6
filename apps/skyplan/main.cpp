// skyplan: map, plan and scenario tools over the skyplan library. Each subcommand lives in its
// own file (cmd_<name>.cpp) and registers itself.
#include "Command.h"

#include <exception>
#include <iostream>
#include <new>

namespace skyplan_app {
std::map<std::string, Command>& commands() {
  static std::map<std::string, Command> table;
  return table;
}
}  // namespace skyplan_app

int main(int argc, char** argv) {
  auto& table = skyplan_app::commands();
  auto usage = [&](std::ostream& os) {
    os << "usage: skyplan <command> [options]\n\ncommands:\n";
    for (const auto& [name, cmd] : table) os << "  " << name << "  " << cmd.summary << "\n";
    os << "\n'skyplan <command> --help' describes one command.\n";
  };
  if (argc < 2) {
    usage(std::cerr);
    return 2;
  }
  const std::string name = argv[1];
  if (name == "--help" || name == "-h" || name == "help") {
    usage(std::cout);
    return 0;
  }
  const auto it = table.find(name);
  if (it == table.end()) {
    std::cerr << "skyplan: unknown command '" << name << "'\n";
    usage(std::cerr);
    return 2;
  }
  try {
    return it->second.run(argc - 1, argv + 1);
  } catch (const std::bad_alloc&) {
    // Map loads report their own (MapError naming the file and the size); this is the rest.
    std::cerr << "skyplan " << name << ": error: out of memory\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "skyplan " << name << ": error: " << e.what() << "\n";
    return 1;
  }
}

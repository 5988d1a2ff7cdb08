// cdpm-design: the offline toolchain's command. `cdpm-design help` lists the subcommands.
#include <algorithm>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "cdpm/design/heap_reuse.h"
#include "command.h"

namespace cdpm::cli {

std::vector<Command>& Commands() {
  static std::vector<Command> commands;
  return commands;
}

namespace {

int PrintHelp() {
  auto commands = Commands();
  std::sort(commands.begin(), commands.end(),
            [](const Command& a, const Command& b) { return a.name < b.name; });
  std::printf("usage: cdpm-design COMMAND [options]   (cdpm-design COMMAND --help for its options)\n\n"
              "commands:\n");
  for (const auto& c : commands) std::printf("  %-12s %s\n", c.name.c_str(), c.summary.c_str());
  return 0;
}

}  // namespace
}  // namespace cdpm::cli

int main(int argc, char** argv) {
  using cdpm::cli::Commands;
  cdpm::KeepFreedHeapMemoryForReuse();  // before any worker thread exists
  if (argc < 2) {
    cdpm::cli::PrintHelp();
    return 2;
  }
  const std::string name = argv[1];
  if (name == "help" || name == "--help" || name == "-h") return cdpm::cli::PrintHelp();
  const std::vector<std::string> args(argv + 2, argv + argc);
  for (const auto& command : Commands()) {
    if (command.name != name) continue;
    try {
      return command.run(args);
    } catch (const std::exception& e) {
      // One line, never a stack trace: the message names what is wrong and where.
      std::fprintf(stderr, "cdpm-design %s: error: %s\n", name.c_str(), e.what());
      return 1;
    }
  }
  std::fprintf(stderr, "cdpm-design: unknown command '%s' (see cdpm-design help)\n", name.c_str());
  return 2;
}

#pragma once
// A subcommand of cdpm-design. Each lives in its own file in design/cli/ and registers itself:
//   static const cdpm::cli::Registration kModes{{"modes", "natural frequencies ...", &RunModes}};
#include <string>
#include <vector>

namespace cdpm::cli {

struct Command {
  std::string name;
  std::string summary;                               // one line, shown by `cdpm-design help`
  int (*run)(const std::vector<std::string>& args);  // args after the command name; returns exit code
};

std::vector<Command>& Commands();  // sorted by name when listed

struct Registration {
  explicit Registration(Command command) { Commands().push_back(std::move(command)); }
};

}  // namespace cdpm::cli

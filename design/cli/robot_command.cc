// cdpm-design robot: prints a robot description (validated) and its fingerprint.
#include <cstdio>

#include "arg_parser.h"
#include "cdpm/runtime/robot_description.h"
#include "command.h"

namespace cdpm::cli {
namespace {

int RunRobot(const std::vector<std::string>& args) {
  ArgParser parser("robot",
                   "Validates a robot file (or the embedded paper case) and prints it in the robot\n"
                   "file format, followed by its fingerprint on stderr.");
  parser.AddOption("robot", "FILE", "robot file (docs/robot-format.md); default: the paper case");
  if (!parser.Parse(args)) return 0;
  const RobotDescription robot =
      parser.Has("robot") ? LoadRobotFile(parser.String("robot")) : PaperRobot();
  std::fputs(RobotToJson(robot).c_str(), stdout);
  std::fprintf(stderr, "fingerprint: %s\n", RobotFingerprint(robot).c_str());
  return 0;
}

const Registration kRobot{{"robot", "validate and print a robot description", &RunRobot}};

}  // namespace
}  // namespace cdpm::cli

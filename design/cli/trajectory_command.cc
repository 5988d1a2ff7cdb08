// cdpm-design trajectory: prints a trajectory (validated) and a summary of it.
#include <cstdio>

#include "arg_parser.h"
#include "cdpm/design/trajectory.h"
#include "command.h"

namespace cdpm::cli {
namespace {

int RunTrajectory(const std::vector<std::string>& args) {
  ArgParser parser("trajectory",
                   "Validates a trajectory file (or the seed's circle) and prints it in the trajectory\n"
                   "file format (docs/trajectory-format.md), followed by a summary on stderr.");
  parser.AddOption("trajectory", "FILE", "trajectory file; default: the seed's circle");
  if (!parser.Parse(args)) return 0;
  const Trajectory trajectory =
      parser.Has("trajectory") ? LoadTrajectoryFile(parser.String("trajectory")) : PaperCircle();
  std::fputs(trajectory.ToJson().c_str(), stdout);
  const TrajectoryPoint start = trajectory.Evaluate(0.0);
  std::fprintf(stderr, "trajectory %s: %s, %.9g s, starts at (%.6g, %.6g, %.6g) m\n",
               trajectory.name().c_str(), trajectory.periodic() ? "periodic" : "open",
               trajectory.duration(), start.position.x(), start.position.y(), start.position.z());
  return 0;
}

const Registration kTrajectory{
    {"trajectory", "validate and print a trajectory", &RunTrajectory}};

}  // namespace
}  // namespace cdpm::cli

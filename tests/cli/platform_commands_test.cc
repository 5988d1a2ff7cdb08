// The commands on rigid-platform schedules (issue 14 §6–7): a schedule used with a robot of the
// other kind is refused in one line (validate), an orientation trajectory on a point mass too
// (synthesize), and limits reads a platform schedule (the per-mode LQR bound at one of its points);
// synthesize writes a platform schedule (the command's point-mass-only steps skip a platform).
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "cli/run_cdpm_design.h"

namespace cdpm {
namespace {

using cdpm::testing::RunCdpmDesign;

const std::string kSource = std::string(CDPM_SOURCE_DIR) + "/";

TEST(PlatformCommands, AScheduleWithARobotOfTheOtherKindIsOneLineError) {
  auto run = RunCdpmDesign("validate --schedule " + kSource + "schedules/paper-circle.json --robot " + kSource +
                           "examples/robots/cogiro.json");
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_EQ(run.err, "cdpm-design validate: error: schedule.robot: the schedule was designed for a point-mass EE "
                     "(robot version 1), the given robot \"cogiro\" has a rigid platform (robot version 2); a "
                     "schedule runs only on its own kind of robot\n");
  run = RunCdpmDesign("validate --schedule " + kSource + "schedules/cogiro.json --robot " + kSource +
                      "examples/robots/three-cable.json");
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_EQ(run.err, "cdpm-design validate: error: schedule.robot: the schedule was designed for a rigid platform "
                     "(robot version 2), the given robot \"three-cable\" has a point-mass EE (robot version 1); a "
                     "schedule runs only on its own kind of robot\n");
}

TEST(PlatformCommands, AnOrientationTrajectoryOnAPointMassIsOneLineError) {
  const auto run = RunCdpmDesign("synthesize --robot " + kSource + "examples/robots/three-cable.json --trajectory " +
                                 kSource + "examples/trajectories/cogiro-tour.json --out /tmp/cdpm-refused.json");
  EXPECT_EQ(run.exit_code, 1);
  const std::string error =
      "cdpm-design synthesize: error: trajectory.orientation: the robot has a point-mass EE (version 1), which has "
      "no orientation to follow; an orientation needs a rigid platform (robot version 2)\n";
  ASSERT_GE(run.err.size(), error.size()) << run.err;
  EXPECT_EQ(run.err.substr(run.err.size() - error.size()), error) << run.err;
}

TEST(PlatformCommands, LimitsReadsAPlatformSchedule) {
  const auto run = RunCdpmDesign("limits --schedule " + kSource + "schedules/cogiro.json --s 10 --max-frequency 6");
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("rigid platform: no anchor-end tension rows"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find(" EE "), std::string::npos) << run.out;  // a platform mode is marked
}

// A small platform (cogiro's layout, 2 elements per cable) on a 2 s rest-to-rest line, 9 samples:
// the command designs it and writes the file. It once refused at the end, after the design, in a
// step that holds only for point masses (the start-from-rest slack prediction).
TEST(PlatformCommands, SynthesizeWritesAPlatformSchedule) {
  const std::string dir = ::testing::TempDir();
  const std::string robot = dir + "cdpm-platform-n2.json", line = dir + "cdpm-platform-line.json",
                    out = dir + "cdpm-platform-schedule.json";
  std::ifstream in(kSource + "examples/robots/cogiro.json");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string key = "\"elements_per_cable\": ";
  const std::size_t at = text.find(key);
  ASSERT_NE(at, std::string::npos);
  text.replace(at + key.size(), text.find_first_of(",\n}", at + key.size()) - at - key.size(), "2");
  std::ofstream(robot) << text;
  std::ofstream(line) << R"({"format": "cdpm-trajectory", "version": 1, "name": "short-line", "type": "waypoints",
    "end_condition": "rest", "waypoints": [{"t": 0.0, "p": [0.0, 0.0, 2.0]}, {"t": 2.0, "p": [0.2, 0.0, 2.0]}]})";
  std::remove(out.c_str());
  const auto run = RunCdpmDesign("synthesize --robot " + robot + " --trajectory " + line +
                                 " --samples 9 --damping-target 0.05 --goal max-damping --out " + out);
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.err.find("synthesize: wrote " + out), std::string::npos) << run.err;
  EXPECT_TRUE(std::ifstream(out).good());
  const auto validate = RunCdpmDesign("validate --schedule " + out + " --no-simulation --no-robustness");
  EXPECT_EQ(validate.exit_code, 0) << validate.out << validate.err;
}

}  // namespace
}  // namespace cdpm

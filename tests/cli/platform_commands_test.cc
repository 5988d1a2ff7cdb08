// The commands on rigid-platform schedules (issue 14 §6–7): a schedule used with a robot of the
// other kind is refused in one line (validate), an orientation trajectory on a point mass too
// (synthesize), and limits reads a platform schedule (the per-mode LQR bound at one of its points).
#include <gtest/gtest.h>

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

}  // namespace
}  // namespace cdpm

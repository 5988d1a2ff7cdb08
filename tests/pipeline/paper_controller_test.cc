// The fixed-gain schedules of paper_controller.h carry the design record of what they were built
// for (ScheduleDesignRecord): the trajectory, the IK, the sample count, and no claimed target.
#include "cdpm/design/paper_controller.h"

#include <gtest/gtest.h>

#include "cdpm/design/trajectory.h"

namespace cdpm {
namespace {

TEST(ConstantGainSchedule, RecordsTheTrajectoryAndTheIk) {
  const RobotDescription robot = PaperRobot();
  const int n = robot.num_cables();
  const GainSchedule schedule =
      ConstantGainSchedule(robot, PaperCircle(), IkMethod::kMassless, ActuatorKind::kLength, 0.0,
                           2e-4 * Eigen::MatrixXd::Identity(n, n), Eigen::VectorXd::Zero(n), 5);
  const ScheduleData& data = schedule.data();
  ASSERT_TRUE(data.design.has_value());
  const ScheduleDesignRecord& record = *data.design;
  EXPECT_EQ(ParseTrajectoryJson(record.trajectory_json).ToJson(), PaperCircle().ToJson());
  EXPECT_EQ(record.ik, "massless");
  EXPECT_EQ(record.goal, "constant-gain");
  EXPECT_EQ(record.structure, "diagonal");
  EXPECT_EQ(record.samples, 5);
  EXPECT_EQ(schedule.num_samples(), 5);
  EXPECT_EQ(record.damping_target, 0.0);
  EXPECT_EQ(record.decay_min, 0.0);
  EXPECT_EQ(record.structural_damping, "none");
  EXPECT_TRUE(data.provenance.extras.empty());

  Eigen::MatrixXd coupled = Eigen::MatrixXd::Constant(n, n, 1e-5);
  const GainSchedule full = ConstantGainSchedule(robot, PaperCircle(), IkMethod::kSag,
                                                 ActuatorKind::kLength, 0.0, coupled,
                                                 Eigen::VectorXd::Zero(n), 3);
  ASSERT_TRUE(full.data().design.has_value());
  EXPECT_EQ(full.data().design->structure, "full");
  EXPECT_EQ(full.data().design->ik, "sag");
}

}  // namespace
}  // namespace cdpm

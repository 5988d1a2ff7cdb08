#include "cdpm/runtime/vibration_controller.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "cdpm/runtime/input_error.h"
#include "runtime/schedule_fixtures.h"

namespace cdpm {
namespace {

GainSchedule Example(ActuatorKind actuator) {
  return GainSchedule::FromData(testing::CircleExample(16, actuator, Interpolation::kPchip));
}

// model.md §5 at a knot, straight from the sample's data (independent of the interpolator).
TEST(VibrationController, RateLawAtAKnot) {
  VibrationController controller(Example(ActuatorKind::kRate));
  const ScheduleSample& x = controller.schedule().data().samples[5];
  const Eigen::Vector4d tensions = x.tensions_ref + Eigen::Vector4d(3.0, -1.5, 0.25, 8.0);
  const Eigen::Vector4d offsets(0.01, -0.02, 0.003, 0.0);
  Eigen::Vector4d command;
  const ControllerStatus status = controller.Step(x.s, tensions, offsets, command);
  const Eigen::Vector4d expected =
      -x.K_T * (tensions - x.tensions_ref) - x.K_L.cwiseProduct(offsets);
  EXPECT_LT((command - expected).norm(), 1e-15 * expected.norm()) << command.transpose() << "\n"
                                                                  << expected.transpose();
  EXPECT_GT(expected.norm(), 1e-4);
  EXPECT_FALSE(status.clamped);
  EXPECT_TRUE(status.inputs_finite);
  EXPECT_EQ(status.num_saturated, 0);
  EXPECT_EQ(controller.last_evaluation().s_used, x.s);
}

TEST(VibrationController, NominalTensionsAndOffsetsGiveNoCommand) {
  VibrationController controller(Example(ActuatorKind::kRate));
  ScheduleWorkspace workspace(controller.schedule());
  ScheduleEvaluation nominal(controller.schedule());
  Eigen::Vector4d command;
  for (const double s : {0.0, 1.234, 9.99, 13.0}) {
    Evaluate(controller.schedule(), s, &workspace, &nominal);
    controller.Step(s, nominal.tensions_ref, Eigen::Vector4d::Zero(), command);
    EXPECT_EQ(command, Eigen::Vector4d::Zero()) << s;
  }
}

TEST(VibrationController, LengthLawIgnoresTheOffsets) {
  VibrationController controller(Example(ActuatorKind::kLength));
  const ScheduleSample& x = controller.schedule().data().samples[3];
  const Eigen::Vector4d tensions = x.tensions_ref + Eigen::Vector4d(-2.0, 1.0, 4.0, 0.5);
  Eigen::Vector4d with_offsets, without;
  controller.Step(x.s, tensions, Eigen::Vector4d(1.0, 2.0, 3.0, 4.0), with_offsets);
  controller.Step(x.s, tensions, Eigen::VectorXd(), without);
  const Eigen::Vector4d expected = -x.K_T * (tensions - x.tensions_ref);
  EXPECT_LT((without - expected).norm(), 1e-15 * expected.norm());
  EXPECT_EQ(with_offsets, without);
}

TEST(VibrationController, SaturatesAndCountsTheCutEntries) {
  ControllerOptions options;
  options.command_min = -0.001;
  options.command_max = 0.002;
  VibrationController controller(Example(ActuatorKind::kRate), options);
  const ScheduleSample& x = controller.schedule().data().samples[0];
  // K_T ≈ −2e-4·I (m/s)/N: ΔT = (−100, 100, 1, 0) asks (≈ −0.02, +0.02, +2e-4, ~0).
  const Eigen::Vector4d tensions = x.tensions_ref + Eigen::Vector4d(-100, 100, 1, 0);
  Eigen::Vector4d command;
  const ControllerStatus status = controller.Step(0.0, tensions, Eigen::Vector4d::Zero(), command);
  EXPECT_EQ(status.num_saturated, 2);
  EXPECT_EQ(command[0], -0.001);
  EXPECT_EQ(command[1], 0.002);
  EXPECT_DOUBLE_EQ(command[2], -x.K_T(2, 2) * 1.0);
}

TEST(VibrationController, NonFiniteInputsCommandNothing) {
  VibrationController controller(Example(ActuatorKind::kRate));
  const Eigen::Vector4d tensions = controller.schedule().data().samples[0].tensions_ref;
  Eigen::Vector4d command = Eigen::Vector4d::Constant(7.0);
  Eigen::Vector4d bad_tensions = tensions;
  bad_tensions[2] = std::nan("");
  ControllerStatus status = controller.Step(1.0, bad_tensions, Eigen::Vector4d::Zero(), command);
  EXPECT_FALSE(status.inputs_finite);
  EXPECT_EQ(command, Eigen::Vector4d::Zero());
  command.setConstant(7.0);
  status = controller.Step(std::numeric_limits<double>::infinity(), tensions, Eigen::Vector4d::Zero(), command);
  EXPECT_FALSE(status.inputs_finite);
  EXPECT_TRUE(status.clamped);
  EXPECT_EQ(status.range, ScheduleRange::kNotFinite);
  EXPECT_EQ(command, Eigen::Vector4d::Zero());
}

TEST(VibrationController, ReportsClampingOfANonPeriodicSchedule) {
  ScheduleData data = testing::CircleExample(16, ActuatorKind::kRate, Interpolation::kLinear);
  data.periodic = false;
  data.s_max = data.samples.back().s;
  VibrationController controller(GainSchedule::FromData(data));
  Eigen::Vector4d command;
  const ControllerStatus status =
      controller.Step(20.0, data.samples.back().tensions_ref, Eigen::Vector4d::Zero(), command);
  EXPECT_TRUE(status.clamped);
  EXPECT_EQ(status.range, ScheduleRange::kClampedAbove);
  EXPECT_EQ(command, Eigen::Vector4d::Zero());
}

TEST(VibrationController, OptionsAreValidated) {
  ControllerOptions options;
  options.command_min = 2.0;
  options.command_max = 1.0;
  try {
    VibrationController controller(Example(ActuatorKind::kRate), options);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "controller.command_max = 1: must be greater than command_min = 2");
  }
  options.command_max = std::nan("");
  EXPECT_THROW(options.Validate(), InputError);
}

// Step interpolates only the law's parts; last_evaluation() still gives the whole schedule at s.
TEST(VibrationController, LastEvaluationIsTheWholeSchedule) {
  VibrationController controller(Example(ActuatorKind::kRate));
  ScheduleWorkspace workspace(controller.schedule());
  ScheduleEvaluation expected(controller.schedule());
  Eigen::Vector4d command;
  for (const double s : {0.37, 4.2, 23.9}) {
    controller.Step(s, Eigen::Vector4d(100, 110, 120, 130), Eigen::Vector4d::Zero(), command);
    Evaluate(controller.schedule(), s, &workspace, &expected);
    const ScheduleEvaluation& last = controller.last_evaluation();
    EXPECT_EQ(last.K_T, expected.K_T) << s;
    EXPECT_EQ(last.K_L, expected.K_L) << s;
    EXPECT_EQ(last.lengths, expected.lengths) << s;
    EXPECT_EQ(last.tensions_ref, expected.tensions_ref) << s;
    EXPECT_EQ(last.ee_position, expected.ee_position) << s;
    EXPECT_EQ(last.s_used, expected.s_used) << s;
  }
}

}  // namespace
}  // namespace cdpm

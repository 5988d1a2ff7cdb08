// A rigid platform's ee-velocity schedule (docs/schedule-format.md, "Sensors"): K_V is N × 6 on
// the platform's twist [v_G; ω] and ee_velocity_ref has 6 entries; the file round-trips bit for
// bit, the interpolator blends all six columns, the controller's law is −K_V (twist − ref) on
// top of the tension law, and a 3-entry velocity is refused (a status in Step, a one-line error
// in CheckEeVelocitySize and in the C API's size query).
#include <gtest/gtest.h>

#include <string>

#include "cdpm/runtime/cdpm_runtime.h"
#include "cdpm/runtime/gain_schedule.h"
#include "cdpm/runtime/input_error.h"
#include "cdpm/runtime/robot_description.h"
#include "cdpm/runtime/schedule_interpolator.h"
#include "cdpm/runtime/vibration_controller.h"

namespace cdpm {
namespace {

const std::string kPlatformRobot =
    std::string(CDPM_SOURCE_DIR) + "/tests/cli/hostile/robots/platform-six.json";

// Two samples whose K_V and references differ in every column, the angular ones included.
ScheduleData VelocitySchedule() {
  ScheduleData data;
  data.robot = LoadRobotFile(kPlatformRobot);
  data.s_min = 0.0;
  data.s_max = 1.0;
  data.interpolation = Interpolation::kLinear;
  data.nominal_interpolation = Interpolation::kLinear;
  data.sensors.ee_velocity = true;
  const int n = data.robot.num_cables();
  for (int k = 0; k < 2; ++k) {
    ScheduleSample x;
    x.s = k;
    x.ee_position = Eigen::Vector3d(0.1 * k, 0.0, 3.0);
    x.ee_orientation = Eigen::Vector3d(0.0, 0.0, 0.05 * k);
    x.lengths = Eigen::VectorXd::Constant(n, 9.0);
    x.tensions_ref = Eigen::VectorXd::Constant(n, 100.0);
    x.K_T = -1e-3 * Eigen::MatrixXd::Identity(n, n);
    x.K_L = Eigen::VectorXd::Constant(n, 1.0);
    x.K_V.resize(n, 6);
    for (int i = 0; i < n; ++i) {
      for (int a = 0; a < 6; ++a) x.K_V(i, a) = 0.01 * (i + 1) - 0.003 * a + 0.02 * k;
    }
    x.ee_velocity_ref.resize(6);
    x.ee_velocity_ref << 0.1 * k, 0.0, -0.05, 0.0, 0.01 * k, 0.02;
    x.min_ee_damping = 0.6;
    x.spectral_abscissa = -0.1;
    data.samples.push_back(x);
  }
  return data;
}

TEST(PlatformVelocitySchedule, RoundTripsAndBlendsTheSixColumns) {
  const GainSchedule schedule = GainSchedule::FromData(VelocitySchedule());
  EXPECT_EQ(schedule.ee_velocity_size(), 6);
  const std::string text = GainScheduleToJson(schedule);
  const GainSchedule back = ParseGainSchedule(text);
  EXPECT_EQ(GainScheduleToJson(back), text);
  ASSERT_EQ(back.data().samples[1].K_V.cols(), 6);
  EXPECT_TRUE(back.data().samples[1].K_V == schedule.data().samples[1].K_V);
  EXPECT_TRUE(back.data().samples[0].ee_velocity_ref == schedule.data().samples[0].ee_velocity_ref);
  ScheduleWorkspace workspace(back);
  ScheduleEvaluation evaluation(back);
  Evaluate(back, 0.25, &workspace, &evaluation);
  const auto& a = schedule.data().samples[0];
  const auto& b = schedule.data().samples[1];
  EXPECT_LT((evaluation.K_V - (0.75 * a.K_V + 0.25 * b.K_V)).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((evaluation.ee_velocity_ref - (0.75 * a.ee_velocity_ref + 0.25 * b.ee_velocity_ref))
                .cwiseAbs()
                .maxCoeff(),
            1e-15);
}

TEST(PlatformVelocitySchedule, TheLawFeedsBackTheWholeTwist) {
  const GainSchedule schedule = GainSchedule::FromData(VelocitySchedule());
  const ScheduleSample& x = schedule.data().samples[0];
  const int n = schedule.num_cables();
  VibrationController controller(schedule);
  Eigen::VectorXd tensions = x.tensions_ref, anchor(0), offsets = Eigen::VectorXd::Zero(n);
  tensions(2) += 5.0;
  Eigen::VectorXd twist(6);
  twist << 0.01, -0.02, 0.03, 0.1, -0.2, 0.3;  // ω's share is the larger one: a 3-column law misses it
  Eigen::VectorXd command(n);
  const ControllerStatus status = controller.Step(0.0, tensions, anchor, twist, offsets, command);
  ASSERT_FALSE(status.measurements_missing);
  const Eigen::VectorXd expected = -x.K_T * (tensions - x.tensions_ref) - x.K_V * (twist - x.ee_velocity_ref);
  EXPECT_LT((command - expected).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_GT((x.K_V.rightCols(3) * twist.tail(3)).norm(), 0.1 * expected.norm());

  // A point mass's 3 entries: no command, a status, and a one-line error at set-up.
  const Eigen::VectorXd three = twist.head(3);
  const ControllerStatus short_status = controller.Step(0.0, tensions, anchor, three, offsets, command);
  EXPECT_TRUE(short_status.measurements_missing);
  EXPECT_EQ(command.norm(), 0.0);
  std::string message;
  try {
    controller.CheckEeVelocitySize(3, "controller");
  } catch (const InputError& e) {
    message = e.what();
  }
  EXPECT_EQ(message,
            "controller: the schedule's ee-velocity sensor measures 6 entries (a rigid platform's twist "
            "v_G x y z, ω x y z), got 3");
  EXPECT_NO_THROW(controller.CheckEeVelocitySize(6, "controller"));
}

TEST(PlatformVelocitySchedule, TheCApiReadsSixEntries) {
  const std::string text = GainScheduleToJson(GainSchedule::FromData(VelocitySchedule()));
  char error[256] = "";
  cdpm_schedule* schedule = cdpm_schedule_parse(text.data(), text.size(), error, sizeof error);
  ASSERT_NE(schedule, nullptr) << error;
  EXPECT_EQ(cdpm_schedule_ee_velocity_size(schedule), 6);
  EXPECT_EQ(cdpm_schedule_ee_velocity_size(nullptr), 0);
  cdpm_controller* controller = cdpm_controller_create(schedule, -INFINITY, INFINITY, error, sizeof error);
  ASSERT_NE(controller, nullptr) << error;
  const ScheduleData data = VelocitySchedule();
  const ScheduleSample& x = data.samples[0];
  const int n = data.robot.num_cables();
  Eigen::VectorXd offsets = Eigen::VectorXd::Zero(n), command(n), twist(6);
  twist << 0.0, 0.0, 0.0, 0.1, 0.0, 0.0;
  ASSERT_EQ(cdpm_controller_step_sensors(controller, 0.0, x.tensions_ref.data(), nullptr, twist.data(),
                                         offsets.data(), command.data(), nullptr),
            0);
  const Eigen::VectorXd expected = -x.K_V * (twist - x.ee_velocity_ref);
  EXPECT_LT((command - expected).cwiseAbs().maxCoeff(), 1e-15);
  cdpm_controller_destroy(controller);
  cdpm_schedule_destroy(schedule);
}

}  // namespace
}  // namespace cdpm

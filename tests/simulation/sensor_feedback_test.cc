// `simulate --controller schedule` with the extended sensor sets (docs/schedule-format.md,
// "Sensors"): the anchor-end tensions and the EE velocity of the FE state reach the law.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "cdpm/design/simulation.h"
#include "cdpm/runtime/gain_schedule.h"

namespace cdpm {
namespace {

// The stored schedule with the blocks of every sensor, K_A = k_a·I and K_V = k_v (every winch on
// the EE velocity's x), T_a,ref = the EE-end T_ref (the anchor tensions differ from it by the
// cable's weight, so a K_A ≠ 0 acts from the start) and v_ref = 0.
GainSchedule WithSensorBlocks(const GainSchedule& stored, double k_a, double k_v) {
  ScheduleData data = stored.data();
  data.sensors.anchor_tension = true;
  data.sensors.ee_velocity = true;
  const int n = stored.num_cables();
  for (ScheduleSample& x : data.samples) {
    x.K_A = k_a * Eigen::MatrixXd::Identity(n, n);
    x.anchor_tensions_ref = x.tensions_ref;
    x.K_V = Eigen::MatrixXd::Zero(n, 3);
    x.K_V.col(0).setConstant(k_v);
    x.ee_velocity_ref = Eigen::Vector3d::Zero();
  }
  return GainSchedule::FromData(data);
}

SimulationResult RunCircle(const GainSchedule& schedule) {
  SimulationOptions options;
  options.duration = 0.4;
  return Simulate(FeModel(schedule.data().robot), PaperCircle(),
                  {ControllerKind::kSchedule, &schedule}, options);
}

TEST(SensorFeedback, ZeroExtraBlocksRunExactlyAsTheTensionOnlySchedule) {
  const GainSchedule stored =
      LoadGainSchedule(std::string(CDPM_SOURCE_DIR) + "/schedules/paper-circle-max-damping.json");
  const SimulationResult tension_only = RunCircle(stored);
  const SimulationResult extended = RunCircle(WithSensorBlocks(stored, 0.0, 0.0));
  ASSERT_EQ(tension_only.status, SimulationStatus::kCompleted) << tension_only.message;
  ASSERT_EQ(extended.status, SimulationStatus::kCompleted) << extended.message;
  // The extended law adds exact zeros: the same bits.
  EXPECT_EQ(tension_only.series.ee_position, extended.series.ee_position);
  EXPECT_EQ(tension_only.series.command, extended.series.command);
}

TEST(SensorFeedback, TheExtraMeasurementsReachTheLaw) {
  const GainSchedule stored =
      LoadGainSchedule(std::string(CDPM_SOURCE_DIR) + "/schedules/paper-circle-max-damping.json");
  const SimulationResult base = RunCircle(stored);
  // The circle starts moving along y at rest in x: a small K_V on v_x, and separately a small
  // K_A, each change the commands (the anchor tensions differ from T_ref, and the EE velocity is
  // not zero) — but leave the run completed and close to the tension-only one.
  for (const auto& [k_a, k_v] : {std::pair<double, double>{1e-6, 0.0}, std::pair<double, double>{0.0, 0.05}}) {
    const SimulationResult r = RunCircle(WithSensorBlocks(stored, k_a, k_v));
    ASSERT_EQ(r.status, SimulationStatus::kCompleted) << r.message;
    const double change = (r.series.command - base.series.command).cwiseAbs().maxCoeff();
    EXPECT_GT(change, 0.0) << "k_a " << k_a << ", k_v " << k_v;
    EXPECT_LT((r.series.ee_position - base.series.ee_position).cwiseAbs().maxCoeff(), 5e-3);
  }
}

}  // namespace
}  // namespace cdpm

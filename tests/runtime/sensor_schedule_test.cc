// Schedules of the extended sensor sets (docs/schedule-format.md, "Sensors"): the file round trip,
// old files unchanged, interpolation of the new blocks, the controller's law with anchor-end
// tensions and EE velocity, and its refusal to run such a schedule on the EE tensions alone.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>

#include "cdpm/runtime/gain_schedule.h"
#include "cdpm/runtime/input_error.h"
#include "cdpm/runtime/schedule_interpolator.h"
#include "cdpm/runtime/vibration_controller.h"
#include "runtime/schedule_fixtures.h"

namespace cdpm {
namespace {

bool SameBits(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) return false;
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    if (std::memcmp(a.data() + i, b.data() + i, sizeof(double)) != 0) return false;
  }
  return true;
}

TEST(SensorSchedule, RoundTripsBitForBit) {
  for (const bool anchor : {false, true}) {
    for (const bool velocity : {false, true}) {
      if (!anchor && !velocity) continue;
      ScheduleData data = testing::CircleExample(16, ActuatorKind::kRate, Interpolation::kPchip);
      testing::AddSensorBlocks(&data, anchor, velocity);
      const GainSchedule schedule = GainSchedule::FromData(data);
      const std::string text = GainScheduleToJson(schedule);
      EXPECT_NE(text.find("\"sensors\""), std::string::npos);
      const GainSchedule back = ParseGainSchedule(text);
      EXPECT_EQ(back.sensors(), data.sensors);
      EXPECT_EQ(back.sensors().ListName(), schedule.sensors().ListName());
      for (int k = 0; k < back.num_samples(); ++k) {
        const ScheduleSample& a = data.samples[k];
        const ScheduleSample& b = back.data().samples[k];
        EXPECT_TRUE(SameBits(a.K_A, b.K_A) && SameBits(a.K_V, b.K_V) &&
                    SameBits(a.anchor_tensions_ref, b.anchor_tensions_ref) &&
                    SameBits(a.ee_velocity_ref, b.ee_velocity_ref))
            << "sample " << k;
      }
      EXPECT_EQ(GainScheduleToJson(back), text);
    }
  }
}

TEST(SensorSchedule, TensionOnlyFilesHaveNoSensorsKey) {
  const ScheduleData data = testing::CircleExample(16, ActuatorKind::kRate, Interpolation::kPchip);
  const std::string text = GainScheduleToJson(GainSchedule::FromData(data));
  EXPECT_EQ(text.find("sensors"), std::string::npos);
  EXPECT_EQ(text.find("K_A"), std::string::npos);
  EXPECT_FALSE(ParseGainSchedule(text).sensors().extended());
  // The stored design, written before the sensor sets existed, still loads as tension-only.
  const GainSchedule stored =
      LoadGainSchedule(std::string(CDPM_SOURCE_DIR) + "/schedules/paper-circle.json");
  EXPECT_FALSE(stored.sensors().extended());
  EXPECT_EQ(stored.tables().values.rows(), PackedSize(4));
}

TEST(SensorSchedule, NewBlocksInterpolateLikeTheGains) {
  // Linear: the midpoint of two knots is the mean of their blocks; knots are reproduced.
  ScheduleData data = testing::CircleExample(16, ActuatorKind::kRate, Interpolation::kLinear);
  testing::AddSensorBlocks(&data, true, true);
  const GainSchedule schedule = GainSchedule::FromData(data);
  ScheduleWorkspace workspace(schedule);
  ScheduleEvaluation out(schedule);
  const ScheduleSample& a = data.samples[3];
  const ScheduleSample& b = data.samples[4];
  Evaluate(schedule, a.s, &workspace, &out);
  // The knot's values exactly (value equality: y0 + 0·(y1 − y0) turns a −0 entry into +0).
  EXPECT_TRUE(out.K_A == a.K_A && out.K_V == a.K_V);
  EXPECT_TRUE(out.anchor_tensions_ref == a.anchor_tensions_ref);
  EXPECT_TRUE(out.ee_velocity_ref == a.ee_velocity_ref);
  Evaluate(schedule, 0.5 * (a.s + b.s), &workspace, &out);
  EXPECT_LT((out.K_A - 0.5 * (a.K_A + b.K_A)).cwiseAbs().maxCoeff(), 1e-18);
  EXPECT_LT((out.K_V - 0.5 * (a.K_V + b.K_V)).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((out.anchor_tensions_ref - 0.5 * (a.anchor_tensions_ref + b.anchor_tensions_ref))
                .cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((out.ee_velocity_ref - 0.5 * (a.ee_velocity_ref + b.ee_velocity_ref)).cwiseAbs().maxCoeff(),
            1e-15);
  // The gain rows do not depend on the extra blocks: same K_T as without them.
  const ScheduleData plain = testing::CircleExample(16, ActuatorKind::kRate, Interpolation::kLinear);
  const GainSchedule tension_only = GainSchedule::FromData(plain);
  ScheduleWorkspace w2(tension_only);
  ScheduleEvaluation o2(tension_only);
  Evaluate(tension_only, 0.5 * (a.s + b.s), &w2, &o2);
  EXPECT_TRUE(SameBits(out.K_T, o2.K_T) && SameBits(out.lengths, o2.lengths));
}

TEST(SensorSchedule, ControllerAppliesEveryBlock) {
  for (const ActuatorKind actuator : {ActuatorKind::kRate, ActuatorKind::kLength}) {
    ScheduleData data = testing::CircleExample(16, actuator, Interpolation::kPchip);
    testing::AddSensorBlocks(&data, true, true);
    const GainSchedule schedule = GainSchedule::FromData(data);
    VibrationController controller(schedule);
    const int n = schedule.num_cables();
    const ScheduleSample& x = data.samples[5];
    Eigen::VectorXd tensions = x.tensions_ref, anchor = x.anchor_tensions_ref;
    tensions(1) += 4.0;
    anchor(3) -= 6.0;
    const Eigen::Vector3d velocity = x.ee_velocity_ref + Eigen::Vector3d(0.03, -0.02, 0.01);
    const Eigen::VectorXd offsets = Eigen::VectorXd::LinSpaced(n, 0.02, -0.01);
    Eigen::VectorXd command(n);
    const ControllerStatus status = controller.Step(x.s, tensions, anchor, velocity, offsets, command);
    EXPECT_FALSE(status.measurements_missing);
    EXPECT_TRUE(status.inputs_finite);
    Eigen::VectorXd expected = -x.K_T * (tensions - x.tensions_ref) -
                               x.K_A * (anchor - x.anchor_tensions_ref) -
                               x.K_V * (velocity - x.ee_velocity_ref);
    if (actuator == ActuatorKind::kRate) expected -= x.K_L.cwiseProduct(offsets);
    EXPECT_LT((command - expected).cwiseAbs().maxCoeff(), 1e-15 + 1e-12 * expected.norm())
        << ActuatorKindName(actuator) << "\nexpected " << expected.transpose() << "\nactual   "
        << command.transpose();
    EXPECT_GT((x.K_V * (velocity - x.ee_velocity_ref)).norm(), 1e-4);  // the velocity term counts
  }
}

TEST(SensorSchedule, MissingMeasurementsAreAStatus) {
  ScheduleData data = testing::CircleExample(16, ActuatorKind::kRate, Interpolation::kPchip);
  testing::AddSensorBlocks(&data, true, false);
  VibrationController controller(GainSchedule::FromData(data));
  const int n = controller.num_cables();
  const ScheduleSample& x = data.samples[2];
  Eigen::VectorXd command = Eigen::VectorXd::Ones(n);
  ControllerStatus status = controller.Step(x.s, x.tensions_ref, Eigen::VectorXd::Constant(n, 0.1), command);
  EXPECT_TRUE(status.measurements_missing);
  EXPECT_TRUE(command.isZero(0.0));
  command.setOnes();
  status = controller.Step(x.s, x.tensions_ref, Eigen::VectorXd(), Eigen::VectorXd(),
                           Eigen::VectorXd::Constant(n, 0.1), command);
  EXPECT_TRUE(status.measurements_missing);
  EXPECT_TRUE(command.isZero(0.0));
  // The velocity is not in this set: not needed, and ignored when given.
  Eigen::VectorXd with_velocity(n), without(n);
  Eigen::VectorXd anchor = x.anchor_tensions_ref;
  anchor(0) += 3.0;
  status = controller.Step(x.s, x.tensions_ref, anchor, Eigen::Vector3d(1, 2, 3),
                           Eigen::VectorXd::Zero(n), with_velocity);
  EXPECT_FALSE(status.measurements_missing);
  controller.Step(x.s, x.tensions_ref, anchor, Eigen::VectorXd(), Eigen::VectorXd::Zero(n), without);
  EXPECT_EQ(with_velocity, without);
  EXPECT_GT(with_velocity.norm(), 0.0);
  anchor(2) = NAN;
  status = controller.Step(x.s, x.tensions_ref, anchor, Eigen::VectorXd(), Eigen::VectorXd::Zero(n), without);
  EXPECT_FALSE(status.inputs_finite);
  EXPECT_TRUE(without.isZero(0.0));
}

TEST(SensorSchedule, TensionOnlyScheduleIgnoresExtraMeasurements) {
  // A machine with every sensor runs a tension-only schedule exactly as the tension-only Step.
  const ScheduleData data = testing::CircleExample(16, ActuatorKind::kRate, Interpolation::kPchip);
  VibrationController a(GainSchedule::FromData(data)), b(GainSchedule::FromData(data));
  const int n = a.num_cables();
  Eigen::VectorXd tensions = data.samples[1].tensions_ref;
  tensions(2) += 5.0;
  const Eigen::VectorXd offsets = Eigen::VectorXd::Constant(n, 0.01);
  Eigen::VectorXd ca(n), cb(n);
  a.Step(1.3, tensions, offsets, ca);
  b.Step(1.3, tensions, Eigen::VectorXd::Constant(n, 50.0), Eigen::Vector3d(0.1, 0.2, 0.3), offsets, cb);
  EXPECT_EQ(ca, cb);
}

TEST(SensorSchedule, FromDataRejectsBlocksThatDoNotMatchTheSet) {
  ScheduleData data = testing::CircleExample(16, ActuatorKind::kRate, Interpolation::kPchip);
  testing::AddSensorBlocks(&data, true, true);
  {
    ScheduleData bad = data;
    bad.samples[4].K_V.resize(4, 2);
    try {
      GainSchedule::FromData(bad);
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_STREQ(e.what(), "schedule.samples[4].K_V: expected 4 × 3, got 4 × 2");
    }
  }
  {
    ScheduleData bad = data;
    bad.sensors.ee_velocity = false;  // the blocks stay
    try {
      GainSchedule::FromData(bad);
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_STREQ(e.what(),
                   "schedule.samples[0].K_V: present, but the schedule's sensors (ee-tension,anchor-tension) "
                   "do not include ee-velocity");
    }
  }
  {
    ScheduleData bad = data;
    bad.samples[7].anchor_tensions_ref.resize(3);
    EXPECT_THROW(GainSchedule::FromData(bad), InputError);
  }
}

}  // namespace
}  // namespace cdpm

// Proves the runtime's hot path allocates nothing (style.md: Drake's LimitMalloc idea), with the
// shared guard of tests/support (operator new and, on glibc without a sanitizer, malloc too —
// Eigen allocates through malloc, not operator new).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "cdpm/runtime/gain_schedule.h"
#include "cdpm/runtime/schedule_interpolator.h"
#include "cdpm/runtime/vibration_controller.h"
#include "runtime/schedule_fixtures.h"
#include "support/allocation_guard.h"

namespace cdpm {
namespace {

using testing::AllocationGuard;

TEST(Allocation, TheGuardSeesOperatorNewAndEigen) {
  long with_new = 0;
  {
    AllocationGuard guard;
    std::vector<int> v(100);
    v[3] = 1;
    with_new = guard.count();
  }
  EXPECT_GE(with_new, 1);
  if (!testing::AllocationGuardCountsMalloc()) {
    GTEST_SKIP() << "sanitizer build: malloc belongs to the sanitizer, only operator new is counted";
  }
  long with_eigen = 0;
  {
    AllocationGuard guard;
    Eigen::VectorXd v = Eigen::VectorXd::Random(64);
    v[0] = 1;
    with_eigen = guard.count();
  }
  EXPECT_GE(with_eigen, 1);
}

// Allocations of Evaluate and VibrationController::Step (fixed-size and dynamic command) over
// s in order, backwards, far outside the range and non-finite: every branch of the search.
// *sum collects outputs so none is optimised away.
long SweepAllocations(const GainSchedule& schedule, double* sum) {
  const int n = schedule.num_cables();
  ScheduleWorkspace workspace(schedule);
  ScheduleEvaluation out(schedule);
  ControllerOptions options;
  options.command_max = 1e-3;
  options.command_min = -1e-3;
  VibrationController controller(schedule, options);
  Eigen::VectorXd tensions = schedule.data().samples[0].tensions_ref;
  for (int i = 0; i < n; ++i) tensions[i] += (i % 2 ? -3.0 : 5.0) * (i + 1);
  const Eigen::VectorXd offsets = Eigen::VectorXd::LinSpaced(n, 0.01, -0.01);
  Eigen::VectorXd command(n), other_command(n);
  const double span = schedule.data().s_max - schedule.data().s_min;
  AllocationGuard guard;
  for (int i = -200; i < 1200; ++i) {
    const double s = i < 1000 ? schedule.data().s_min + 1.17e-3 * span * i : 1e3 * (i - 1000);
    Evaluate(schedule, s, &workspace, &out);
    *sum += out.K_T(1, 0) + out.lengths[0];
    controller.Step(s, tensions, offsets, command);
    controller.Step(-s, tensions, offsets, other_command);
    *sum += command[0] + other_command[n - 1];
  }
  Evaluate(schedule, std::nan(""), &workspace, &out);
  controller.Step(std::nan(""), tensions, offsets, command);
  return guard.count();
}

// The extended sensor sets' Step (anchor-end tensions and EE velocity) over the same sweep, and
// the tension-only Step's refusal of such a schedule.
long SweepSensorAllocations(const GainSchedule& schedule, double* sum) {
  const int n = schedule.num_cables();
  VibrationController controller(schedule);
  Eigen::VectorXd tensions = schedule.data().samples[0].tensions_ref;
  Eigen::VectorXd anchor = tensions + Eigen::VectorXd::Constant(n, 7.0);
  const Eigen::Vector3d velocity(0.1, -0.2, 0.05);
  const Eigen::VectorXd offsets = Eigen::VectorXd::LinSpaced(n, 0.01, -0.01);
  Eigen::VectorXd command(n);
  const Eigen::VectorXd none;
  const double span = schedule.data().s_max - schedule.data().s_min;
  AllocationGuard guard;
  for (int i = -200; i < 1200; ++i) {
    const double s = i < 1000 ? schedule.data().s_min + 1.17e-3 * span * i : 1e3 * (i - 1000);
    controller.Step(s, tensions, anchor, velocity, offsets, command);
    *sum += command[0];
    controller.Step(s, tensions, none, none, offsets, command);  // measurements missing
    controller.Step(s, tensions, offsets, command);
    *sum += command[n - 1];
  }
  controller.Step(std::nan(""), tensions, anchor, velocity, offsets, command);
  return guard.count();
}

TEST(Allocation, SensorStepAllocatesNothing) {
  for (const Interpolation method : {Interpolation::kLinear, Interpolation::kPchip, Interpolation::kSpline}) {
    for (const ActuatorKind actuator : {ActuatorKind::kRate, ActuatorKind::kLength}) {
      ScheduleData data = testing::CircleExample(64, actuator, method);
      testing::AddSensorBlocks(&data, true, true);
      double sum = 0.0;
      EXPECT_EQ(SweepSensorAllocations(GainSchedule::FromData(data), &sum), 0)
          << InterpolationName(method) << " " << ActuatorKindName(actuator);
      EXPECT_TRUE(std::isfinite(sum));
    }
  }
}

TEST(Allocation, EvaluateAndStepAllocateNothing) {
  for (const Interpolation method : {Interpolation::kLinear, Interpolation::kPchip, Interpolation::kSpline}) {
    for (const ActuatorKind actuator : {ActuatorKind::kRate, ActuatorKind::kLength}) {
      for (const bool periodic : {true, false}) {
        ScheduleData data = testing::CircleExample(64, actuator, method);
        data.periodic = periodic;
        data.s_max = periodic ? 10.0 : data.samples.back().s;
        double sum = 0.0;
        EXPECT_EQ(SweepAllocations(GainSchedule::FromData(data), &sum), 0)
            << InterpolationName(method) << " " << ActuatorKindName(actuator) << (periodic ? " periodic" : "");
        EXPECT_TRUE(std::isfinite(sum));
      }
    }
  }
}

// Gains and nominal interpolated by different methods: the path the stored design takes.
TEST(Allocation, MixedMethodsAllocateNothing) {
  const Interpolation methods[] = {Interpolation::kLinear, Interpolation::kPchip, Interpolation::kSpline};
  for (const Interpolation gains : methods) {
    for (const Interpolation nominal : methods) {
      if (gains == nominal) continue;
      for (const bool periodic : {true, false}) {
        ScheduleData data = testing::CircleExample(64, ActuatorKind::kRate, gains);
        data.nominal_interpolation = nominal;
        data.periodic = periodic;
        data.s_max = periodic ? 10.0 : data.samples.back().s;
        double sum = 0.0;
        EXPECT_EQ(SweepAllocations(GainSchedule::FromData(data), &sum), 0)
            << "gains " << InterpolationName(gains) << ", nominal " << InterpolationName(nominal)
            << (periodic ? " periodic" : "");
        EXPECT_TRUE(std::isfinite(sum));
      }
    }
  }
}

// The stored design (gains PCHIP, nominal spline, periodic) as a controller loads it.
TEST(Allocation, StoredPaperCircleScheduleAllocatesNothing) {
  const GainSchedule schedule =
      LoadGainSchedule(std::string(CDPM_SOURCE_DIR) + "/schedules/paper-circle.json");
  ASSERT_EQ(schedule.interpolation(), Interpolation::kPchip);
  ASSERT_EQ(schedule.nominal_interpolation(), Interpolation::kSpline);
  double sum = 0.0;
  EXPECT_EQ(SweepAllocations(schedule, &sum), 0);
  EXPECT_TRUE(std::isfinite(sum));
}

}  // namespace
}  // namespace cdpm

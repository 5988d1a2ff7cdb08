// The stored min-vibration schedule of the paper circle, the default design (schedules/paper-circle.json,
// `synthesize` in `make schedules`): the current code regenerates it byte for byte from what its file records, and
// its interpolated gains meet the floor between the samples, recomputed from scratch (fresh IK and
// linearisation at every point, AnalyzeClosedLoop), not read from the design's own checks.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "cdpm/design/closed_loop.h"
#include "cdpm/design/closed_loop_criteria.h"
#include "cdpm/design/fe_model.h"
#include "cdpm/design/schedule_synthesis.h"
#include "cdpm/runtime/gain_schedule.h"
#include "cdpm/runtime/schedule_interpolator.h"

namespace cdpm {
namespace {

const std::string kStored =
    std::string(CDPM_SOURCE_DIR) + "/schedules/paper-circle.json";

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The command's design (`synthesize --goal min-vibration`): the floors, weights and continuity
// weight its record states.
DesignOptions RecordedOptions(const ScheduleData& data) {
  DesignOptions options;
  options.samples = data.design->samples;
  SynthesisOptions& s = options.synthesis;
  s.goal = SynthesisGoal::kMinVibration;
  s.damping_target = data.design->damping_target;
  options.derive_participation_min = options.derive_decay_min = true;
  const ScheduleVibrationWeights& w = *data.design->vibration;
  s.vibration.rate = w.rate_weight;
  s.vibration.offset = w.offset_weight;
  s.vibration.impulse_x = w.impulse_weights[0];
  s.vibration.impulse_y = w.impulse_weights[1];
  s.vibration.impulse_z = w.impulse_weights[2];
  s.vibration.start = w.start_weight;
  s.vibration.tension = w.tension_weight;
  s.vibration_continuity = w.continuity.value();
  options.date = data.provenance.date;
  return options;
}

TEST(StoredMinVibrationSchedule, RegeneratesByteForByte) {
  const std::string text = Slurp(kStored);
  ASSERT_FALSE(text.empty()) << kStored << " is missing: `make schedules`";
  const GainSchedule stored = ParseGainSchedule(text, kStored);
  const ScheduleData& data = stored.data();
  EXPECT_EQ(stored.fingerprint(), RobotFingerprint(PaperRobot()))
      << "the paper robot changed: regenerate with `make schedules`";
  EXPECT_EQ(data.provenance.goal, "min-vibration");
  ASSERT_TRUE(data.design && data.design->vibration);
  EXPECT_EQ(data.design->damping_target, kMinVibrationDampingFloor);
  const ScheduleDesign design = DesignSchedule(PaperRobot(), PaperCircle(), RecordedOptions(data));
  EXPECT_TRUE(design.failures.empty()) << design.failures.front();
  EXPECT_EQ(GainScheduleToJson(GainSchedule::FromData(design.schedule)), text)
      << "the code designs another schedule now: regenerate with `make schedules`";
}

// At the validation's points between samples (and at the samples), with the runtime's
// interpolated gains: strictly stable and min EE ζ >= the recorded floor.
TEST(StoredMinVibrationSchedule, InterpolatedGainsMeetTheFloorBetweenSamples) {
  const GainSchedule schedule = LoadGainSchedule(kStored);
  const ScheduleData& data = schedule.data();
  ASSERT_TRUE(data.design);
  const FeModel model(data.robot);
  const Trajectory circle = PaperCircle();
  const ActuatorModel actuator{data.actuator, data.winch_lag};
  const StructuralDamping damping{data.provenance.structural_alpha, data.provenance.structural_beta};
  ScheduleWorkspace workspace(schedule);
  ScheduleEvaluation at(schedule);
  const ClosedLoopTargets floor{data.design->damping_target, data.design->decay_min};
  int points = 0;
  for (int k = 0; k < schedule.num_samples(); ++k) {
    const double s0 = data.samples[k].s;
    const double s1 = k + 1 < schedule.num_samples() ? data.samples[k + 1].s : data.s_max;
    std::vector<double> where = PointsBetween(s0, s1, kPointsBetweenSamples);
    where.push_back(s0);
    for (double s : where) {
      Evaluate(schedule, s, &workspace, &at);
      const TrajectoryPoint p = circle.Evaluate(s);
      const NominalPoint fresh =
          ComputeNominalPoint(model, p.position, p.acceleration, IkMethod::kSag, damping, "s");
      const ClosedLoopFigures f =
          AnalyzeClosedLoop(fresh.linear, actuator, Gains{at.K_T, at.K_L}, data.design->participation_min);
      EXPECT_GT(f.num_ee_modes, 0) << s;
      EXPECT_EQ(ClosedLoopShortfall(f, floor), "") << "at s = " << s;
      ++points;
    }
  }
  EXPECT_EQ(points, 200);
}

}  // namespace
}  // namespace cdpm

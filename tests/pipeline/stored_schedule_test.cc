// The stored max-damping schedule of the paper case (schedules/paper-circle-max-damping.json,
// `synthesize --goal max-damping` in `make schedules`) is still valid
// for the current code: designed for the current paper robot, and its recorded figures still hold
// when recomputed from scratch (fresh inverse kinematics and linearisation at every sample, and
// the closed loop analysed by AnalyzeClosedLoop).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "cdpm/design/closed_loop.h"
#include "cdpm/design/closed_loop_criteria.h"
#include "cdpm/design/fe_model.h"
#include "cdpm/design/schedule_synthesis.h"
#include "cdpm/runtime/gain_schedule.h"
#include "cdpm/runtime/schedule_interpolator.h"

namespace cdpm {
namespace {

const std::string kStored = std::string(CDPM_SOURCE_DIR) + "/schedules/paper-circle-max-damping.json";

// What the stored schedule was designed for: its design record (the file is regenerated with
// one; a stored file without it is itself a failure).
struct DesignedFor {
  Trajectory trajectory;
  IkMethod ik = IkMethod::kSag;
  double participation_min = 0.0;
  double decay_min = 0.0;
};

DesignedFor ReadDesignedFor(const ScheduleData& data) {
  if (!data.design) {
    ADD_FAILURE() << "schedules/paper-circle-max-damping.json has no design record: regenerate it";
    return {PaperCircle()};
  }
  const ScheduleDesignRecord& record = *data.design;
  IkMethod ik = IkMethod::kSag;
  EXPECT_TRUE(IkMethodFromName(record.ik, &ik)) << record.ik;
  return {ParseTrajectoryJson(record.trajectory_json), ik, record.participation_min,
          record.decay_min};
}

TEST(StoredSchedule, IsForTheCurrentPaperRobot) {
  const GainSchedule schedule = LoadGainSchedule(kStored);
  EXPECT_EQ(schedule.fingerprint(), RobotFingerprint(PaperRobot()))
      << "the paper robot changed: regenerate with `make schedules`";
  EXPECT_EQ(schedule.num_samples(), 40);
  EXPECT_TRUE(schedule.periodic());
  EXPECT_EQ(schedule.actuator(), ActuatorKind::kRate);
  EXPECT_EQ(schedule.data().provenance.goal, "max-damping");
}

TEST(StoredSchedule, StillMeetsItsRecordedFigures) {
  const GainSchedule schedule = LoadGainSchedule(kStored);
  const ScheduleData& data = schedule.data();
  const ScheduleProvenance& prov = data.provenance;
  const DesignedFor designed = ReadDesignedFor(data);
  const Trajectory& trajectory = designed.trajectory;
  EXPECT_EQ(trajectory.ToJson(), PaperCircle().ToJson());
  const IkMethod ik = designed.ik;
  const double participation_min = designed.participation_min;
  const double decay_min = designed.decay_min;
  ActuatorModel actuator;
  actuator.kind = data.actuator;
  actuator.winch_lag = data.winch_lag;
  const FeModel model(data.robot);
  ASSERT_EQ(model.elements_per_cable(), prov.elements_per_cable);
  for (int k = 0; k < schedule.num_samples(); ++k) {
    const ScheduleSample& sample = data.samples[k];
    const TrajectoryPoint point = trajectory.Evaluate(sample.s);
    const NominalPoint fresh = ComputeNominalPoint(
        model, point.position, point.acceleration, ik,
        StructuralDamping{prov.structural_alpha, prov.structural_beta}, "sample " + std::to_string(k));
    EXPECT_LT((fresh.equilibrium.L - sample.lengths).norm(), 1e-9) << k;
    EXPECT_LT((fresh.equilibrium.tension_ee_end - sample.tensions_ref).norm(), 1e-6) << k;
    const ClosedLoopFigures f = AnalyzeClosedLoop(fresh.linear, actuator,
                                                  Gains{sample.K_T, sample.K_L}, participation_min);
    EXPECT_TRUE(f.stable) << k;
    EXPECT_NEAR(f.min_ee_damping, sample.min_ee_damping, 1e-6) << k;
    EXPECT_NEAR(f.spectral_abscissa, sample.spectral_abscissa,
                1e-6 * std::fabs(sample.spectral_abscissa))
        << k;
    EXPECT_TRUE(MeetsDecay(f.min_ee_decay, ClosedLoopTargets{0.0, decay_min})) << k;
  }
}

// Between samples, the gains the runtime interpolates keep every mode strictly stable and the
// EE modes above the decay floor (recomputed at the validation's points between samples from a
// fresh linearisation).
TEST(StoredSchedule, InterpolatedGainsAreStableBetweenSamples) {
  const GainSchedule schedule = LoadGainSchedule(kStored);
  const ScheduleData& data = schedule.data();
  const ScheduleProvenance& prov = data.provenance;
  const DesignedFor designed = ReadDesignedFor(data);
  const Trajectory& trajectory = designed.trajectory;
  const IkMethod ik = designed.ik;
  ActuatorModel actuator;
  actuator.kind = data.actuator;
  actuator.winch_lag = data.winch_lag;
  const FeModel model(data.robot);
  ScheduleWorkspace workspace(schedule);
  ScheduleEvaluation evaluation(schedule);
  double min_damping = 1.0;
  for (int k = 0; k < schedule.num_samples(); ++k) {
    const double next = k + 1 < schedule.num_samples() ? data.samples[k + 1].s : data.s_max;
    for (const double s : PointsBetween(data.samples[k].s, next, kPointsBetweenSamples)) {
      Evaluate(schedule, s, &workspace, &evaluation);
      const TrajectoryPoint point = trajectory.Evaluate(s);
      const NominalPoint fresh = ComputeNominalPoint(
          model, point.position, point.acceleration, ik,
          StructuralDamping{prov.structural_alpha, prov.structural_beta}, "between");
      const ClosedLoopFigures f = AnalyzeClosedLoop(
          fresh.linear, actuator, Gains{evaluation.K_T, evaluation.K_L},
          designed.participation_min);
      EXPECT_TRUE(f.stable) << "s = " << s << ": spectral abscissa " << f.spectral_abscissa;
      EXPECT_GE(f.min_ee_decay, designed.decay_min) << "s = " << s;
      min_damping = std::min(min_damping, f.min_ee_damping);
    }
  }
  EXPECT_NEAR(min_damping, std::stod(prov.extras.at("between_samples_min_ee_damping")), 1e-6);
}

}  // namespace
}  // namespace cdpm

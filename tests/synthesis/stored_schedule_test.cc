// The stored paper-case schedule (schedules/paper-circle.json, `make schedules`) is still valid
// for the current code: designed for the current paper robot, and its recorded figures still hold
// when recomputed from scratch (fresh inverse kinematics and linearisation at every sample, and
// the closed loop analysed by AnalyzeClosedLoop).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "cdpm/design/closed_loop.h"
#include "cdpm/design/fe_model.h"
#include "cdpm/design/schedule_synthesis.h"
#include "cdpm/runtime/gain_schedule.h"

namespace cdpm {
namespace {

const std::string kStored = std::string(CDPM_SOURCE_DIR) + "/schedules/paper-circle.json";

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
  const Trajectory trajectory = ParseTrajectoryJson(prov.extras.at("trajectory_json"));
  EXPECT_EQ(trajectory.ToJson(), PaperCircle().ToJson());
  const IkMethod ik = prov.extras.at("ik") == "sag" ? IkMethod::kSag : IkMethod::kMassless;
  const double participation_min = std::stod(prov.extras.at("participation_min"));
  const double decay_min = std::stod(prov.extras.at("decay_min"));
  ActuatorModel actuator;
  actuator.kind = data.actuator;
  actuator.winch_lag = data.winch_lag;
  const FeModel model(data.robot);
  ASSERT_EQ(model.elements_per_cable(), prov.elements_per_cable);
  for (int k = 0; k < schedule.num_samples(); ++k) {
    const ScheduleSample& sample = data.samples[k];
    const NominalPoint fresh =
        ComputeNominalPoint(model, trajectory.Evaluate(sample.s), ik, prov.structural_alpha,
                            prov.structural_beta, "sample " + std::to_string(k));
    EXPECT_LT((fresh.equilibrium.L - sample.lengths).norm(), 1e-9) << k;
    EXPECT_LT((fresh.equilibrium.tension_ee_end - sample.tensions_ref).norm(), 1e-6) << k;
    const ClosedLoopFigures f = AnalyzeClosedLoop(fresh.linear, actuator,
                                                  Gains{sample.K_T, sample.K_L}, participation_min);
    EXPECT_TRUE(f.stable) << k;
    EXPECT_NEAR(f.min_ee_damping, sample.min_ee_damping, 1e-6) << k;
    EXPECT_NEAR(f.spectral_abscissa, sample.spectral_abscissa,
                1e-6 * std::fabs(sample.spectral_abscissa))
        << k;
    EXPECT_GE(f.min_ee_decay, decay_min * (1 - 1e-6)) << k;
  }
}

}  // namespace
}  // namespace cdpm

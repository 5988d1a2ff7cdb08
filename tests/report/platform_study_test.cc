// The report's rigid-platform figures (platform_study.h) on the stored cogiro schedule: the per-
// sample figures are the file's (the gains' range recomputed here from the file's matrices), the
// modes at the middle sample are those of the FE equilibrium under the schedule's recorded lengths
// there (a second method: equilibrium under given lengths instead of the IK), and the page and
// summary.json carry them. The validation's scan and runs are not needed for these checks.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include <nlohmann/json.hpp>

#include "cdpm/design/modal_analysis.h"
#include "cdpm/design/nominal_model.h"
#include "cdpm/design/platform_study.h"
#include "cdpm/design/robot_study.h"
#include "cdpm/design/study_report.h"
#include "cdpm/design/trajectory_target.h"
#include "cdpm/runtime/gain_schedule.h"

namespace cdpm {
namespace {

const std::string kCogiro = std::string(CDPM_SOURCE_DIR) + "/schedules/cogiro.json";

ValidationReport ContextOnly(const GainSchedule& schedule) {
  ValidationReport report;
  report.context = ReadScheduleContext(schedule);
  return report;
}

TEST(PlatformStudy, FiguresAreTheSchedulesAndTheModesThoseUnderItsLengths) {
  const GainSchedule schedule = LoadGainSchedule(kCogiro);
  const ScheduleData& data = schedule.data();
  const ValidationReport report = ContextOnly(schedule);
  const PlatformStudy study = StudyPlatformSchedule(schedule, report);
  ASSERT_EQ(study.samples.size(), data.samples.size());
  for (std::size_t k = 0; k < data.samples.size(); ++k) {
    const ScheduleSample& sample = data.samples[k];
    EXPECT_EQ(study.samples[k].s, sample.s);
    EXPECT_EQ(study.samples[k].min_ee_damping, sample.min_ee_damping);
    EXPECT_EQ(study.samples[k].spectral_abscissa, sample.spectral_abscissa);
    double largest = 0.0;
    for (Eigen::Index i = 0; i < sample.K_T.size(); ++i) largest = std::max(largest, std::abs(sample.K_T.data()[i]));
    EXPECT_EQ(study.samples[k].k_t_max, largest);
    EXPECT_EQ(study.samples[k].k_l_min, *std::min_element(sample.K_L.data(), sample.K_L.data() + sample.K_L.size()));
    EXPECT_TRUE(std::isnan(study.samples[k].min_ee_decay)) << "no scan given";
  }
  // The middle sample, and its modes from the equilibrium under its recorded lengths.
  const auto sample = std::find_if(data.samples.begin(), data.samples.end(),
                                   [&](const ScheduleSample& x) { return x.s == study.modes_s; });
  ASSERT_NE(sample, data.samples.end());
  EXPECT_LE(std::abs(study.modes_s - 0.5 * (data.s_min + data.s_max)), 0.5 * (data.s_max - data.s_min) / (data.samples.size() - 1));
  const NominalModel model(data.robot);
  const NominalTarget target = TrajectoryTarget(report.context.trajectory, study.modes_s, data.robot);
  const NominalPoint under = model.AtLengths(sample->lengths, target, {});
  EXPECT_LT((under.ee_position() - study.modes_position).norm(), 1e-6);
  EXPECT_LT((under.ee_rotation_vector() - study.modes_rotation_vector).norm(), 1e-6);
  const Modes modes = ComputeModes(under.linear);
  ASSERT_GE(study.frequencies_hz.size(), 12u);
  bool rotational = false;
  for (std::size_t j = 0; j < study.frequencies_hz.size(); ++j) {
    const Eigen::Index i = static_cast<Eigen::Index>(j);
    EXPECT_NEAR(study.frequencies_hz[j], modes.frequencies_hz[i], 1e-5 * modes.frequencies_hz[i]) << j;
    EXPECT_NEAR(study.participation[j], modes.ee_participation[i], 1e-4) << j;
    EXPECT_LE(study.participation_rotational[j], study.participation[j] + 1e-12) << j;
    rotational = rotational || study.participation_rotational[j] > 0.1;
  }
  EXPECT_TRUE(rotational) << "the platform's rotational modes are among the shown";
  EXPECT_FALSE(study.simulated);
}

TEST(PlatformStudy, PageAndSummaryCarryThePlatformFigures) {
  const GainSchedule schedule = LoadGainSchedule(kCogiro);
  RobotStudy r;
  r.robot_name = "cogiro";
  r.schedule_source = kCogiro;
  r.participation_min = 0.2;
  r.robustness = false;
  r.platform = StudyPlatformSchedule(schedule, ContextOnly(schedule));
  r.platform->simulated = true;
  r.platform->scheduled.ee_orientation_error_max_mrad = Eigen::Vector3d(0.1, 0.2, 0.3);
  StudyInputs in;
  in.robot = PaperRobot();
  in.robots.push_back(r);
  const std::string page = RenderStudyReport(in);
  EXPECT_NE(page.find("Rigid platform: open-loop modes at the sample s = "), std::string::npos);
  EXPECT_NE(page.find("of it rotational"), std::string::npos);
  EXPECT_NE(page.find("orientation, with the schedule [mrad]"), std::string::npos);
  EXPECT_NE(page.find("robustness variants are not run in this report"), std::string::npos);
  const nlohmann::json summary = nlohmann::json::parse(StudySummaryJson(in));
  const nlohmann::json& platform = summary.at("robots").at(0).at("platform");
  EXPECT_EQ(platform.at("samples").size(), schedule.data().samples.size());
  EXPECT_EQ(platform.at("modes").at("frequencies_hz").size(), r.platform->frequencies_hz.size());
  EXPECT_DOUBLE_EQ(platform.at("simulation").at("schedule").at("ee_orientation_error_max_mrad")[2].get<double>(), 0.3);
  EXPECT_FALSE(summary.at("robots").at(0).at("validation").at("robustness_run").get<bool>());
}

}  // namespace
}  // namespace cdpm

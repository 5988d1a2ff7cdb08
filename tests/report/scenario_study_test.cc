// The scenario study (scenario_study.h): the reductions are 100 (1 − c/u) of the rows' own
// figures and 0 for the no-control row; an axis not excited has none; the settling time is the
// simulation's rule; a short real study (0.3 s windows) gives each row the figures of the run it
// names (recomputed here by an independent Simulate), a missing schedule is a row with its note,
// the LQR reference reduces the held hammer's response on the hit axis, and the page and the JSON
// carry the tables.
#include "cdpm/design/scenario_study.h"

#include <gtest/gtest.h>

#include <cmath>

#include <nlohmann/json.hpp>

#include "cdpm/design/html_document.h"
#include "cdpm/design/study_report.h"
#include "cdpm/runtime/gain_schedule.h"

namespace cdpm {
namespace {

ScenarioRow Row(const std::string& key, Eigen::Vector3d rms, Eigen::Vector3d peak, int reference) {
  ScenarioRow r;
  r.controller = key;
  r.label = key;
  r.ran = true;
  r.rms_mm = rms;
  r.peak_mm = peak;
  r.reference = reference;
  return r;
}

TEST(ScenarioStudy, ReductionsAreOfTheRowsOwnFigures) {
  std::vector<ScenarioRow> rows = {Row("none", {2.0, 4.0, 1e-9}, {5.0, 8.0, 1e-9}, 0),
                                   Row("a", {1.0, 1.0, 0.5}, {2.5, 10.0, 1.0}, 0),
                                   Row("b", {3.0, 0.4, 0.1}, {1.0, 1.0, 1.0}, -1)};
  rows.push_back(Row("d", {1, 1, 1}, {1, 1, 1}, 4));
  rows.back().ran = false;
  rows.push_back(Row("e", {1, 1, 1}, {1, 1, 1}, 3));  // its reference did not run
  ComputeReductions(&rows);
  for (int a = 0; a < 2; ++a) {
    EXPECT_DOUBLE_EQ(rows[0].rms_reduction_percent[a], 0.0);
    EXPECT_DOUBLE_EQ(rows[0].peak_reduction_percent[a], 0.0);
    EXPECT_DOUBLE_EQ(rows[1].rms_reduction_percent[a], 100.0 * (1.0 - rows[1].rms_mm[a] / rows[0].rms_mm[a]));
    EXPECT_DOUBLE_EQ(rows[1].peak_reduction_percent[a], 100.0 * (1.0 - rows[1].peak_mm[a] / rows[0].peak_mm[a]));
  }
  EXPECT_DOUBLE_EQ(rows[1].rms_reduction_percent[0], 50.0);
  EXPECT_DOUBLE_EQ(rows[1].peak_reduction_percent[1], -25.0);
  // z was not excited without control (1e-9 of 4 mm): no reduction.
  EXPECT_TRUE(std::isnan(rows[1].rms_reduction_percent[2]));
  EXPECT_TRUE(std::isnan(rows[0].rms_reduction_percent[2]));
  EXPECT_TRUE(rows[2].rms_reduction_percent.array().isNaN().all());  // no reference
  EXPECT_TRUE(rows[4].rms_reduction_percent.array().isNaN().all());  // reference not run
}

TEST(ScenarioStudy, SettlingTimeIsTheLastExcursionBeyondFivePercent) {
  std::vector<double> t, e;
  const double tau = 0.7;
  for (int k = 0; k <= 10000; ++k) {
    t.push_back(2.0 + 1e-3 * k);
    e.push_back(-std::exp(-1e-3 * k / tau) * (k % 2 ? 1.0 : 0.999));
  }
  EXPECT_NEAR(SettlingTime(t, e), tau * std::log(20.0), 2e-3);
  EXPECT_EQ(SettlingTime(t, std::vector<double>(t.size(), 0.0)), 0.0);
}

class ScenarioStudyRun : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    schedule_ = new GainSchedule(LoadGainSchedule(std::string(CDPM_SOURCE_DIR) + "/schedules/paper-circle-max-damping.json"));
    model_ = new FeModel(PaperRobot());
    ScenarioStudyInputs in;
    in.model = model_;
    in.damping = {0.0, 1e-5};
    in.controllers.push_back({"none", "no control", "#000000", false, ControllerKind::kNone, IkMethod::kSag,
                              nullptr, nullptr, nullptr, ""});
    in.controllers.push_back({"max_damping", "schedule", "#0072B2", false, ControllerKind::kSchedule,
                              IkMethod::kSag, schedule_, nullptr, nullptr, "no frozen gains in this test"});
    options_.impulse_time = 0.1;
    options_.window = 0.3;
    options_.gust_duration = 0.3;
    options_.psd_segment = 0.2;
    study_ = new ScenarioStudy(RunScenarioStudy(in, options_));
  }
  static void TearDownTestSuite() {
    delete study_;
    delete model_;
    delete schedule_;
  }
  static const ScenarioResult& Scenario(const std::string& key) {
    for (const auto& s : study_->scenarios) {
      if (s.key == key) return s;
    }
    ADD_FAILURE() << key << " missing";
    return study_->scenarios.front();
  }
  static GainSchedule* schedule_;
  static FeModel* model_;
  static ScenarioStudy* study_;
  static ScenarioStudyOptions options_;
};
GainSchedule* ScenarioStudyRun::schedule_ = nullptr;
FeModel* ScenarioStudyRun::model_ = nullptr;
ScenarioStudy* ScenarioStudyRun::study_ = nullptr;
ScenarioStudyOptions ScenarioStudyRun::options_;

TEST_F(ScenarioStudyRun, EveryScenarioInOrderWithTheNoControlRowFirst) {
  std::vector<std::string> keys;
  for (const auto& s : study_->scenarios) keys.push_back(s.key);
  EXPECT_EQ(keys, (std::vector<std::string>{"hammer_hold_x", "hammer_hold_y", "hammer_hold_z", "hammer_circle_x",
                                            "hammer_circle_y", "hammer_circle_z", "payload_hold", "gust_hold"}));
  for (const auto& s : study_->scenarios) {
    ASSERT_GE(s.rows.size(), 2u) << s.key;
    EXPECT_EQ(s.rows[0].controller, "none");
    EXPECT_TRUE(s.rows[0].ran) << s.key;
    EXPECT_EQ(s.rows[0].status, "completed") << s.key;
  }
}

TEST_F(ScenarioStudyRun, TheScheduleRowIsTheIndependentRunsFigures) {
  const ScenarioResult& s = Scenario("hammer_circle_y");
  const ScenarioRow& none = s.rows[0];
  const ScenarioRow& ours = s.rows[1];
  ASSERT_TRUE(ours.ran);
  SimulationOptions options;
  options.duration = options_.impulse_time + options_.window;
  options.output_interval = options_.output_interval;
  Disturbance d;
  d.impulse = options_.impulse;
  d.axis = 1;
  d.start = options_.impulse_time;
  d.spec = "impulse";
  options.disturbances = {d};
  const SimulationResult run = Simulate(*model_, PaperCircle(), {ControllerKind::kSchedule, schedule_}, options);
  for (int a = 0; a < 3; ++a) {
    EXPECT_DOUBLE_EQ(ours.rms_mm[a], run.summary.caused_rms_mm[a]) << a;
    EXPECT_DOUBLE_EQ(ours.peak_mm[a], run.summary.caused_peak_mm[a]) << a;
    EXPECT_DOUBLE_EQ(ours.settling_s[a], run.summary.caused_settling_time_s[a]) << a;
    EXPECT_DOUBLE_EQ(ours.rms_reduction_percent[a], 100.0 * (1.0 - ours.rms_mm[a] / none.rms_mm[a])) << a;
    EXPECT_DOUBLE_EQ(none.rms_reduction_percent[a], 0.0) << a;
  }
  EXPECT_GT(none.rms_mm[1], 0.0);
}

TEST_F(ScenarioStudyRun, AMissingScheduleIsARowWithItsNote) {
  const ScenarioResult& s = Scenario("gust_hold");
  EXPECT_FALSE(s.rows[1].ran);
  EXPECT_EQ(s.rows[1].note, "no frozen gains in this test");
  EXPECT_TRUE(s.rows[1].rms_reduction_percent.array().isNaN().all());
  ASSERT_EQ(s.traces.size(), 1u);  // only the run that ran
  ASSERT_EQ(s.traces[0].psd.size(), 3u);
  EXPECT_GT(s.traces[0].psd[0].density.size(), 2u);
}

TEST_F(ScenarioStudyRun, TheLqrReferenceReducesTheHeldHammerOnItsAxis) {
  ASSERT_TRUE(study_->lqr.solved) << study_->lqr.message;
  for (int a = 0; a < 3; ++a) {
    const ScenarioResult& s = Scenario(std::string("hammer_hold_") + "xyz"[a]);
    const ScenarioRow& none = s.rows[s.rows.size() - 2];
    const ScenarioRow& lqr = s.rows.back();
    ASSERT_EQ(lqr.controller, "lqr");
    ASSERT_EQ(none.controller, "linear_none");
    EXPECT_TRUE(lqr.linear_model && none.linear_model);
    EXPECT_LT(lqr.rms_mm[a], none.rms_mm[a]) << a;
    EXPECT_DOUBLE_EQ(lqr.rms_reduction_percent[a], 100.0 * (1.0 - lqr.rms_mm[a] / none.rms_mm[a]));
    // The linear model without control follows the nonlinear one (the same impulse, 0.3 s).
    EXPECT_NEAR(none.peak_mm[a], s.rows[0].peak_mm[a], 0.05 * s.rows[0].peak_mm[a]) << a;
    EXPECT_GT(study_->lqr.impulse_cost[a], 0.0);
  }
}

TEST_F(ScenarioStudyRun, TheLimitChartHasTheModesBelowTenHertz) {
  ASSERT_FALSE(study_->limits.modes.empty());
  int ee = 0;
  for (const auto& m : study_->limits.modes) {
    EXPECT_LT(m.frequency_hz, 10.0);
    EXPECT_GT(m.open_loop_damping, 0.0);
    ee += m.is_ee_mode;
  }
  EXPECT_EQ(ee, 3);
}

TEST_F(ScenarioStudyRun, ThePageAndTheSummaryCarryTheTables) {
  StudyInputs in;
  in.robot = PaperRobot();
  in.scenarios = *study_;
  const std::string html = RenderStudyReport(in);
  EXPECT_NE(html.find("Disturbance scenarios: the vibration caused"), std::string::npos);
  EXPECT_NE(html.find("Per-mode limit chart"), std::string::npos);
  EXPECT_NE(html.find("log10 PSD y"), std::string::npos);
  const nlohmann::json j = nlohmann::json::parse(StudySummaryJson(in));
  const auto& rows = j["scenarios"]["scenarios"]["hammer_circle_y"]["rows"];
  EXPECT_EQ(rows[1]["controller"], "max_damping");
  EXPECT_EQ(rows[1]["reference"], "none");
  EXPECT_DOUBLE_EQ(rows[1]["rms_mm"][1].get<double>(), Scenario("hammer_circle_y").rows[1].rms_mm[1]);
  EXPECT_TRUE(j["scenarios"]["scenarios"]["gust_hold"]["rows"][1]["rms_mm"][0].is_null());
  EXPECT_TRUE(j["scenarios"]["lqr_reference"]["solved"].get<bool>());
  EXPECT_FALSE(j["scenarios"]["mode_limits"]["modes"].empty());
  // The gains of the schedule and the sensor-set comparison (its figures: sensor_set_comparison_test).
  EXPECT_NE(html.find("Gains of the schedules"), std::string::npos);
  EXPECT_NE(html.find("Sensor sets against the full-state LQR bound"), std::string::npos);
  ASSERT_EQ(study_->gains.size(), 1u);
  EXPECT_EQ(study_->gains[0].sensors, "ee-tension");
  EXPECT_EQ(j["scenarios"]["sensor_sets"]["rows"].size(), 6u);
  EXPECT_EQ(j["scenarios"]["sensor_sets"]["rows"][1]["key"], "lqr");
}

}  // namespace
}  // namespace cdpm

namespace cdpm {
namespace {

// The gain blocks of a schedule with anchor load cells and an EE velocity sensor: K_A and K_V at
// the first sample as stored, every block's norm range over the samples; and on the page.
TEST(ScenarioGains, TheExtraSensorsBlocksAreSummarisedAndShown) {
  ScheduleData data =
      LoadGainSchedule(std::string(CDPM_SOURCE_DIR) + "/schedules/paper-circle-max-damping.json").data();
  data.sensors.anchor_tension = data.sensors.ee_velocity = true;
  const int N = static_cast<int>(data.samples.front().K_T.rows());
  for (size_t k = 0; k < data.samples.size(); ++k) {
    ScheduleSample& s = data.samples[k];
    s.K_A = (1e-5 * (1.0 + k)) * Eigen::MatrixXd::Identity(N, N);
    s.anchor_tensions_ref = s.tensions_ref;
    s.K_V = Eigen::MatrixXd::Constant(N, 3, 0.01 * (1.0 + k));
    s.ee_velocity_ref = Eigen::Vector3d::Zero();
  }
  data.design.reset();  // the record's sensors are not the point here
  const GainSchedule schedule = GainSchedule::FromData(data);
  const GainBlockSummary g = SummariseGains("test", schedule);
  const int K = static_cast<int>(data.samples.size());
  EXPECT_EQ(g.sensors, "ee-tension,anchor-tension,ee-velocity");
  EXPECT_EQ(g.samples, K);
  EXPECT_TRUE(g.first_k_a.isApprox(1e-5 * Eigen::MatrixXd::Identity(N, N)));
  EXPECT_TRUE(g.first_k_v.isApprox(Eigen::MatrixXd::Constant(N, 3, 0.01)));
  EXPECT_NEAR(g.k_a[0], 1e-5 * std::sqrt(N), 1e-18);
  EXPECT_NEAR(g.k_a[1], 1e-5 * K * std::sqrt(N), 1e-15);
  EXPECT_NEAR(g.k_v[1], 0.01 * K * std::sqrt(3.0 * N), 1e-12);
  const GainBlockSummary plain =
      SummariseGains("plain", LoadGainSchedule(std::string(CDPM_SOURCE_DIR) + "/schedules/paper-circle-max-damping.json"));
  EXPECT_TRUE(std::isnan(plain.k_a[0]) && std::isnan(plain.k_v[0]));
  EXPECT_EQ(plain.first_k_a.size(), 0);

  StudyInputs in;
  in.robot = PaperRobot();
  in.scenarios.gains = {plain, g};
  in.scenarios.scenarios.push_back(ScenarioResult{});  // not empty: the sections render
  const std::string html = RenderStudyReport(in);
  EXPECT_NE(html.find("Gains of the schedules"), std::string::npos);
  EXPECT_NE(html.find("test: K_A (anchor-end tensions) at the first sample"), std::string::npos);
  EXPECT_NE(html.find("test: K_V (EE velocity) at the first sample"), std::string::npos);
  EXPECT_EQ(html.find("plain: K_A"), std::string::npos);
  const nlohmann::json j = nlohmann::json::parse(StudySummaryJson(in));
  EXPECT_EQ(j["scenarios"]["gains"][1]["first_k_v"][0][2].get<double>(), 0.01);
}

}  // namespace
}  // namespace cdpm

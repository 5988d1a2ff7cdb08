// The study report's page from synthetic runs: every figure of the issue is there, readable
// (axes, units, legends), the seed's numbers sit next to ours, reductions are computed right.
#include "cdpm/design/study_report.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cdpm/design/svg_plot.h"

namespace cdpm {
namespace {

// A decaying oscillation of amplitude `amplitude` [m] on every axis, 2 s at 100 Hz.
SimulationResult SyntheticRun(double amplitude, int num_cables) {
  SimulationResult r;
  const int K = 201;
  SimulationSeries& s = r.series;
  s.time.resize(K);
  s.ee_position.resize(3, K);
  s.ee_desired.setZero(3, K);
  s.ee_velocity.resize(3, K);
  s.ee_velocity_desired.setZero(3, K);
  s.cable1_midpoint.resize(3, K);
  s.delta_length.setZero(num_cables, K);
  for (int k = 0; k < K; ++k) {
    const double t = 0.01 * k;
    s.time[k] = t;
    for (int a = 0; a < 3; ++a) {
      s.ee_position(a, k) = amplitude * std::sin(6.0 * t + a) * std::exp(-t);
      s.ee_velocity(a, k) = 6.0 * amplitude * std::cos(6.0 * t + a) * std::exp(-t);
      s.cable1_midpoint(a, k) = 2.0 * amplitude * std::sin(9.0 * t + a);
    }
  }
  r.summary.ee_error_max_mm = Eigen::Vector3d::Constant(1000 * amplitude);
  r.summary.ee_error_mean_mm = Eigen::Vector3d::Constant(500 * amplitude);
  r.summary.steps = K;
  r.summary.real_time_factor = 10.0;
  return r;
}

StudyInputs SyntheticInputs() {
  StudyInputs in;
  in.robot = PaperRobot();
  in.trajectory_description = "circle";
  in.schedule_source = "synthetic";
  const int N = in.robot.num_cables();
  in.nominal_time = {0.0, 5.0, 10.0};
  in.lengths_sag = Eigen::MatrixXd::Constant(N, 3, 25.0);
  in.lengths_massless = Eigen::MatrixXd::Constant(N, 3, 25.01);
  in.tensions_sag = Eigen::MatrixXd::Constant(N, 3, 100.0);
  in.tensions_massless = Eigen::MatrixXd::Constant(N, 3, 99.0);
  in.uncontrolled_seed = {"no control (massless IK)", "#999999", true, SyntheticRun(0.010, N)};
  in.paper = {"seed's controller", "#D55E00", false, SyntheticRun(0.008, N)};
  in.uncontrolled_ours = {"no control (sag IK)", "#000000", false, SyntheticRun(0.010, N)};
  in.ours = {"our schedule", "#0072B2", false, SyntheticRun(0.001, N)};
  in.ours_scan.s = {0.0, 0.5, 1.0};
  in.ours_scan.min_ee_damping = {0.7, 0.72, 0.71};
  in.damping_target = 0.7;
  in.validation.push_back({"fingerprint", true, 1, 1, "==", "", "ok"});
  return in;
}

int Occurrences(const std::string& text, const std::string& what) {
  int n = 0;
  for (auto i = text.find(what); i != std::string::npos; i = text.find(what, i + 1)) ++n;
  return n;
}

TEST(StudyReport, ReductionPercent) {
  const Eigen::Vector3d r = ReductionPercent({6.24, 10.5, 36.9}, {4.4, 4.7, 31.4});
  // The seed's max amplitudes give 29.5 %, 55.2 %, 14.9 % (close to its quoted mean reductions).
  EXPECT_NEAR(r[0], 100 * (1 - 4.4 / 6.24), 1e-12);
  EXPECT_NEAR(r[1], 55.238, 1e-3);
  EXPECT_NEAR(r[2], 14.905, 1e-3);
}

TEST(StudyReport, PageHasEveryFigureTheSeedsNumbersAndTheAssumptions) {
  const StudyInputs in = SyntheticInputs();
  const std::string html = RenderStudyReport(in);
  // Figs 7, 7b, 8, 9 (x, y, z), 10 (x, y, z), 11 (3 local axes), 2 winch plots, the damping.
  EXPECT_EQ(Occurrences(html, "<svg "), 3 + 3 + 3 + 3 + 2 + 1);
  for (const char* caption : {"Fig 7:", "Fig 8:", "Fig 9:", "Fig 10:", "Fig 11:"}) {
    EXPECT_NE(html.find(caption), std::string::npos) << caption;
  }
  for (const char* number : {"6.24", "10.50", "36.90", "4.40", "4.70", "31.40", "29.6", "54.6", "14.9"}) {
    EXPECT_NE(html.find(number), std::string::npos) << number;
  }
  EXPECT_NE(html.find("40 x 30 x 10 m"), std::string::npos);
  EXPECT_NE(html.find("10 m below"), std::string::npos);
  // Ours: 10 mm -> 1 mm max is a 90 % reduction.
  EXPECT_NE(html.find(">90.0</td>"), std::string::npos);
  // Axis titles with units and every run in the legends.
  EXPECT_NE(html.find("EE error x [mm]"), std::string::npos);
  EXPECT_NE(html.find("EE velocity error z [mm/s]"), std::string::npos);
  EXPECT_NE(html.find("time [s]"), std::string::npos);
  for (const StudyRun* run : {&in.uncontrolled_seed, &in.paper, &in.uncontrolled_ours, &in.ours}) {
    EXPECT_GE(Occurrences(html, ">" + XmlEscape(run->label) + "</text>"), 9) << run->label;
  }
  EXPECT_EQ(html.find("<script"), std::string::npos);
}

TEST(StudyReport, WritesIndexAndSummary) {
  const std::string dir = testing::TempDir() + "/study_report_test";
  const std::string index = WriteStudyReport(dir, SyntheticInputs());
  EXPECT_TRUE(std::filesystem::exists(index));
  std::ifstream in(dir + "/summary.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_NEAR(j["reductions"]["ours"]["max_percent"][2].get<double>(), 90.0, 1e-9);
  EXPECT_NEAR(j["reductions"]["paper"]["mean_percent"][0].get<double>(), 20.0, 1e-9);
  EXPECT_EQ(j["seed"]["max_uncontrolled_mm"][2].get<double>(), 36.9);
  EXPECT_TRUE(j["validation"]["passed"].get<bool>());
}

}  // namespace
}  // namespace cdpm

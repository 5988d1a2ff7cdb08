// The report's sections for the example robots (robot_study.h): the residual figures are read
// from the validation's checks, the reductions computed from them, every check shown, and a
// robot without a schedule says why instead of showing figures.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include <nlohmann/json.hpp>

#include "cdpm/design/robot_study.h"
#include "cdpm/design/study_report.h"

namespace cdpm {
namespace {

ValidationCheck Residual(const char* axis, double with, double without) {
  ValidationCheck c;
  c.name = std::string("simulation.residual_vibration_rms_") + axis;
  c.value = with;
  c.limit = without;
  c.relation = CheckRelation::kLess;
  c.unit = "mm";
  c.passed = with < without;
  return c;
}

RobotStudy Studied() {
  RobotStudy r;
  r.robot_name = "three-cable";
  r.schedule_source = "schedules/three-cable.json";
  r.description = "3 cables";
  r.participation_min = 0.2;
  r.decay_min = 0.5;
  r.damping_target = 0.7;
  r.scan.s = {0.0, 0.5, 1.0};
  r.scan.at_sample = {true, false, true};
  r.scan.min_ee_damping = {0.9, 0.85, 0.95};
  r.scan.min_ee_decay = {10.0, 9.5, 11.0};
  r.scan.spectral_abscissa = {-1e-3, -1e-3, -1e-3};
  r.scan.length_error = {0.0, 1e-5, 0.0};
  r.validation = {Residual("x", 1.0, 4.0), Residual("y", 3.0, 2.0), Residual("z", 2.5, 5.0)};
  return r;
}

TEST(RobotSections, ResidualFiguresComeFromTheValidationChecks) {
  const RobotStudy r = Studied();
  EXPECT_EQ(ResidualWithSchedule(r), Eigen::Vector3d(1.0, 3.0, 2.5));
  EXPECT_EQ(ResidualWithoutControl(r), Eigen::Vector3d(4.0, 2.0, 5.0));
  RobotStudy none;
  EXPECT_TRUE(std::isnan(ResidualWithSchedule(none).x()));
}

TEST(RobotSections, PageAndSummaryShowEveryRobot) {
  StudyInputs in;
  in.robot = PaperRobot();
  in.robots.push_back(Studied());
  RobotStudy missing;
  missing.schedule_source = "schedules/long-span.json";
  missing.error = "schedules/long-span.json does not exist";
  in.robots.push_back(missing);
  const std::string page = RenderStudyReport(in);
  EXPECT_NE(page.find("Beyond the seed: the example robots"), std::string::npos);
  EXPECT_NE(page.find("Robot three-cable"), std::string::npos);
  EXPECT_NE(page.find("simulation.residual_vibration_rms_y"), std::string::npos);
  EXPECT_NE(page.find("No figures: schedules/long-span.json does not exist"), std::string::npos);
  EXPECT_NE(page.find("FAILED"), std::string::npos);  // the y residual check fails
  const nlohmann::json summary = nlohmann::json::parse(StudySummaryJson(in));
  const nlohmann::json& robots = summary.at("robots");
  ASSERT_EQ(robots.size(), 2u);
  EXPECT_EQ(robots[0].at("robot"), "three-cable");
  EXPECT_DOUBLE_EQ(robots[0].at("residual_reduction_percent")[0].get<double>(), 75.0);
  EXPECT_DOUBLE_EQ(robots[0].at("residual_reduction_percent")[1].get<double>(), -50.0);
  EXPECT_DOUBLE_EQ(robots[0].at("residual_reduction_percent")[2].get<double>(), 50.0);
  EXPECT_DOUBLE_EQ(robots[0].at("min_ee_damping").get<double>(), 0.85);
  EXPECT_DOUBLE_EQ(robots[0].at("min_ee_decay").get<double>(), 9.5);
  EXPECT_FALSE(robots[0].at("validation").at("passed").get<bool>());
  EXPECT_EQ(robots[0].at("validation").at("failed"), nlohmann::json({"simulation.residual_vibration_rms_y"}));
  EXPECT_EQ(robots[1].at("error"), "schedules/long-span.json does not exist");
}

}  // namespace
}  // namespace cdpm

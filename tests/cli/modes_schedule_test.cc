// cdpm-design modes --schedule F --s S (docs/modes-command.md): the schedule's robot at its
// trajectory's pose at s, run as a process. Checked against the schedule's own record (the lengths
// at a sample are the design's IK there) and against `modes --robot --at --orientation` where the
// tour is at rest (s = 0, whose "rest" end has no acceleration); the one-line refusals.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "cli/run_cdpm_design.h"

namespace {

using cdpm::testing::RunCdpmDesign;

const std::string kSource = std::string(CDPM_SOURCE_DIR) + "/";
const std::string kCogiro = kSource + "schedules/cogiro.json";

nlohmann::json ReadJson(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return nlohmann::json::parse(text.str());
}

double MaxAbsDifference(const nlohmann::json& a, const nlohmann::json& b) {
  EXPECT_EQ(a.size(), b.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
    worst = std::max(worst, std::abs(a[i].get<double>() - b[i].get<double>()));
  }
  return worst;
}

TEST(ModesSchedule, PlatformAtASampleIsTheDesignsPoseWithRotationalParticipation) {
  const nlohmann::json schedule = ReadJson(kCogiro);
  const nlohmann::json& sample = schedule.at("samples").at(9);
  const double s = sample.at("s").get<double>();
  const auto run = RunCdpmDesign("modes --json --schedule " + kCogiro + " --s " + std::to_string(s));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  // validate's nominal.lengths_at_samples limit: the recorded lengths are this IK's.
  EXPECT_LT(MaxAbsDifference(j.at("lengths"), sample.at("lengths")), 1e-6);
  EXPECT_LT(MaxAbsDifference(j.at("ee_pose").at("position"), sample.at("ee_position")), 1e-6);
  EXPECT_LT(MaxAbsDifference(j.at("ee_pose").at("rotation_vector"), sample.at("ee_orientation")), 1e-6);
  EXPECT_EQ(j.at("ik"), "sag");
  EXPECT_EQ(j.at("schedule").at("file"), kCogiro);
  const std::size_t ndof = 3 * 8 * 9 + 6;  // N = 8, n = 10
  ASSERT_EQ(j.at("frequencies_hz").size(), ndof);
  ASSERT_EQ(j.at("ee_participation_rotational").size(), ndof);
  double rotational = 0.0;
  for (std::size_t k = 0; k < ndof; ++k) {
    const double pi = j["ee_participation"][k], rot = j["ee_participation_rotational"][k];
    EXPECT_LE(rot, pi + 1e-12) << "the rotation is part of the platform's energy";
    rotational = std::max(rotational, rot);
  }
  EXPECT_GT(rotational, 0.1) << "the platform's rotational modes are among them";
  // The table says where along the schedule it is.
  const auto table = RunCdpmDesign("modes --schedule " + kCogiro + " --s " + std::to_string(s));
  ASSERT_EQ(table.exit_code, 0) << table.err;
  EXPECT_NE(table.out.find("schedule " + kCogiro + " at s = "), std::string::npos) << table.out;
  EXPECT_NE(table.out.find("rotational"), std::string::npos) << table.out;
}

TEST(ModesSchedule, AtTheRestingStartItIsTheRobotAtThatPose) {
  const nlohmann::json first = ReadJson(kCogiro).at("samples").at(0);
  const auto scheduled = RunCdpmDesign("modes --json --schedule " + kCogiro + " --s 0");
  ASSERT_EQ(scheduled.exit_code, 0) << scheduled.err;
  const nlohmann::json p = first.at("ee_position"), o = first.at("ee_orientation");
  char at[200];
  std::snprintf(at, sizeof(at), "--at=%.17g,%.17g,%.17g --orientation=%.17g,%.17g,%.17g", p[0].get<double>(),
                p[1].get<double>(), p[2].get<double>(), o[0].get<double>(), o[1].get<double>(), o[2].get<double>());
  const auto direct =
      RunCdpmDesign("modes --json --ik sag --robot " + kSource + "examples/robots/cogiro.json " + std::string(at));
  ASSERT_EQ(direct.exit_code, 0) << direct.err;
  const nlohmann::json a = nlohmann::json::parse(scheduled.out), b = nlohmann::json::parse(direct.out);
  EXPECT_LT(MaxAbsDifference(a.at("lengths"), b.at("lengths")), 1e-9);
  EXPECT_LT(MaxAbsDifference(a.at("frequencies_hz"), b.at("frequencies_hz")), 1e-9);
  EXPECT_LT(MaxAbsDifference(a.at("ee_participation_rotational"), b.at("ee_participation_rotational")), 1e-9);
}

TEST(ModesSchedule, PointMassScheduleGivesItsLengthsAtASample) {
  const std::string paper = kSource + "schedules/paper-circle.json";
  const nlohmann::json sample = ReadJson(paper).at("samples").at(10);
  const auto run = RunCdpmDesign("modes --json --schedule " + paper + " --s " + std::to_string(sample.at("s").get<double>()));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  EXPECT_LT(MaxAbsDifference(j.at("lengths"), sample.at("lengths")), 1e-6);
  EXPECT_FALSE(j.contains("ee_participation_rotational"));
}

TEST(ModesSchedule, MisusedFlagsAreOneLineErrors) {
  struct Case {
    std::string args, expected;
  };
  for (const Case& c : {Case{"modes --schedule " + kCogiro + " --at=1,2,3", "--at is for a point without a schedule"},
                        Case{"modes --schedule " + kCogiro + " --robot " + kSource + "examples/robots/cogiro.json",
                             "--robot is for a point without a schedule"},
                        Case{"modes --schedule " + kCogiro + " --s 25", "--s 25 is outside the schedule's range"},
                        Case{"modes --s 3", "--s needs --schedule"},
                        Case{"modes --schedule /nonexistent.json", "/nonexistent.json"}}) {
    const auto run = RunCdpmDesign(c.args);
    EXPECT_EQ(run.exit_code, 1) << c.args;
    EXPECT_NE(run.err.find(c.expected), std::string::npos) << c.args << ": " << run.err;
    EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << c.args << ": " << run.err;
  }
}

}  // namespace

#include "cdpm/runtime/robot_description.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "cdpm/runtime/gain_schedule.h"
#include "cdpm/runtime/workspace_schedule.h"
#include "cdpm/runtime/input_error.h"
#include <nlohmann/json.hpp>

namespace cdpm {
namespace {

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

const std::string kPaperFile = std::string(CDPM_SOURCE_DIR) + "/examples/robots/paper-case.json";

TEST(RobotDescription, StoredPaperFileIsTheEmbeddedDefault) {
  const RobotDescription from_file = LoadRobotFile(kPaperFile);
  const RobotDescription embedded = PaperRobot();
  EXPECT_EQ(CanonicalRobotJson(from_file), CanonicalRobotJson(embedded));
  EXPECT_EQ(RobotFingerprint(from_file), RobotFingerprint(embedded));
  EXPECT_EQ(from_file.name, embedded.name);
  // model.md §1: EA = 5.37 mm^2 x 160 GPa.
  EXPECT_DOUBLE_EQ(embedded.cables[0].axial_stiffness, 859200.0);
}

TEST(RobotDescription, WrittenJsonReadsBackToTheSamePhysics) {
  RobotDescription robot = PaperRobot();
  robot.cables[2].axial_stiffness = 1.0e6;  // one override
  robot.rayleigh_beta = 1e-5;
  const RobotDescription back = ParseRobotJson(RobotToJson(robot));
  EXPECT_EQ(CanonicalRobotJson(back), CanonicalRobotJson(robot));
  EXPECT_NE(RobotFingerprint(back), RobotFingerprint(PaperRobot()));
}

TEST(RobotDescription, FingerprintIgnoresFormattingAndName) {
  std::string text = ReadFile(kPaperFile);
  RobotDescription a = ParseRobotJson(text);
  a.name = "renamed";
  EXPECT_EQ(RobotFingerprint(a), RobotFingerprint(PaperRobot()));
}

// Each malformed description must be rejected with a message naming the field.
struct BadRobot {
  const char* what;
  const char* from;  // text replaced in the paper file
  const char* to;
  const char* expected_message;
};

void PrintTo(const BadRobot& bad, std::ostream* os) { *os << bad.what; }

class RobotRejects : public ::testing::TestWithParam<BadRobot> {};

TEST_P(RobotRejects, WithAMessageNamingTheField) {
  const BadRobot& bad = GetParam();
  std::string text = ReadFile(kPaperFile);
  const auto at = text.find(bad.from);
  ASSERT_NE(at, std::string::npos) << bad.from;
  text.replace(at, std::string(bad.from).size(), bad.to);
  try {
    ParseRobotJson(text);
    FAIL() << bad.what << ": accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), bad.expected_message) << bad.what;
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << "one line";
  }
}

INSTANTIATE_TEST_SUITE_P(
    Malformed, RobotRejects,
    ::testing::Values(
        BadRobot{"missing field", "\"ee_mass\": 20.0,", "", "robot: missing field 'ee_mass'"},
        BadRobot{"wrong type", "\"ee_mass\": 20.0", "\"ee_mass\": \"heavy\"",
                 "robot.ee_mass: expected a number in [0.001, 1e+05] kg, got \"heavy\""},
        BadRobot{"negative mass", "\"ee_mass\": 20.0", "\"ee_mass\": -1",
                 "robot.ee_mass: expected a number in [0.001, 1e+05] kg, got -1"},
        BadRobot{"NaN mass (not JSON)", "\"ee_mass\": 20.0", "\"ee_mass\": NaN",
                 "robot: invalid JSON: [json.exception.parse_error.101] parse error at line 6, "
                 "column 14: syntax error while parsing value - invalid literal; last read: "
                 "'\"ee_mass\": N'"},
        BadRobot{"short anchor", "[20.0, 15.0, 10.0],", "[20.0, 15.0],",
                 "robot.anchors[0]: expected an array of 3 entries, got an array [20.0,15.0]"},
        BadRobot{"too few cables", "[20.0, 15.0, 10.0], [-20.0, 15.0, 10.0],", "",
                 "robot.anchors: expected an array of at least 3 entries, got an array "
                 "[[-20.0,-15.0,10.0],[20.0,-15.0,10.0]]"},
        BadRobot{"duplicate anchors", "[-20.0, -15.0, 10.0]", "[20.0, 15.0, 10.0]",
                 "robot.anchors[2]: duplicates anchors[0]"},
        BadRobot{"zero stiffness", "\"EA\": 859200.0", "\"EA\": 0",
                 "robot.cable.EA: expected a number in [100, 1e+11] N, got 0"},
        BadRobot{"zero elements", "\"elements_per_cable\": 5", "\"elements_per_cable\": 0",
                 "robot.elements_per_cable: expected an integer >= 1, got 0"},
        BadRobot{"fractional elements", "\"elements_per_cable\": 5", "\"elements_per_cable\": 2.5",
                 "robot.elements_per_cable: expected an integer >= 1, got 2.5"},
        BadRobot{"unknown mass model", "\"lumped\"", "\"diagonal\"",
                 "robot.mass_model: expected one of \"lumped\" | \"consistent\", got \"diagonal\""},
        BadRobot{"inverted tension limits", "\"min\": 10.0", "\"min\": 3000.0",
                 "robot.tension_limits.max: expected a number greater than min = 3000, got 2000.0"},
        BadRobot{"massless interior nodes", "\"rho\": 0.0419", "\"rho\": 0",
                 "robot.cable.rho: rho = 0 needs elements_per_cable = 1 (massless interior "
                 "nodes), got 5 elements"},
        BadRobot{"wrong format", "\"cdpm-robot\"", "\"cdpm-schedule\"",
                 "robot.format: expected \"cdpm-robot\", got \"cdpm-schedule\""},
        BadRobot{"unknown version", "\"version\": 1", "\"version\": 3",
                 "robot.version: expected 1 (point-mass EE) or 2 (rigid platform), got 3"},
        BadRobot{"version 2 with ee_mass", "\"version\": 1", "\"version\": 2",
                 "robot.ee_mass: a version-2 robot gives its mass as platform.mass"},
        BadRobot{"override of the wrong length", "\"elements_per_cable\"",
                 "\"cable_overrides\": [null], \"elements_per_cable\"",
                 "robot.cable_overrides: expected an array of 4 entries, got an array [null]"},
        BadRobot{"negative damping", "\"beta\": 0.0", "\"beta\": -1e-5",
                 "robot.rayleigh.beta: expected a number in [0, 1] s, got -1e-05"}));

// Version 2 (docs/robot-format.md): a rigid platform.
const std::string kPlatformFile =
    std::string(CDPM_SOURCE_DIR) + "/tests/cli/hostile/robots/platform-six.json";

TEST(RobotDescription, PlatformFileReadsAndWritesBack) {
  const RobotDescription robot = LoadRobotFile(kPlatformFile);
  ASSERT_TRUE(robot.platform.has_value());
  EXPECT_EQ(robot.num_cables(), 6);
  EXPECT_EQ(robot.ee_mass, 40.0);
  EXPECT_EQ(robot.platform->inertia(1, 2), 0.45);
  EXPECT_EQ(robot.platform->attachments[3], Eigen::Vector3d(-0.6, -0.1, 0.35));
  EXPECT_EQ(robot.platform->orientation, Eigen::Vector3d(0.05, -0.08, 0.3));
  const RobotDescription back = ParseRobotJson(RobotToJson(robot));
  EXPECT_EQ(CanonicalRobotJson(back), CanonicalRobotJson(robot));
  EXPECT_NE(RobotToJson(robot).find("\"version\": 2"), std::string::npos);
  EXPECT_EQ(RobotToJson(robot).find("ee_mass"), std::string::npos);
  // The platform is part of the physics, hence of the fingerprint.
  RobotDescription turned = robot;
  turned.platform->orientation.z() += 0.1;
  EXPECT_NE(RobotFingerprint(turned), RobotFingerprint(robot));
  // The optional orientation defaults to zero.
  std::string text = ReadFile(kPlatformFile);
  const std::string key = ",\n    \"orientation\": [0.05, -0.08, 0.3]";
  ASSERT_NE(text.find(key), std::string::npos);
  text.erase(text.find(key), key.size());
  EXPECT_EQ(ParseRobotJson(text).platform->orientation, Eigen::Vector3d::Zero());
}

// A time schedule may embed a rigid platform (with its orientation per sample:
// platform_schedule_test.cc); a workspace schedule may not in this version.
TEST(RobotDescription, AWorkspaceScheduleCannotEmbedAPlatformInThisVersion) {
  nlohmann::json schedule = nlohmann::json::parse(
      ReadFile(std::string(CDPM_SOURCE_DIR) + "/tests/runtime/workspace/example-workspace.json"));
  schedule["robot"] = nlohmann::json::parse(ReadFile(kPlatformFile));
  try {
    ParseWorkspaceSchedule(schedule.dump());
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "workspace_schedule.robot.platform: rigid platforms are not supported here in this version (point-mass robots only)");
  }
}

TEST(RobotDescription, APlatformNeedsSixCables) {
  try {
    LoadRobotFile(std::string(CDPM_SOURCE_DIR) + "/tests/cli/hostile/robots/platform-five-cables.json");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("platform-five-cables.json.anchors: a rigid platform needs at least 6 cables "
                        "(rank W = 6, docs/model.md §9), got 5"), std::string::npos) << what;
  }
}

class PlatformRejects : public ::testing::TestWithParam<BadRobot> {};

TEST_P(PlatformRejects, WithAMessageNamingTheField) {
  const BadRobot& bad = GetParam();
  std::string text = ReadFile(kPlatformFile);
  const auto at = text.find(bad.from);
  ASSERT_NE(at, std::string::npos) << bad.from;
  text.replace(at, std::string(bad.from).size(), bad.to);
  try {
    ParseRobotJson(text);
    FAIL() << bad.what << ": accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), bad.expected_message) << bad.what;
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << "one line";
  }
}

INSTANTIATE_TEST_SUITE_P(
    Malformed, PlatformRejects,
    ::testing::Values(
        BadRobot{"non-symmetric inertia", "[0.35, 5.5, 0.45]", "[0.3, 5.5, 0.45]",
                 "robot.platform.inertia: expected a symmetric matrix, got [0][1] = 0.35 but [1][0] = 0.3"},
        BadRobot{"indefinite inertia", "[[4.5, 0.35, -0.2]", "[[-4.5, 0.35, -0.2]",
                 "robot.platform.inertia: expected a positive definite matrix, got eigenvalues "
                 "(-4.5163680161042485, 5.3706134244803785, 6.8957545916238665) kg m^2"},
        BadRobot{"inertia of no rigid body", "[-0.2, 0.45, 6.75]", "[-0.2, 0.45, 16.75]",
                 "robot.platform.inertia: expected the inertia of a rigid body (each principal moment "
                 "at most the sum of the two others), got principal moments (4.381000557589929, 5.598209982607258, 16.770789459802817) kg m^2"},
        BadRobot{"coincident attachments", "[-0.6, -0.1, 0.35]", "[0.6, 0.1, 0.3]",
                 "robot.platform.attachments[3]: coincides with attachments[0] (closer than 1e-06 m): "
                 "every cable needs its own point"},
        BadRobot{"attachments on one line",
                 "[[0.6, 0.1, 0.3], [0.2, 0.55, 0.25], [-0.45, 0.35, 0.2],\n                    "
                 "[-0.6, -0.1, 0.35], [-0.15, -0.5, 0.3], [0.4, -0.35, 0.15]]",
                 "[[0.6, 0, 0], [0.2, 0, 0], [-0.45, 0, 0], [-0.6, 0, 0], [-0.15, 0, 0], [0.4, 0, 0]]",
                 "robot.platform.attachments: the structure matrix W has rank 5 < 6 at the nominal pose "
                 "(G at (0.19000000000000009, -0.20666666666666642, 5.336325988154397) m, orientation (0.05, -0.08, 0.3) rad): the cable "
                 "lines cannot balance every wrench (lines through one point or meeting one line, "
                 "docs/model.md §9)"},
        BadRobot{"one attachment missing", "[-0.15, -0.5, 0.3], [0.4, -0.35, 0.15]]", "[-0.15, -0.5, 0.3]]",
                 "robot.platform.attachments: expected an array of 6 entries, got an array "
                 "[[0.6,0.1,0.3],[0.2,0.55,0.25],[-0.45,0...."},
        BadRobot{"orientation beyond pi", "[0.05, -0.08, 0.3]", "[3.0, 3.0, 0.0]",
                 "robot.platform.orientation: expected a rotation vector of angle <= 3.141592653589793 rad, "
                 "got (3, 3, 0)"},
        BadRobot{"platform in a version-1 file", "\"version\": 2", "\"version\": 1",
                 "robot.platform: a version-1 robot has a point-mass EE (ee_mass); a platform needs \"version\": 2"},
        BadRobot{"platform key typo", "\"mass\": 40.0", "\"mas\": 40.0",
                 "robot.platform: unknown key \"mas\" (did you mean \"mass\"?)"}));

TEST(RobotDescription, ValidateCatchesNaNBuiltInCode) {
  RobotDescription robot = PaperRobot();
  robot.ee_mass = std::nan("");
  try {
    ValidateRobot(robot);
    FAIL() << "NaN mass accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "robot.ee_mass: expected a number in [0.001, 1e+05] kg, got nan");
  }
}

TEST(RobotDescription, AnyNumberOfCablesFromThree) {
  RobotDescription robot = PaperRobot();
  robot.anchors = {{10, 0, 5}, {-5, 8.66, 5}, {-5, -8.66, 5}};
  robot.cables.resize(3);
  EXPECT_NO_THROW(ValidateRobot(robot));
  EXPECT_EQ(ParseRobotJson(RobotToJson(robot)).num_cables(), 3);
}

}  // namespace
}  // namespace cdpm

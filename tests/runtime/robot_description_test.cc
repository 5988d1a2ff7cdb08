#include "cdpm/runtime/robot_description.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "cdpm/runtime/input_error.h"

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
        BadRobot{"unknown version", "\"version\": 1", "\"version\": 2",
                 "robot.version: expected 1 (the only version), got 2"},
        BadRobot{"override of the wrong length", "\"elements_per_cable\"",
                 "\"cable_overrides\": [null], \"elements_per_cable\"",
                 "robot.cable_overrides: expected an array of 4 entries, got an array [null]"},
        BadRobot{"negative damping", "\"beta\": 0.0", "\"beta\": -1e-5",
                 "robot.rayleigh.beta: expected a number in [0, 1] s, got -1e-05"}));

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

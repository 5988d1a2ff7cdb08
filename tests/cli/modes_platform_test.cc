// cdpm-design modes on a rigid platform (robot file version 2, docs/modes-command.md), and every
// other command's refusal of one, run as a process.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "cli/run_cdpm_design.h"

namespace {

using cdpm::testing::RunCdpmDesign;

const std::string kPlatform =
    std::string(CDPM_SOURCE_DIR) + "/tests/cli/hostile/robots/platform-six.json";

TEST(ModesPlatform, JsonKeepsTheKeysAndAddsThePose) {
  const auto run = RunCdpmDesign("modes --json --robot " + kPlatform + " --at=0.3,-0.2,-1 --orientation=0.02,0,0.25");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  const std::size_t ndof = 3 * 6 * 2 + 6;  // N = 6, n = 3
  EXPECT_EQ(j.at("lengths").size(), 6u);
  EXPECT_EQ(j.at("tensions_ee_end").size(), 6u);
  ASSERT_EQ(j.at("frequencies_hz").size(), ndof);
  ASSERT_EQ(j.at("ee_participation").size(), ndof);
  ASSERT_EQ(j.at("ee_participation_rotational").size(), ndof);
  EXPECT_EQ(j.at("ee_pose").at("position"), j.at("ee_equilibrium"));
  ASSERT_EQ(j.at("ee_pose").at("rotation_vector").size(), 3u);
  // The platform turns from the requested orientation by the cables' sag only (milliradians).
  EXPECT_NEAR(j["ee_pose"]["rotation_vector"][2].get<double>(), 0.25, 0.02);
  for (std::size_t k = 0; k < ndof; ++k) {
    const double pi = j["ee_participation"][k], rot = j["ee_participation_rotational"][k];
    EXPECT_GE(pi, 0.0);
    EXPECT_LE(pi, 1.0);
    EXPECT_GE(rot, 0.0);
    EXPECT_LE(rot, pi + 1e-12) << "the rotation is part of the platform's energy";
    if (k > 0) {
      EXPECT_LE(j["frequencies_hz"][k - 1].get<double>(), j["frequencies_hz"][k].get<double>());
    }
  }
  EXPECT_LE(j["ik_certificate"]["kkt_residual_rel"].get<double>(), 1e-12);
  // The default orientation is the robot's nominal one.
  const auto nominal = RunCdpmDesign("modes --json --robot " + kPlatform + " --at=0.3,-0.2,-1");
  ASSERT_EQ(nominal.exit_code, 0) << nominal.err;
  EXPECT_EQ(nlohmann::json::parse(nominal.out).at("orientation"),
            nlohmann::json::array({0.05, -0.08, 0.3}));
}

// --ik sag: the FE equilibrium is at the pose (docs/modes-command.md), the certificate says how.
TEST(ModesPlatform, SagIkPutsThePlatformAtThePose) {
  const auto run = RunCdpmDesign("modes --json --ik sag --robot " + kPlatform + " --at=0.3,-0.2,-1 --orientation=0.02,0,0.25");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  EXPECT_EQ(j.at("ik"), "sag");
  const nlohmann::json& cert = j.at("ik_certificate");
  EXPECT_EQ(cert.at("method"), "sag-kkt-newton");
  EXPECT_LE(cert.at("ee_error_m").get<double>(), 1e-9);
  EXPECT_LE(cert.at("ee_rotation_error_rad").get<double>(), 1e-9);
  EXPECT_LE(cert.at("kkt_residual_rel").get<double>(), 1e-8);
  EXPECT_EQ(cert.at("lower_bounds").size(), 6u);
  EXPECT_EQ(cert.at("ik_tensions"), j.at("tensions_ee_end"));
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(j["ee_pose"]["position"][k].get<double>(), j["at"][k].get<double>(), 1e-9);
    EXPECT_NEAR(j["ee_pose"]["rotation_vector"][k].get<double>(), j["orientation"][k].get<double>(), 1e-9);
  }
  const auto table = RunCdpmDesign("modes --ik sag --robot " + kPlatform + " --at=0,0,-1");
  ASSERT_EQ(table.exit_code, 0) << table.err;
  EXPECT_NE(table.out.find("sag IK at p = (0, 0, -1) m"), std::string::npos) << table.out;
}

TEST(ModesPlatform, TablePrintsTheRotationalShare) {
  const auto run = RunCdpmDesign("modes --robot " + kPlatform + " --at=0,0,-1");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("rigid platform m = 40 kg, ndof = 42"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("mode  frequency [Hz]  EE participation  rotational"), std::string::npos);
}

TEST(ModesPlatform, BadFlagsAreOneLineErrors) {
  auto run = RunCdpmDesign("modes --orientation=0,0,0.1");
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_EQ(run.err, "cdpm-design modes: error: modes: --orientation: the robot has a point-mass EE "
                     "(robot file version 1), no orientation\n");
  run = RunCdpmDesign("modes --robot " + kPlatform + " --ik sag --at=0,0,9");
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_EQ(run.err.rfind("cdpm-design modes: error: inverse kinematics: pose p = (0, 0, 9) m, rotation "
                          "vector (0.05, -0.08, 0.3) rad is unreachable: outside the wrench-feasible "
                          "workspace: ", 0), 0u) << run.err;
  run = RunCdpmDesign("modes --robot " + kPlatform + " --at=0,0,9");
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_EQ(run.err.rfind("cdpm-design modes: error: inverse kinematics: pose p = (0, 0, 9) m, rotation "
                          "vector (0.05, -0.08, 0.3) rad is unreachable: outside the wrench-feasible "
                          "workspace: ", 0), 0u) << run.err;
}

// simulate, synthesize (along a trajectory), validate and limits take platforms
// (simulate_platform_test, platform_synthesis_test, platform_commands_test); a workspace schedule
// does not.
TEST(ModesPlatform, WorkspaceSynthesisRefusesAPlatform) {
  const auto run = RunCdpmDesign("synthesize --workspace --out /tmp/cdpm-platform-refused.json --robot " + kPlatform);
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_EQ(run.err, "cdpm-design synthesize: error: synthesize: --region/--workspace: workspace schedules are for "
                     "point-mass robots (version 1) in this version; a rigid platform's schedule is designed along "
                     "a trajectory (--trajectory)\n");
}

}  // namespace

// `cdpm-design validate` on schedules/three-cable.json: no cable goes slack in the run from rest
// (the circle starts with its 2 s ramp, docs/trajectory-format.md "Smooth start"), and every
// check passes except the two named below, with their measured values and reason (README
// "Beyond the seed"). Before the ramp the circle started at 0.63 m/s from rest, and cable 2 lost
// its 103 N within 5 ms in every run, with or without control (10 slack events with the schedule,
// 1404 on all three cables without control).
#include <gtest/gtest.h>

#include <cstdio>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "cli/run_cdpm_design.h"

namespace cdpm {
namespace {

TEST(ThreeCableValidation, NoSlackAndEveryCheckButTheNamedOnes) {
  const std::string file = std::string(CDPM_SOURCE_DIR) + "/schedules/three-cable.json";
  const cdpm::testing::CommandRun r = cdpm::testing::RunCdpmDesign("validate --schedule " + file + " --json");
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const std::set<std::string> cannot = {
      // After the smooth start the EE error is sub-millimetre with or without control: the 0.9 Hz
      // swing of the cables (EE participation 0.08, below π_min = 0.2), which the max-damping
      // gains take from ζ 3e-5 to 3e-3 only (`limits --schedule schedules/three-cable.json --s 6`).
      // Measured x 0.308 vs 0.289 mm, y 0.352 vs 0.343 mm without control.
      "simulation.residual_vibration_rms_x", "simulation.residual_vibration_rms_y"};
  ASSERT_GE(j.at("checks").size(), 20u);
  bool slack_checked = false;
  for (const auto& c : j["checks"]) {
    const std::string name = c.at("name");
    std::printf("%s %s: %.4g (limit %.4g)\n", c.at("passed").get<bool>() ? "pass" : "FAIL", name.c_str(),
                c.at("value").get<double>(), c.at("limit").get<double>());
    if (cannot.count(name) == 0) {
      EXPECT_TRUE(c.at("passed").get<bool>()) << c.dump();
    }
    if (name == "simulation.slack_events") {
      slack_checked = true;
      EXPECT_EQ(c.at("value").get<double>(), 0.0) << c.dump();
    }
  }
  EXPECT_TRUE(slack_checked);
}

}  // namespace
}  // namespace cdpm

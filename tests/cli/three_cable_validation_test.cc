// `cdpm-design validate` on schedules/three-cable.json: no cable goes slack in the run from rest
// (the circle starts with its 2 s ramp, docs/trajectory-format.md "Smooth start"), and every
// check passes except the two named below, with their measured values and reason (README
// "Beyond the seed"). Before the ramp the circle started at 0.63 m/s from rest, and cable 2 lost
// its 103 N within 5 ms in every run, with or without control (10 slack events with the schedule,
// 1404 on all three cables without control).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli/validate_named_failures.h"

namespace cdpm {
namespace {

TEST(ThreeCableValidation, NoSlackAndEveryCheckButTheNamedOnes) {
  const nlohmann::json j = cdpm::testing::ExpectEveryCheckButTheNamed(
      "three-cable.json",
      {// After the smooth start the EE error is sub-millimetre with or without control: the 0.9 Hz
       // swing of the cables (EE participation 0.08, below π_min = 0.2), which the max-damping
       // gains take from ζ 3e-5 to 3e-3 only (`limits --schedule schedules/three-cable.json --s 6`).
       // Measured x 0.308 vs 0.289 mm, y 0.352 vs 0.343 mm without control.
       "simulation.residual_vibration_rms_x", "simulation.residual_vibration_rms_y"});
  bool slack_checked = false;
  for (const auto& c : j.at("checks")) {
    if (c.at("name") != "simulation.slack_events") continue;
    slack_checked = true;
    EXPECT_TRUE(c.at("passed").get<bool>()) << c.dump();
    EXPECT_EQ(c.at("value").get<double>(), 0.0) << c.dump();
  }
  EXPECT_TRUE(slack_checked);
}

}  // namespace
}  // namespace cdpm

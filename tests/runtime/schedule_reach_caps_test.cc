// design.reach_caps of the schedule format (docs/schedule-format.md): the stored long-span
// schedule's caps read and write back to the same text; a cap that does not lower its target, an
// unknown target or an unknown key is refused in one line naming the path.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "cdpm/runtime/gain_schedule.h"
#include "cdpm/runtime/input_error.h"
#include <fstream>
#include <sstream>

namespace cdpm {
namespace {

std::string Stored() {
  std::ifstream in(std::string(CDPM_SOURCE_DIR) + "/schedules/long-span.json");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string Rejection(const nlohmann::json& document) {
  try {
    ParseGainSchedule(document.dump(), "schedule");
  } catch (const InputError& e) {
    return e.what();
  }
  return "accepted";
}

TEST(ScheduleReachCaps, ReadAndWriteBackUnchanged) {
  const std::string text = Stored();
  const GainSchedule schedule = ParseGainSchedule(text);
  ASSERT_TRUE(schedule.data().design.has_value());
  const auto& caps = schedule.data().design->reach_caps;
  ASSERT_EQ(caps.size(), 2u);
  EXPECT_EQ(caps[0].target, "decay_min");
  EXPECT_EQ(caps[1].target, "damping_target");
  EXPECT_EQ(GainScheduleToJson(schedule), text);
}

TEST(ScheduleReachCaps, BadCapsAreRefusedNamingThePath) {
  nlohmann::json document = nlohmann::json::parse(Stored());
  nlohmann::json edited = document;
  edited["design"]["reach_caps"][0]["requested"] = 1e-6;
  EXPECT_NE(Rejection(edited).find("schedule.design.reach_caps[0].requested: expected more than the "
                                   "record's decay_min"),
            std::string::npos)
      << Rejection(edited);
  edited = document;
  edited["design"]["reach_caps"][1]["target"] = "gain_bound";
  EXPECT_NE(Rejection(edited).find("schedule.design.reach_caps[1].target: expected \"decay_min\" or "
                                   "\"damping_target\""),
            std::string::npos)
      << Rejection(edited);
  edited = document;
  edited["design"]["reach_caps"][0]["why"] = "x";
  EXPECT_NE(Rejection(edited).find("schedule.design.reach_caps[0]"), std::string::npos) << Rejection(edited);
  EXPECT_NE(Rejection(edited).find("why"), std::string::npos) << Rejection(edited);
}

}  // namespace
}  // namespace cdpm

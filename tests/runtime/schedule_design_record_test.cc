// The schedule's design record ("design", docs/schedule-format.md): FromData's rules, the
// trajectory kept as compact text, files without a record; and the enum names with their inverses.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "cdpm/runtime/gain_schedule.h"
#include "runtime/schedule_fixtures.h"

namespace cdpm {
namespace {

// The example record at the ends of its ranges (all accepted).
ScheduleDesignRecord Record() {
  ScheduleDesignRecord r = testing::DesignRecordExample();
  r.ik = "massless";
  r.samples = 2;
  r.damping_target = 1.0;
  r.decay_min = 0.0;
  r.participation_min = 0.0;
  r.structural_damping = "none";
  return r;
}

ScheduleData WithRecord() {
  ScheduleData data = testing::CircleExample(4, ActuatorKind::kRate, Interpolation::kPchip);
  data.design = Record();
  return data;
}

// FromData keeps the trajectory as the compact dump() of its object, which is what the reader
// makes of the file's "trajectory"; the runtime does not look inside it.
TEST(ScheduleDesignRecord, KeepsTheTrajectoryAsCompactText) {
  const GainSchedule schedule = GainSchedule::FromData(WithRecord());
  EXPECT_EQ(schedule.data().design->trajectory_json,
            R"({"center":[0.0,-0.0,1e-300],"name":"ü \" ","period":10.000000000000002,"radius":1,)"
            R"("type":"circle"})");
  nlohmann::json document = nlohmann::json::parse(GainScheduleToJson(schedule));
  EXPECT_EQ(document["design"]["trajectory"], nlohmann::json::parse(Record().trajectory_json));
  EXPECT_EQ(document["design"]["damping_target"], 1.0);
  EXPECT_EQ(document["design"]["ik"], "massless");
  EXPECT_EQ(document["design"]["samples"], 2);
  document["design"]["trajectory"] = {{"anything", {{"at", "all"}}}};
  EXPECT_EQ(ParseGainSchedule(document.dump()).data().design->trajectory_json,
            R"({"anything":{"at":"all"}})");
  // A file without the record (or with "design": null) has none: "not recorded".
  document.erase("design");
  EXPECT_FALSE(ParseGainSchedule(document.dump()).data().design.has_value());
  document["design"] = nullptr;
  EXPECT_FALSE(ParseGainSchedule(document.dump()).data().design.has_value());
}

TEST(ScheduleDesignRecord, FromDataNamesTheRuleBroken) {
  struct Case {
    const char* what;
    std::function<void(ScheduleDesignRecord*)> edit;
    const char* message;
  };
  const std::string deep = std::string(33, '[') + std::string(33, ']');
  const std::vector<Case> cases = {
      {"not JSON", [](ScheduleDesignRecord* r) { r->trajectory_json = "{\"type\": "; },
       "schedule.design.trajectory: expected the text of a JSON object, got text that is not JSON"},
      {"empty text", [](ScheduleDesignRecord* r) { r->trajectory_json.clear(); },
       "schedule.design.trajectory: expected the text of a JSON object, got text that is not JSON"},
      {"an array", [](ScheduleDesignRecord* r) { r->trajectory_json = "[1, 2]"; },
       "schedule.design.trajectory: expected an object, got an array [1,2]"},
      {"too deep", [&](ScheduleDesignRecord* r) { r->trajectory_json = "{\"x\": " + deep + "}"; },
       "schedule.design.trajectory: expected an object nested at most 32 levels deep"},
      {"ik", [](ScheduleDesignRecord* r) { r->ik = "Sag"; },
       "schedule.design.ik: expected one of \"massless\" | \"sag\", got \"Sag\""},
      {"goal", [](ScheduleDesignRecord* r) { r->goal.clear(); },
       "schedule.design.goal: expected a non-empty string, got \"\""},
      {"structure", [](ScheduleDesignRecord* r) { r->structure = ""; },
       "schedule.design.structure: expected one of \"full\" | \"diagonal\", got \"\""},
      {"samples", [](ScheduleDesignRecord* r) { r->samples = 1; },
       "schedule.design.samples: expected an integer >= 2, got 1"},
      {"damping target", [](ScheduleDesignRecord* r) { r->damping_target = std::nextafter(1.0, 2.0); },
       "schedule.design.damping_target: expected a number in [0, 1], got 1.0000000000000002"},
      {"NaN target", [](ScheduleDesignRecord* r) { r->damping_target = std::nan(""); },
       "schedule.design.damping_target: expected a number in [0, 1], got nan"},
      {"decay", [](ScheduleDesignRecord* r) { r->decay_min = -0.5; },
       "schedule.design.decay_min: expected a non-negative number, got -0.5"},
      {"infinite decay",
       [](ScheduleDesignRecord* r) { r->decay_min = std::numeric_limits<double>::infinity(); },
       "schedule.design.decay_min: expected a non-negative number, got inf"},
      {"participation", [](ScheduleDesignRecord* r) { r->participation_min = -0.1; },
       "schedule.design.participation_min: expected a number in [0, 1], got -0.1"},
      {"gain bound", [](ScheduleDesignRecord* r) { r->gain_bound = 0.0; },
       "schedule.design.gain_bound: expected a positive number, got 0"},
      {"structural damping", [](ScheduleDesignRecord* r) { r->structural_damping = "measured"; },
       "schedule.design.structural_damping: expected one of \"robot\" | \"given\" | \"assumed\" | "
       "\"none\", got \"measured\""},
  };
  ASSERT_NO_THROW(GainSchedule::FromData(WithRecord()));
  for (const Case& c : cases) {
    ScheduleData data = WithRecord();
    c.edit(&*data.design);
    EXPECT_EQ(testing::RejectionMessage([&] { GainSchedule::FromData(data); }), c.message) << c.what;
  }
  // The messages are re-rooted under ParseGainSchedule's `where`, like every other.
  nlohmann::json document = nlohmann::json::parse(GainScheduleToJson(GainSchedule::FromData(WithRecord())));
  document["design"]["ik"] = "exact";
  EXPECT_EQ(testing::RejectionMessage([&] { ParseGainSchedule(document.dump(), "plan"); }),
            "plan.design.ik: expected one of \"massless\" | \"sag\", got \"exact\"");
}

TEST(ScheduleEnumNames, EachNameReadsBackAndOthersLeaveTheOutputAlone) {
  for (const ActuatorKind kind : {ActuatorKind::kRate, ActuatorKind::kLength}) {
    ActuatorKind back = kind == ActuatorKind::kRate ? ActuatorKind::kLength : ActuatorKind::kRate;
    EXPECT_TRUE(ActuatorKindFromName(ActuatorKindName(kind), &back));
    EXPECT_EQ(back, kind);
  }
  for (const Interpolation method : {Interpolation::kLinear, Interpolation::kPchip, Interpolation::kSpline}) {
    Interpolation back = method == Interpolation::kLinear ? Interpolation::kSpline : Interpolation::kLinear;
    EXPECT_TRUE(InterpolationFromName(InterpolationName(method), &back));
    EXPECT_EQ(back, method);
  }
  ActuatorKind kind = ActuatorKind::kLength;
  EXPECT_FALSE(ActuatorKindFromName("Rate", &kind));
  EXPECT_FALSE(ActuatorKindFromName("", &kind));
  EXPECT_EQ(kind, ActuatorKind::kLength);
  Interpolation method = Interpolation::kSpline;
  EXPECT_FALSE(InterpolationFromName("cubic", &method));
  EXPECT_EQ(method, Interpolation::kSpline);
}

}  // namespace
}  // namespace cdpm

namespace cdpm {
namespace {

// The min-vibration weights are optional: absent they stay absent through a write and a read,
// present they round-trip exactly and are checked on load.
TEST(ScheduleDesignRecord, VibrationWeightsRoundTripAndAreValidated) {
  const GainSchedule plain = GainSchedule::FromData(WithRecord());
  EXPECT_FALSE(ParseGainSchedule(GainScheduleToJson(plain), "s").data().design->vibration);
  ScheduleData data = WithRecord();
  ScheduleVibrationWeights w;
  w.rate_weight = 0.3;
  w.offset_weight = 1.0 / 3.0;
  w.impulse_weights[0] = 1.0;
  w.impulse_weights[1] = 0.0;
  w.impulse_weights[2] = 2.5;
  w.start_weight = 0.0;
  data.design->vibration = w;
  const GainSchedule with = GainSchedule::FromData(data);
  const auto read = ParseGainSchedule(GainScheduleToJson(with), "s").data().design->vibration;
  ASSERT_TRUE(read);
  EXPECT_EQ(read->rate_weight, w.rate_weight);
  EXPECT_EQ(read->offset_weight, w.offset_weight);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(read->impulse_weights[i], w.impulse_weights[i]);
  EXPECT_EQ(read->start_weight, w.start_weight);
  data.design->vibration->offset_weight = std::nan("");
  EXPECT_EQ(testing::RejectionMessage([&] { GainSchedule::FromData(data); }),
            "schedule.design.vibration.offset_weight: expected a non-negative number, got nan");
}

// The keys added later (tension_weight, continuity, repair_damping_margin_max): a record without
// them (a file from before) reads back without them and writes the same text; with them they
// round-trip exactly; bad values are one-line errors naming the key.
TEST(ScheduleDesignRecord, LaterVibrationKeysAreOptionalRoundTripAndAreValidated) {
  ScheduleData data = WithRecord();
  ScheduleVibrationWeights w;
  w.rate_weight = 0.3;
  w.offset_weight = 1.0;
  w.impulse_weights[0] = w.impulse_weights[1] = w.impulse_weights[2] = 1.0;
  w.start_weight = 1.0;
  data.design->vibration = w;
  const std::string old_text = GainScheduleToJson(GainSchedule::FromData(data));
  EXPECT_EQ(old_text.find("tension_weight"), std::string::npos);
  EXPECT_EQ(old_text.find("continuity"), std::string::npos);
  const GainSchedule old_read = ParseGainSchedule(old_text, "s");
  const ScheduleVibrationWeights& o = *old_read.data().design->vibration;
  EXPECT_EQ(o.tension_weight, 0.0);
  EXPECT_FALSE(o.continuity);
  EXPECT_FALSE(o.repair_damping_margin_max);
  EXPECT_EQ(GainScheduleToJson(old_read), old_text);

  data.design->vibration->tension_weight = 6e-4;
  data.design->vibration->continuity = 100.0;
  data.design->vibration->repair_damping_margin_max = 1.0 / 3.0;
  const auto read = ParseGainSchedule(GainScheduleToJson(GainSchedule::FromData(data)), "s").data().design->vibration;
  ASSERT_TRUE(read);
  EXPECT_EQ(read->tension_weight, 6e-4);
  EXPECT_EQ(read->continuity, 100.0);
  EXPECT_EQ(read->repair_damping_margin_max, 1.0 / 3.0);

  ScheduleData bad = data;
  bad.design->vibration->tension_weight = -1e-4;
  EXPECT_EQ(testing::RejectionMessage([&] { GainSchedule::FromData(bad); }),
            "schedule.design.vibration.tension_weight: expected a non-negative number, got -1e-04");
  bad = data;
  bad.design->vibration->continuity = INFINITY;
  EXPECT_EQ(testing::RejectionMessage([&] { GainSchedule::FromData(bad); }),
            "schedule.design.vibration.continuity: expected a non-negative number, got inf");
  bad = data;
  bad.design->vibration->repair_damping_margin_max = 1.5;
  EXPECT_EQ(testing::RejectionMessage([&] { GainSchedule::FromData(bad); }),
            "schedule.design.vibration.repair_damping_margin_max: expected a number in [0, 1], got 1.5");
  // Through the file reader as well: the same message from the text.
  std::string text = GainScheduleToJson(GainSchedule::FromData(data));
  const std::string key = "\"continuity\": 100";
  ASSERT_NE(text.find(key), std::string::npos) << text.substr(0, 2000);
  text.replace(text.find(key), key.size(), "\"continuity\": -3");
  EXPECT_EQ(testing::RejectionMessage([&] { ParseGainSchedule(text, "s"); }),
            "s.design.vibration.continuity: expected a non-negative number, got -3");
}

}  // namespace
}  // namespace cdpm

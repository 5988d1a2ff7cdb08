#include "cdpm/runtime/gain_schedule.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>

#include "cdpm/runtime/input_error.h"
#include "runtime/schedule_fixtures.h"

namespace cdpm {
namespace {

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

const std::string kExamples = std::string(CDPM_SOURCE_DIR) + "/examples/schedules/";

template <typename A, typename B>
bool SameBits(const A& a, const B& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
}

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void ExpectBitwiseEqual(const ScheduleData& a, const ScheduleData& b) {
  EXPECT_EQ(CanonicalRobotJson(a.robot), CanonicalRobotJson(b.robot));
  EXPECT_EQ(a.robot.name, b.robot.name);
  EXPECT_EQ(a.actuator, b.actuator);
  EXPECT_TRUE(SameBits(a.winch_lag, b.winch_lag));
  EXPECT_EQ(a.variable, b.variable);
  EXPECT_TRUE(SameBits(a.s_min, b.s_min));
  EXPECT_TRUE(SameBits(a.s_max, b.s_max));
  EXPECT_EQ(a.periodic, b.periodic);
  EXPECT_EQ(a.interpolation, b.interpolation);
  EXPECT_EQ(a.nominal_interpolation, b.nominal_interpolation);
  EXPECT_EQ(a.provenance.goal, b.provenance.goal);
  EXPECT_EQ(a.provenance.solver, b.provenance.solver);
  EXPECT_EQ(a.provenance.tool_version, b.provenance.tool_version);
  EXPECT_EQ(a.provenance.date, b.provenance.date);
  EXPECT_TRUE(SameBits(a.provenance.structural_alpha, b.provenance.structural_alpha));
  EXPECT_TRUE(SameBits(a.provenance.structural_beta, b.provenance.structural_beta));
  EXPECT_EQ(a.provenance.elements_per_cable, b.provenance.elements_per_cable);
  EXPECT_EQ(a.provenance.extras, b.provenance.extras);
  ASSERT_EQ(a.design.has_value(), b.design.has_value());
  if (a.design) {
    const ScheduleDesignRecord &x = *a.design, &y = *b.design;
    EXPECT_EQ(x.trajectory_json, y.trajectory_json);
    EXPECT_EQ(x.ik, y.ik);
    EXPECT_EQ(x.goal, y.goal);
    EXPECT_EQ(x.structure, y.structure);
    EXPECT_EQ(x.samples, y.samples);
    EXPECT_TRUE(SameBits(x.damping_target, y.damping_target));
    EXPECT_TRUE(SameBits(x.decay_min, y.decay_min));
    EXPECT_TRUE(SameBits(x.participation_min, y.participation_min));
    EXPECT_TRUE(SameBits(x.gain_bound, y.gain_bound));
    EXPECT_EQ(x.structural_damping, y.structural_damping);
  }
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (std::size_t k = 0; k < a.samples.size(); ++k) {
    const ScheduleSample &x = a.samples[k], &y = b.samples[k];
    EXPECT_TRUE(SameBits(x.s, y.s)) << k;
    EXPECT_TRUE(SameBits(x.ee_position, y.ee_position)) << k;
    EXPECT_TRUE(SameBits(x.lengths, y.lengths)) << k;
    EXPECT_TRUE(SameBits(x.tensions_ref, y.tensions_ref)) << k;
    EXPECT_TRUE(SameBits(x.K_T, y.K_T)) << k;
    EXPECT_TRUE(SameBits(x.K_L, y.K_L)) << k;
    EXPECT_TRUE(SameBits(x.min_ee_damping, y.min_ee_damping)) << k;
    EXPECT_TRUE(SameBits(x.spectral_abscissa, y.spectral_abscissa)) << k;
  }
}

// Awkward doubles: no short decimal form, extremes, negative zero.
ScheduleData AwkwardSchedule(ActuatorKind actuator) {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  ScheduleData data = testing::MakeSchedule(
      {0.0, 1.0 / 3.0, 0.7, std::nextafter(1.0, 2.0)},
      [&](int r, double) {
        switch (r % 5) {
          case 0: return unit(random) * 1e3;
          case 1: return std::nextafter(unit(random), 2.0) + 1e-300;
          case 2: return 1.0 / 3.0 + unit(random);
          case 3: return 4.9e-324 + 1.0;
          default: return 1e300 * (1 + unit(random));
        }
      },
      Interpolation::kPchip, false, std::nextafter(1.0, 2.0), actuator);
  data.samples[1].K_T(2, 1) = -0.0;
  data.samples[2].K_T(0, 3) = -std::numeric_limits<double>::denorm_min();
  data.samples[3].min_ee_damping = 0.1 + 0.2;
  data.samples[3].spectral_abscissa = -6.02e-4;
  data.winch_lag = actuator == ActuatorKind::kRate ? 1.0 / 7.0 : 0.0;
  data.provenance.structural_beta = 1e-5;
  data.provenance.extras = {{"b", "two words"}, {"a", "quote \" and \\ backslash, üñí"}};
  data.robot.cables[1].axial_stiffness = 1.0e6;  // an override in the embedded robot
  return data;
}

// The example record with awkward doubles.
ScheduleDesignRecord AwkwardRecord() {
  ScheduleDesignRecord r = testing::DesignRecordExample();
  r.structure = "diagonal";
  r.damping_target = 0.1 + 0.2;
  r.decay_min = std::numeric_limits<double>::denorm_min();
  r.participation_min = std::nextafter(1.0, 0.0);
  r.gain_bound = 1.0 / 3.0;
  return r;
}

TEST(GainSchedule, WritesAndReadsBackBitForBit) {
  for (const ActuatorKind actuator : {ActuatorKind::kRate, ActuatorKind::kLength}) {
    for (const bool with_record : {false, true}) {
      ScheduleData data = AwkwardSchedule(actuator);
      if (with_record) data.design = AwkwardRecord();
      const GainSchedule schedule = GainSchedule::FromData(data);
      const std::string text = GainScheduleToJson(schedule);
      const GainSchedule back = ParseGainSchedule(text);
      ExpectBitwiseEqual(schedule.data(), back.data());
      EXPECT_EQ(GainScheduleToJson(back), text);
      EXPECT_EQ(back.fingerprint(), RobotFingerprint(schedule.data().robot));
      EXPECT_EQ(back.fingerprint(), schedule.fingerprint());
      // "design" between "provenance" and "samples", or no such key at all.
      const auto design = text.find("\n  \"design\": {");
      EXPECT_EQ(design != std::string::npos, with_record);
      if (with_record) {
        EXPECT_LT(text.find("\n  \"provenance\": {"), design);
        EXPECT_LT(design, text.find("\n  \"samples\": ["));
      }
    }
  }
}

TEST(GainSchedule, LengthScheduleOmitsTheLeakAndReadsItAsZero) {
  ScheduleData data = AwkwardSchedule(ActuatorKind::kLength);
  for (auto& x : data.samples) x.K_L.resize(0);  // empty means zeros for kLength
  const GainSchedule schedule = GainSchedule::FromData(data);
  EXPECT_EQ(schedule.data().samples[0].K_L, Eigen::VectorXd::Zero(4));
  const std::string text = GainScheduleToJson(schedule);
  EXPECT_EQ(text.find("K_L"), std::string::npos);
  EXPECT_EQ(ParseGainSchedule(text).data().samples[2].K_L, Eigen::VectorXd::Zero(4));
}

TEST(GainSchedule, SavesAtomicallyAndLoads) {
  const GainSchedule schedule = GainSchedule::FromData(AwkwardSchedule(ActuatorKind::kRate));
  const std::string path = std::string(CDPM_BINARY_DIR) + "/gain_schedule_test_saved.json";
  SaveGainSchedule(schedule, path);
  ExpectBitwiseEqual(LoadGainSchedule(path).data(), schedule.data());
}

TEST(GainSchedule, LoadNamesTheFile) {
  try {
    LoadGainSchedule("/nonexistent/schedule.json");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/schedule.json: cannot open the file for reading");
  }
  const std::string path = std::string(CDPM_BINARY_DIR) + "/gain_schedule_test_bad.json";
  std::ofstream(path) << "{\"format\": \"cdpm-robot\"}";
  try {
    LoadGainSchedule(path);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              path + ": schedule.format: expected \"cdpm-gain-schedule\", got \"cdpm-robot\"");
  }
}

TEST(GainSchedule, WhereRootsEveryPath) {
  std::string text = GainScheduleToJson(GainSchedule::FromData(AwkwardSchedule(ActuatorKind::kRate)));
  const std::string from = "\"periodic\": false";
  text.replace(text.find(from), from.size(), "\"periodic\": 1");
  try {
    ParseGainSchedule(text, "plan");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "plan.scheduling.periodic: expected true or false, got 1");
  }
  // Semantic checks (FromData) are re-rooted too.
  nlohmann::json document = nlohmann::json::parse(
      GainScheduleToJson(GainSchedule::FromData(AwkwardSchedule(ActuatorKind::kRate))));
  document["samples"][2]["lengths"][1] = -1.0;
  EXPECT_EQ(testing::RejectionMessage([&] { ParseGainSchedule(document.dump(), "plan"); }),
            "plan.samples[2].lengths[1]: expected a positive number, got -1");
}

// A misspelt key would be ignored and its default used: every object of the file rejects keys it
// does not define, naming the closest one (docs/schedule-format.md, "Unknown keys").
TEST(GainSchedule, UnknownKeysAreRejectedEverywhere) {
  ScheduleData data = AwkwardSchedule(ActuatorKind::kRate);
  data.design = testing::DesignRecordExample();
  const GainSchedule schedule = GainSchedule::FromData(data);
  const nlohmann::json base = nlohmann::json::parse(GainScheduleToJson(schedule));
  struct Case {
    const char* pointer;
    const char* message;
  };
  const std::vector<Case> cases = {
      {"/added_in_version_1_1", "schedule: unknown key \"added_in_version_1_1\" (known keys: format, version, "
                                "robot, robot_fingerprint, actuator, scheduling, sensors, provenance, design, "
                                "samples)"},
      {"/robot/gravty", "schedule.robot: unknown key \"gravty\" (did you mean \"gravity\"?)"},
      {"/robot/cable/rh0", "schedule.robot.cable: unknown key \"rh0\" (did you mean \"rho\"?)"},
      {"/actuator/winch_lg", "schedule.actuator: unknown key \"winch_lg\" (did you mean \"winch_lag\"?)"},
      {"/scheduling/nominal_interpolaton",
       "schedule.scheduling: unknown key \"nominal_interpolaton\" (did you mean \"nominal_interpolation\"?)"},
      {"/provenance/host", "schedule.provenance: unknown key \"host\" (known keys: goal, solver, "
                            "structural_damping, elements_per_cable, tool_version, date, extras)"},
      {"/provenance/structural_damping/betta",
       "schedule.provenance.structural_damping: unknown key \"betta\" (did you mean \"beta\"?)"},
      {"/design/gain_bund", "schedule.design: unknown key \"gain_bund\" (did you mean \"gain_bound\"?)"},
      {"/samples/1/KT", "schedule.samples[1]: unknown key \"KT\" (did you mean \"K_T\"?)"},
      {"/samples/3/condition_number",
       "schedule.samples[3]: unknown key \"condition_number\" (known keys: s, ee_position, ee_orientation, lengths, "
       "tensions_ref, K_T, K_L, K_A, anchor_tensions_ref, K_V, ee_velocity_ref, min_ee_damping, "
       "spectral_abscissa)"},
  };
  for (const Case& c : cases) {
    nlohmann::json document = base;
    document[nlohmann::json::json_pointer(c.pointer)] = 1.0;
    EXPECT_EQ(testing::RejectionMessage([&] { ParseGainSchedule(document.dump()); }), c.message) << c.pointer;
  }
  // Free-form: the keys of provenance.extras.
  nlohmann::json document = base;
  document["provenance"]["extras"]["host"] = "ci";
  EXPECT_EQ(ParseGainSchedule(document.dump()).data().provenance.extras.at("host"), "ci");
  ExpectBitwiseEqual(ParseGainSchedule(base.dump()).data(), schedule.data());
}

TEST(GainSchedule, FromDataNamesTheRuleBroken) {
  struct Case {
    const char* what;
    std::function<void(ScheduleData*)> edit;
    const char* message;
  };
  const std::vector<Case> cases = {
      {"K_T size", [](ScheduleData* d) { d->samples[3].K_T.resize(3, 4); },
       "schedule.samples[3].K_T: expected 4 × 4, got 3 × 4"},
      {"NaN gain", [](ScheduleData* d) { d->samples[1].K_T(2, 1) = std::nan(""); },
       "schedule.samples[1].K_T[2][1]: expected a finite number, got nan"},
      {"negative length", [](ScheduleData* d) { d->samples[2].lengths[1] = -1.0; },
       "schedule.samples[2].lengths[1]: expected a positive number, got -1"},
      {"leak size", [](ScheduleData* d) { d->samples[0].K_L.resize(2); },
       "schedule.samples[0].K_L: expected 4 entries (N), got 2"},
      {"negative leak", [](ScheduleData* d) { d->samples[0].K_L[3] = -0.5; },
       "schedule.samples[0].K_L[3]: expected a non-negative number (the leak), got -0.5"},
      {"length with lag",
       [](ScheduleData* d) {
         d->actuator = ActuatorKind::kLength;
         d->winch_lag = 0.1;
       },
       "schedule.actuator.winch_lag: expected 0 (only the rate actuator has a winch lag), got 0.1"},
      {"length with leak",
       [](ScheduleData* d) {
         d->actuator = ActuatorKind::kLength;
         d->winch_lag = 0;
       },
       "schedule.samples[0].K_L[0]: expected 0 (the length actuator has no leak), got 0.5"},
      {"variable", [](ScheduleData* d) { d->variable = "x"; },
       "schedule.scheduling.variable: expected \"time\" (the only variable of version 1), got \"x\""},
      {"one sample", [](ScheduleData* d) { d->samples.resize(1); },
       "schedule.samples: expected at least 2 samples, got 1"},
      {"robot", [](ScheduleData* d) { d->robot.ee_mass = 0; },
       "schedule.robot.ee_mass: expected a number in [0.001, 1e+05] kg, got 0"},
      {"overflowing slope",
       [](ScheduleData* d) {
         d->samples[1].K_T(0, 0) = 1e308;
         d->samples[2].K_T(0, 0) = -1e308;
       },
       "schedule.samples[2]: values too large to interpolate from s = 2.5 to s = 5 (overflow)"},
      {"range overflow",
       [](ScheduleData* d) {
         d->s_min = -1.7e308;
         d->samples[0].s = -1.7e308;
         d->s_max = 1.7e308;
       },
       "schedule.scheduling.s_max: s_max − s_min overflows (s_min = -1.7e+308, s_max = 1.7e+308)"},
      {"wide interval",
       [](ScheduleData* d) {
         d->s_min = -1.7e308;
         d->samples[0].s = -1.7e308;
       },
       "schedule.samples[1]: values too large to interpolate from s = -1.7e+308 to s = 2.5 (overflow)"},
      {"beta", [](ScheduleData* d) { d->provenance.structural_beta = -1; },
       "schedule.provenance.structural_damping.beta: expected a non-negative number, got -1"},
  };
  for (const Case& c : cases) {
    ScheduleData data = testing::CircleExample(4, ActuatorKind::kRate, Interpolation::kPchip);
    c.edit(&data);
    try {
      GainSchedule::FromData(data);
      ADD_FAILURE() << c.what << ": accepted";
    } catch (const InputError& e) {
      EXPECT_STREQ(e.what(), c.message) << c.what;
    }
  }
}

TEST(GainSchedule, PeriodicClosureRules) {
  // Convention 1: the last sample before s_max; the seam interval wraps to samples[0].
  ScheduleData data = testing::CircleExample(8, ActuatorKind::kRate, Interpolation::kPchip);
  const GainSchedule open = GainSchedule::FromData(data);
  ASSERT_EQ(open.tables().knots.size(), 9u);
  EXPECT_EQ(open.tables().knots.back(), 10.0);
  EXPECT_EQ(open.tables().values.col(8), open.tables().values.col(0));
  EXPECT_EQ(open.tables().slopes.col(8), open.tables().slopes.col(0));

  // Convention 2: a last sample at s_max repeating samples[0] exactly.
  ScheduleData closed = data;
  ScheduleSample repeat = data.samples[0];
  repeat.s = data.s_max;
  repeat.min_ee_damping = 0.25;  // figures may differ: they are not interpolated
  closed.samples.push_back(repeat);
  const GainSchedule closed_schedule = GainSchedule::FromData(closed);
  EXPECT_EQ(closed_schedule.tables().knots, open.tables().knots);
  EXPECT_EQ(closed_schedule.tables().values, open.tables().values);

  // ... and not merely close to it.
  closed.samples.back().lengths[2] = std::nextafter(closed.samples.back().lengths[2], 0.0);
  try {
    GainSchedule::FromData(closed);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "schedule.samples[8]: a periodic schedule's sample at s = s_max repeats samples[0] "
                 "and must equal it (ee_position, lengths, tensions_ref, K_T, K_L)");
  }
  // Past the period.
  closed.samples.back().s = 10.5;
  EXPECT_THROW(GainSchedule::FromData(closed), InputError);
  // Non-periodic schedules must end exactly at s_max.
  data.periodic = false;
  try {
    GainSchedule::FromData(data);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "schedule.samples[7].s: expected s_max = 10 (the last sample ends a non-periodic "
                 "range), got 8.75");
  }
}

// The stored examples are the code's CircleExample (set CDPM_WRITE_EXAMPLES=1 to rewrite them),
// and the writer reproduces the stored text exactly.
TEST(GainSchedule, StoredExamplesLoadAndRoundTrip) {
  const struct {
    const char* file;
    int count;
    ActuatorKind actuator;
    Interpolation interpolation;
  } examples[] = {{"example-rate.json", 64, ActuatorKind::kRate, Interpolation::kPchip},
                  {"example-length.json", 8, ActuatorKind::kLength, Interpolation::kLinear}};
  for (const auto& e : examples) {
    const GainSchedule built =
        GainSchedule::FromData(testing::CircleExample(e.count, e.actuator, e.interpolation));
    const std::string path = kExamples + e.file;
    if (std::getenv("CDPM_WRITE_EXAMPLES") != nullptr) SaveGainSchedule(built, path);
    const std::string text = ReadFile(path);
    const GainSchedule loaded = LoadGainSchedule(path);
    EXPECT_EQ(GainScheduleToJson(loaded), text) << e.file;
    ASSERT_EQ(loaded.num_samples(), e.count);
    for (int k = 0; k < e.count; ++k) {
      const ScheduleSample &a = loaded.data().samples[k], &b = built.data().samples[k];
      EXPECT_NEAR((a.K_T - b.K_T).norm(), 0.0, 1e-15) << k;
      EXPECT_NEAR((a.lengths - b.lengths).norm(), 0.0, 1e-12) << k;
      EXPECT_NEAR((a.tensions_ref - b.tensions_ref).norm(), 0.0, 1e-10) << k;
    }
  }
}


// Found by hand while hardening: the loader used to dump() the embedded robot and every value it
// described in a message, recursively, so 100 000 nested brackets overflowed the stack.
TEST(GainSchedule, DeeplyNestedValuesDoNotExhaustTheStack) {
  const std::string deep = std::string(1000000, '[') + std::string(1000000, ']');
  const std::string base = GainScheduleToJson(GainSchedule::FromData(AwkwardSchedule(ActuatorKind::kRate)));
  const auto with = [&](const std::string& from, const std::string& to) {
    std::string text = base;
    text.replace(text.find(from), from.size(), to);
    return text;
  };
  const std::string cut = std::string(40, '[') + "...";
  const auto message = [](const std::string& text) {
    try {
      ParseGainSchedule(text);
      return std::string("accepted");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
  };
  EXPECT_EQ(message(deep), "schedule: expected an object, got an array " + cut);
  std::string deep_goal = base;
  const std::size_t goal = deep_goal.find("\"goal\": \"") + 8;
  deep_goal.replace(goal, deep_goal.find('"', goal + 1) + 1 - goal, deep);
  EXPECT_EQ(message(deep_goal), "schedule.provenance.goal: expected a string, got an array " + cut);
  // An unknown key of the embedded robot, however deep its value, is named without describing it.
  EXPECT_EQ(message(with("\"robot\": {", "\"robot\": {\"deep\": " + deep + ",")).substr(0, 38),
            "schedule.robot: unknown key \"deep\" (kn");
}

// nominal_interpolation is optional in a file: absent, it is the gains' method (files written before
// the field existed read unchanged); present, it round-trips.
TEST(GainSchedule, NominalInterpolationDefaultsToTheGainsMethod) {
  ScheduleData data = AwkwardSchedule(ActuatorKind::kRate);
  data.interpolation = Interpolation::kLinear;
  data.nominal_interpolation = Interpolation::kSpline;
  const GainSchedule schedule = GainSchedule::FromData(data);
  EXPECT_EQ(ParseGainSchedule(GainScheduleToJson(schedule)).nominal_interpolation(), Interpolation::kSpline);
  nlohmann::json document = nlohmann::json::parse(GainScheduleToJson(schedule));
  document["scheduling"].erase("nominal_interpolation");
  EXPECT_EQ(ParseGainSchedule(document.dump()).nominal_interpolation(), Interpolation::kLinear);
  document["scheduling"]["nominal_interpolation"] = "akima";
  try {
    ParseGainSchedule(document.dump());
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "schedule.scheduling.nominal_interpolation: expected one of \"linear\" | "
                           "\"pchip\" | \"spline\", got \"akima\"");
  }
}

}  // namespace
}  // namespace cdpm

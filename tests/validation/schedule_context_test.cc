// ReadScheduleContext: the design context from the schedule's design record, else from the legacy
// provenance extras, else assumed with a note that says so ("not recorded").
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cdpm/design/fe_model.h"
#include "cdpm/design/inverse_kinematics.h"
#include "cdpm/design/schedule_validation.h"
#include "cdpm/design/trajectory.h"
#include "cdpm/runtime/input_error.h"

namespace cdpm {
namespace {

// 4 samples of the paper circle, periodic over its period, nominal lengths from `ik` on `robot`;
// recorded min ζ 0.3, 0.4, 0.5, 0.6. No provenance extras, no design record.
ScheduleData CircleSchedule(IkMethod ik, const RobotDescription& robot = PaperRobot()) {
  const FeModel model(robot);
  const Trajectory circle = PaperCircle();
  ScheduleData data;
  data.robot = robot;
  data.s_min = 0.0;
  data.s_max = circle.duration();
  data.periodic = true;
  const int n = robot.num_cables();
  for (int k = 0; k < 4; ++k) {
    const TrajectoryPoint p = circle.Evaluate(circle.duration() * k / 4);
    const Equilibrium eq = SolveInverseKinematics(model, p.position, p.acceleration, ik);
    ScheduleSample sample;
    sample.s = circle.duration() * k / 4;
    sample.ee_position = p.position;
    sample.lengths = eq.L;
    sample.tensions_ref = eq.tension_ee_end;
    sample.K_T = -1e-4 * Eigen::MatrixXd::Identity(n, n);
    sample.K_L = Eigen::VectorXd::Constant(n, 0.1);
    sample.min_ee_damping = 0.3 + 0.1 * k;
    sample.spectral_abscissa = -1.0;
    data.samples.push_back(sample);
  }
  return data;
}

// The paper circle's file object under another name, so that a test sees where it was read from.
std::string RenamedCircleJson(const std::string& name) {
  nlohmann::json j = nlohmann::json::parse(PaperCircle().ToJson());
  j["name"] = name;
  return j.dump();
}

ScheduleDesignRecord Record() {
  ScheduleDesignRecord r;
  r.trajectory_json = RenamedCircleJson("from-the-record");
  r.ik = "massless";
  r.goal = "max-damping";
  r.structure = "full";
  r.samples = 4;
  r.damping_target = 0.65;
  r.decay_min = 0.4;
  r.participation_min = 0.25;
  r.gain_bound = 100;
  r.structural_damping = "assumed";
  return r;
}

// The design of Record(), read from wherever it was recorded.
void ExpectRecordedDesign(const ScheduleContext& c, const std::string& trajectory_name) {
  EXPECT_EQ(c.trajectory.name(), trajectory_name);
  EXPECT_EQ(c.ik, IkMethod::kMassless);
  EXPECT_EQ(c.targets.min_ee_damping, 0.65);
  EXPECT_EQ(c.targets.min_ee_decay, 0.4);
  EXPECT_EQ(c.targets.participation_min, 0.25);
}

bool AnyNoteHas(const ScheduleContext& c, const std::string& text) {
  for (const auto& note : c.notes) {
    if (note.find(text) != std::string::npos) return true;
  }
  return false;
}

// The message of the InputError that loading and reading `data` throws ("" when none is thrown).
std::string InputErrorOf(const ScheduleData& data) {
  try {
    ReadScheduleContext(GainSchedule::FromData(data));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string Notes(const ScheduleContext& c) {
  std::string all;
  for (const auto& note : c.notes) all += note + "\n";
  return all;
}

TEST(ReadScheduleContext, EverythingFromTheDesignRecord) {
  ScheduleData data = CircleSchedule(IkMethod::kSag);  // sag lengths: the record's IK is not guessed
  data.provenance.structural_beta = 1e-5;
  data.design = Record();
  // Legacy keys that disagree with the record: the record wins.
  data.provenance.extras["ik"] = "sag";
  data.provenance.extras["damping_target"] = "0.1";
  data.provenance.extras["trajectory_json"] = RenamedCircleJson("from-the-extras");
  const ScheduleContext c = ReadScheduleContext(GainSchedule::FromData(data));
  ExpectRecordedDesign(c, "from-the-record");
  EXPECT_EQ(c.targets.damping_source, "design.damping_target");
  EXPECT_EQ(c.targets.decay_source, "design.decay_min");
  EXPECT_EQ(c.structural_alpha, 0.0);
  EXPECT_EQ(c.structural_beta, 1e-5);
  EXPECT_TRUE(AnyNoteHas(c, "design.structural_damping: assumed")) << Notes(c);
  EXPECT_FALSE(AnyNoteHas(c, "not recorded")) << Notes(c);
  EXPECT_FALSE(AnyNoteHas(c, "provenance.")) << Notes(c);
}

TEST(ReadScheduleContext, MalformedRecordNamesTheField) {
  ScheduleData data = CircleSchedule(IkMethod::kSag);
  data.design = Record();
  data.design->ik = "straight";
  const std::string ik_error = InputErrorOf(data);
  EXPECT_NE(ik_error.find("schedule.design.ik"), std::string::npos) << ik_error;
  data.design = Record();
  data.design->trajectory_json = "{\"format\": \"cdpm-trajectory\"}";
  const std::string trajectory_error = InputErrorOf(data);
  EXPECT_NE(trajectory_error.find("schedule.design.trajectory"), std::string::npos) << trajectory_error;
}

TEST(ReadScheduleContext, WithoutARecordTheLegacyExtras) {
  ScheduleData data = CircleSchedule(IkMethod::kSag);
  data.provenance.structural_beta = 2e-5;
  auto& extras = data.provenance.extras;
  extras = {{"trajectory_json", RenamedCircleJson("from-the-extras")}, {"ik", "massless"},
            {"participation_min", "0.25"}, {"damping_target", "0.65"}, {"decay_min", "0.4"}};
  const ScheduleContext c = ReadScheduleContext(GainSchedule::FromData(data));
  ExpectRecordedDesign(c, "from-the-extras");
  EXPECT_EQ(c.targets.damping_source, "provenance.damping_target");
  EXPECT_EQ(c.structural_beta, 2e-5);
  EXPECT_FALSE(AnyNoteHas(c, "not recorded")) << Notes(c);

  extras["decay_min"] = "fast";
  const std::string decay_error = InputErrorOf(data);
  EXPECT_NE(decay_error.find("provenance.decay_min"), std::string::npos) << decay_error;
}

TEST(ReadScheduleContext, KeysNothingWroteAreIgnored) {
  ScheduleData data = CircleSchedule(IkMethod::kSag);
  data.provenance.extras = {{"trajectory", RenamedCircleJson("from-an-alias")}, {"ik_method", "massless"},
                            {"zeta_target", "0.9"}, {"min_ee_damping_target", "0.9"},
                            {"sigma_min", "2"}, {"min_ee_decay_target", "2"}};
  const ScheduleContext c = ReadScheduleContext(GainSchedule::FromData(data));
  EXPECT_EQ(c.trajectory.name(), PaperCircle().name());
  EXPECT_EQ(c.ik, IkMethod::kSag);  // guessed from the lengths, not the alias
  EXPECT_EQ(c.targets.min_ee_damping, 0.3);
  EXPECT_EQ(c.targets.min_ee_decay, 0.0);
}

TEST(ReadScheduleContext, NothingRecordedSaysWhatItAssumes) {
  // The paper robot's 10 s periodic schedule: the paper circle; the IK that reproduces the
  // lengths (massless here); the least recorded ζ; no decay target; π_min 0.2.
  const ScheduleContext c = ReadScheduleContext(GainSchedule::FromData(CircleSchedule(IkMethod::kMassless)));
  EXPECT_EQ(c.trajectory.name(), PaperCircle().name());
  EXPECT_TRUE(AnyNoteHas(c, "trajectory: not recorded; assuming the paper circle")) << Notes(c);
  EXPECT_EQ(c.ik, IkMethod::kMassless);
  EXPECT_TRUE(AnyNoteHas(c, "IK: not recorded; assuming massless")) << Notes(c);
  EXPECT_EQ(c.targets.min_ee_damping, 0.3);
  EXPECT_TRUE(AnyNoteHas(c, "damping target: not recorded; assuming the least recorded min_ee_damping of the samples, 0.3"))
      << Notes(c);
  EXPECT_EQ(c.targets.min_ee_decay, 0.0);
  EXPECT_TRUE(AnyNoteHas(c, "decay target: not recorded; assuming none")) << Notes(c);
  EXPECT_EQ(c.targets.participation_min, 0.2);
  EXPECT_TRUE(AnyNoteHas(c, "participation_min: not recorded; assuming 0.2")) << Notes(c);

  // Another robot (it states its own damping): a spline through the samples, the robot's damping.
  RobotDescription robot = PaperRobot();
  robot.name = "damped";
  robot.rayleigh_alpha = 0.01;
  robot.rayleigh_beta = 3e-5;
  const ScheduleData data = CircleSchedule(IkMethod::kSag, robot);
  const ScheduleContext d = ReadScheduleContext(GainSchedule::FromData(data));
  EXPECT_EQ(d.trajectory.name(), "samples-spline");
  EXPECT_TRUE(AnyNoteHas(d, "trajectory: not recorded; assuming a C2 spline (periodic ends) through the 4 samples"))
      << Notes(d);
  for (const auto& sample : data.samples) {
    EXPECT_LT((d.trajectory.Evaluate(sample.s).position - sample.ee_position).norm(), 1e-12) << sample.s;
  }
  EXPECT_EQ(d.ik, IkMethod::kSag);
  EXPECT_EQ(d.structural_alpha, 0.01);
  EXPECT_EQ(d.structural_beta, 3e-5);
  EXPECT_TRUE(AnyNoteHas(d, "assuming the robot's own Rayleigh coefficients")) << Notes(d);
}

}  // namespace
}  // namespace cdpm

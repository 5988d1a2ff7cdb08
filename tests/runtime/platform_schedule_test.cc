// A rigid platform's time schedule (docs/schedule-format.md, "Rigid platforms"): it embeds the
// version-2 robot and has ee_orientation at every sample; it round-trips bit for bit and is
// evaluated like any schedule; the readers refuse, in one line each, a platform schedule without
// its orientations, a point-mass schedule with one, and a 3-column K_V on a platform (its
// ee-velocity gains act on the 6-dof twist, platform_velocity_schedule_test).
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "cdpm/runtime/gain_schedule.h"
#include "cdpm/runtime/input_error.h"
#include "cdpm/runtime/robot_description.h"
#include "cdpm/runtime/schedule_interpolator.h"

namespace cdpm {
namespace {

const std::string kPlatformRobot = std::string(CDPM_SOURCE_DIR) + "/tests/cli/hostile/robots/platform-six.json";

ScheduleData PlatformSchedule() {
  ScheduleData data;
  data.robot = LoadRobotFile(kPlatformRobot);
  data.s_min = 0.0;
  data.s_max = 2.0;
  data.interpolation = Interpolation::kPchip;
  data.nominal_interpolation = Interpolation::kSpline;
  const int n = data.robot.num_cables();
  for (int k = 0; k < 3; ++k) {
    ScheduleSample x;
    x.s = k;
    x.ee_position = Eigen::Vector3d(0.1 * k, 0.0, 3.0);
    x.ee_orientation = Eigen::Vector3d(0.0, 0.0, 0.05 * k);
    x.lengths = Eigen::VectorXd::Constant(n, 9.0 + 0.1 * k);
    x.tensions_ref = Eigen::VectorXd::Constant(n, 100.0);
    x.K_T = -1e-3 * Eigen::MatrixXd::Identity(n, n) * (1.0 + 0.1 * k);
    x.K_L = Eigen::VectorXd::Constant(n, 1.0);
    x.min_ee_damping = 0.6;
    x.spectral_abscissa = -0.1;
    data.samples.push_back(x);
  }
  return data;
}

std::string Message(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "accepted";
}

TEST(PlatformSchedule, RoundTripsAndEvaluatesLikeAnySchedule) {
  const GainSchedule schedule = GainSchedule::FromData(PlatformSchedule());
  const std::string text = GainScheduleToJson(schedule);
  EXPECT_NE(text.find("\"ee_orientation\""), std::string::npos);
  const GainSchedule back = ParseGainSchedule(text);
  ASSERT_TRUE(back.data().robot.platform.has_value());
  EXPECT_EQ(back.fingerprint(), schedule.fingerprint());
  for (int k = 0; k < 3; ++k) {
    EXPECT_TRUE(back.data().samples[k].ee_orientation == schedule.data().samples[k].ee_orientation) << k;
  }
  EXPECT_EQ(GainScheduleToJson(back), text);
  ScheduleWorkspace workspace(back);
  ScheduleEvaluation evaluation(back);
  Evaluate(back, 1.0, &workspace, &evaluation);
  EXPECT_TRUE(evaluation.K_T == schedule.data().samples[1].K_T);
}

TEST(PlatformSchedule, ReadersRefuseWhatTheyCannotEvaluateInOneLine) {
  const std::string text = GainScheduleToJson(GainSchedule::FromData(PlatformSchedule()));
  // A platform schedule without the orientation of sample 1.
  nlohmann::json without = nlohmann::json::parse(text);
  without["samples"][1].erase("ee_orientation");
  EXPECT_EQ(Message([&] { ParseGainSchedule(without.dump()); }),
            "schedule.samples[1].ee_orientation: expected 3 entries (the rotation vector of the platform's "
            "nominal orientation, required for a rigid platform), got 0");
  // A rotation vector longer than pi.
  nlohmann::json far = nlohmann::json::parse(text);
  far["samples"][2]["ee_orientation"] = {0.0, 0.0, 3.5};
  EXPECT_EQ(Message([&] { ParseGainSchedule(far.dump()); }),
            "schedule.samples[2].ee_orientation: expected a rotation vector of norm <= pi, got norm 3.5");
  // The ee-velocity set on a platform with a point mass's 3-column K_V: the twist needs 6.
  nlohmann::json velocity = nlohmann::json::parse(text);
  velocity["sensors"] = {"ee-tension", "ee-velocity"};
  for (auto& sample : velocity["samples"]) {
    sample["K_V"] = nlohmann::json::array();
    for (int i = 0; i < 6; ++i) sample["K_V"].push_back({0.0, 0.0, 0.0});
    sample["ee_velocity_ref"] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  }
  const std::string v = Message([&] { ParseGainSchedule(velocity.dump()); });
  EXPECT_EQ(v.rfind("schedule.samples[0].K_V[0]", 0), 0u) << v;
  // A point-mass schedule (the stored paper case) with an orientation.
  std::ifstream in(std::string(CDPM_SOURCE_DIR) + "/schedules/paper-circle.json");
  std::stringstream paper_text;
  paper_text << in.rdbuf();
  nlohmann::json paper = nlohmann::json::parse(paper_text.str());
  paper["samples"][0]["ee_orientation"] = {0.0, 0.0, 0.0};
  EXPECT_EQ(Message([&] { ParseGainSchedule(paper.dump()); }),
            "schedule.samples[0].ee_orientation: present, but the robot has a point-mass EE (version 1): only a "
            "rigid platform's schedule has an orientation");
  for (const std::string& m : {Message([&] { ParseGainSchedule(without.dump()); }), v}) {
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace cdpm

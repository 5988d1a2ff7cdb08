// The stored schedule of the rigid-platform example (schedules/cogiro.json; `make schedules`;
// fast-cabin's, whose targets are capped, has its own: fast_cabin_schedule_test.cc): designed again with the Makefile's options it comes
// out the same bit for bit (the stored file is what the code makes), and it passes every check of
// the validation with its default duration, the tour and 20 s at rest (fingerprint; at every sample and the design's
// points between samples a fresh platform sag IK and linearisation, the runtime's interpolated
// gains and nominal lengths: strict stability, the damping and decay targets, the recorded
// figures; the platform's simulation with and without the schedule). The robustness variants are
// not run here (about a minute of CPU: validate runs them; their damping misses its floors on
// cogiro, README "Beyond the seed"); platform_variant_equilibrium_test.cc solves their equilibria
// at the points where the solver used to fail.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <ostream>
#include <string>
#include <vector>

#include "cdpm/design/schedule_synthesis.h"
#include "cdpm/design/schedule_validation.h"
#include "cdpm/runtime/gain_schedule.h"
#include "cdpm/runtime/robot_description.h"

namespace cdpm {
namespace {

// One line of the Makefile's `schedules` target: robot and schedule file names, trajectory,
// --samples, --damping-target and --goal (pinned there).
struct PlatformExample {
  const char* robot;
  const char* trajectory;
  int samples;
  double damping_target;
  SynthesisGoal goal;
};

const PlatformExample kPlatformExamples[] = {
    // cogiro-tour starts and stops at rest with zero acceleration ("rest" ends): with the clamped
    // ends it had, the schedule's natural-end spline of L(s) missed the IK by 29.4 mm at s = 0.42 s
    // and the scheduled run followed those lengths (docs/trajectory-format.md, "Rest ends").
    {"cogiro", "cogiro-tour", 31, 0.5, SynthesisGoal::kMaxDamping}};
// fast-cabin is not here: its ζ is capped at the winches' reach, far below 0.5, and two residual
// checks fail (fast_cabin_schedule_test.cc names them; README "Beyond the seed").

void PrintTo(const PlatformExample& e, std::ostream* os) { *os << e.robot; }

std::string Source(const std::string& relative) { return std::string(CDPM_SOURCE_DIR) + "/" + relative; }
std::string StoredPath(const PlatformExample& e) { return Source(std::string("schedules/") + e.robot + ".json"); }

class StoredPlatformSchedule : public ::testing::TestWithParam<PlatformExample> {};

TEST_P(StoredPlatformSchedule, IsWhatTheCodeMakes) {
  const PlatformExample& e = GetParam();
  const GainSchedule stored = LoadGainSchedule(StoredPath(e));
  DesignOptions options;
  options.samples = e.samples;
  options.threads = 2;
  options.synthesis.damping_target = e.damping_target;
  options.synthesis.goal = e.goal;
  options.derive_participation_min = options.derive_decay_min = true;  // as the command does
  options.date = stored.data().provenance.date;
  const ScheduleDesign design =
      DesignSchedule(LoadRobotFile(Source(std::string("examples/robots/") + e.robot + ".json")),
                     LoadTrajectoryFile(Source(std::string("examples/trajectories/") + e.trajectory + ".json")),
                     options);
  ASSERT_TRUE(design.ok()) << design.failures.front();
  EXPECT_EQ(GainScheduleToJson(GainSchedule::FromData(design.schedule)), GainScheduleToJson(stored))
      << "regenerate with `make schedules`";
}

TEST_P(StoredPlatformSchedule, PassesEveryCheckOfValidate) {
  const std::string path = StoredPath(GetParam());
  const std::string text = ReadScheduleFile(path);
  const RobotDescription robot = LoadRobotFile(Source(std::string("examples/robots/") + GetParam().robot + ".json"));
  const ValidationCheck fingerprint = CheckScheduleFingerprint(text, &robot);
  EXPECT_TRUE(fingerprint.passed) << fingerprint.detail;
  const GainSchedule schedule = ParseGainSchedule(text, path);
  ASSERT_TRUE(schedule.data().robot.platform.has_value());
  ValidationOptions options;
  options.robustness = false;
  options.simulate = true;  // the platform's Newton–Euler simulation, with and without the schedule
  options.threads = 2;
  // validate's default duration: the tour ends at rest, so the run is the tour and 20 s at rest
  // after it, and the residual checks compare the second half (the settling after the motion).
  // Over the tour alone (before the default changed) that half was still moving and both runs'
  // errors were tens of micrometres (no control 0.016 / 0.011 / 0.017 mm RMS, with the schedule
  // 0.017 / 0.035 / 0.058 mm: the interpolated lengths' 0.05 mm and the quasi-static tension
  // reference, not vibration), so those three checks failed there.
  EXPECT_EQ(options.simulation_duration, 0.0);
  const ValidationReport report = ValidateSchedule(schedule, options);
  for (const ValidationCheck& c : report.checks) {
    EXPECT_TRUE(c.passed) << c.name << ": " << c.value << " " << c.unit << " (limit " << c.limit << ") " << c.detail;
    std::printf("%s: %s = %.4g %s (limit %.4g)\n", GetParam().robot, c.name.c_str(), c.value, c.unit.c_str(), c.limit);
  }
  std::vector<std::string> names;
  for (const ValidationCheck& c : report.checks) names.push_back(c.name);
  for (const char* name : {"closed_loop.min_ee_damping", "simulation.completed", "simulation.slack_events",
                           "simulation.residual_vibration_rms_z"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), name), names.end()) << name;
  }
  EXPECT_NEAR(report.scheduled.time_reached, 2 * (schedule.data().s_max - schedule.data().s_min), 1e-9);
  for (const std::string& note : report.context.notes) std::printf("%s: note: %s\n", GetParam().robot, note.c_str());
  double least = 1.0;
  for (const ScheduleSample& sample : schedule.data().samples) least = std::min(least, sample.min_ee_damping);
  // Issue 14 §7: every sample's platform modes zeta >= 0.5.
  EXPECT_GE(least, 0.5) << "issue 14 §7: every sample's platform modes zeta >= 0.5";
  EXPECT_GE(GetParam().damping_target, 0.5) << "the validation's damping check holds the target between samples";
}

INSTANTIATE_TEST_SUITE_P(Robots, StoredPlatformSchedule, ::testing::ValuesIn(kPlatformExamples),
                         [](const ::testing::TestParamInfo<PlatformExample>& info) {
                           std::string name = info.param.robot;
                           for (char& c : name) c = c == '-' ? '_' : c;
                           return name;
                         });

}  // namespace
}  // namespace cdpm

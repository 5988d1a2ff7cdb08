// The stored schedules of the two rigid-platform examples (schedules/cogiro.json,
// schedules/fast-cabin.json; `make schedules`): designed again with the Makefile's options they
// come out the same bit for bit (the stored files are what the code makes), and the validation's
// linear checks pass on the stored file (fingerprint; at every sample and the design's points
// between samples a fresh platform sag IK and linearisation, the runtime's interpolated gains and
// nominal lengths: strict stability, the damping and decay targets, the recorded figures; the
// robustness variants and the simulation are not run here: docs/validate-command.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <ostream>
#include <string>

#include "cdpm/design/schedule_synthesis.h"
#include "cdpm/design/schedule_validation.h"
#include "cdpm/runtime/gain_schedule.h"
#include "cdpm/runtime/robot_description.h"

namespace cdpm {
namespace {

struct Example {
  const char* robot;       // examples/robots/<robot>.json, schedules/<robot>.json
  const char* trajectory;  // examples/trajectories/<trajectory>.json
  int samples;             // as in the Makefile's `schedules` target
  double damping_target;   // --damping-target there (issue 14 §7: platform modes zeta >= 0.5)
};

const Example kExamples[] = {{"cogiro", "cogiro-tour", 20, 0.5}, {"fast-cabin", "fast-cap-scan", 12, 0.5}};

void PrintTo(const Example& e, std::ostream* os) { *os << e.robot; }

std::string Source(const std::string& relative) { return std::string(CDPM_SOURCE_DIR) + "/" + relative; }
std::string StoredPath(const Example& e) { return Source(std::string("schedules/") + e.robot + ".json"); }

class StoredPlatformSchedule : public ::testing::TestWithParam<Example> {};

TEST_P(StoredPlatformSchedule, IsWhatTheCodeMakes) {
  const Example& e = GetParam();
  const GainSchedule stored = LoadGainSchedule(StoredPath(e));
  DesignOptions options;
  options.samples = e.samples;
  options.threads = 2;
  options.synthesis.damping_target = e.damping_target;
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

TEST_P(StoredPlatformSchedule, PassesTheLinearChecksOfValidate) {
  const std::string path = StoredPath(GetParam());
  const std::string text = ReadScheduleFile(path);
  const RobotDescription robot = LoadRobotFile(Source(std::string("examples/robots/") + GetParam().robot + ".json"));
  const ValidationCheck fingerprint = CheckScheduleFingerprint(text, &robot);
  EXPECT_TRUE(fingerprint.passed) << fingerprint.detail;
  const GainSchedule schedule = ParseGainSchedule(text, path);
  ASSERT_TRUE(schedule.data().robot.platform.has_value());
  ValidationOptions options;
  options.robustness = false;
  options.simulate = true;  // skipped for a platform, with the note
  options.threads = 2;
  const ValidationReport report = ValidateSchedule(schedule, options);
  for (const ValidationCheck& c : report.checks) EXPECT_TRUE(c.passed) << c.name << ": " << c.value << " " << c.detail;
  EXPECT_GE(report.checks.size(), 7u);
  const auto& notes = report.context.notes;
  EXPECT_NE(std::find(notes.begin(), notes.end(), std::string(kPlatformSimulationSkipped)), notes.end());
  double least = 1.0;
  for (const ScheduleSample& sample : schedule.data().samples) least = std::min(least, sample.min_ee_damping);
  EXPECT_GE(least, 0.5) << "issue 14 §7: every sample's platform modes zeta >= 0.5";
}

INSTANTIATE_TEST_SUITE_P(Robots, StoredPlatformSchedule, ::testing::ValuesIn(kExamples),
                         [](const ::testing::TestParamInfo<Example>& info) {
                           std::string name = info.param.robot;
                           for (char& c : name) c = c == '-' ? '_' : c;
                           return name;
                         });

}  // namespace
}  // namespace cdpm

// The EE-mode threshold and decay floor derived from the robot (design_targets.h,
// docs/synthesis.md "Targets that scale with the robot"): the paper case keeps its constants, a
// slow or weakly participating robot lowers them, a sample without EE modes is refused naming it.
#include "cdpm/design/design_targets.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "cdpm/design/fe_model.h"
#include "cdpm/design/nominal_point.h"
#include "cdpm/design/schedule_synthesis.h"
#include "cdpm/runtime/input_error.h"

namespace cdpm {
namespace {

// Modes with the given frequencies [Hz] and EE participations (shapes are not used by the rules).
Modes MakeModes(const std::vector<double>& hz, const std::vector<double>& pi) {
  Modes m;
  m.frequencies_hz = Eigen::Map<const Eigen::VectorXd>(hz.data(), hz.size());
  m.ee_participation = Eigen::Map<const Eigen::VectorXd>(pi.data(), pi.size());
  return m;
}

std::string ErrorOf(const std::vector<Modes>& modes, const std::vector<double>& times) {
  try {
    DeriveTargets(modes, times);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

// The rule on the paper case's open-loop modes along its circle gives exactly the constants the
// stored schedule was designed with (π_min 0.2, σ_min 0.5 1/s): its EE modes (4.7–9.5 Hz,
// π ≈ 0.85–0.94, docs/synthesis.md) are far from both caps.
TEST(DesignTargets, PaperCaseKeepsItsConstants) {
  const FeModel model(PaperRobot());
  const Trajectory circle = PaperCircle();
  const std::vector<double> times = SampleTimes(circle, 8);
  std::vector<Modes> modes;
  for (double t : times) {
    const TrajectoryPoint p = circle.Evaluate(t);
    modes.push_back(ComputeModes(
        ComputeNominalPoint(model, p.position, p.acceleration, IkMethod::kSag, {}, "paper").linear));
  }
  const DerivedTargets d = DeriveTargets(modes, times);
  EXPECT_EQ(d.participation_min, 0.2);
  EXPECT_EQ(d.decay_min, 0.5);
  EXPECT_NE(d.participation_reason.find("(the default)"), std::string::npos) << d.participation_reason;
  EXPECT_NE(d.decay_reason.find("(the default)"), std::string::npos) << d.decay_reason;
}

TEST(DesignTargets, SlowAndWeaklyParticipatingModesLowerTheTargets) {
  // Sample 1's most EE-like mode has π = 0.3: π_min = 0.15. EE modes then: 0.05 Hz (π 0.16 at
  // sample 0) is the slowest: σ_min = 0.1 · 2π · 0.05 = 0.0314 1/s. The 0.01 Hz mode (π 0.1)
  // is not an EE mode and does not count.
  const std::vector<Modes> modes = {MakeModes({0.01, 0.05, 2.0}, {0.1, 0.16, 0.9}),
                                    MakeModes({0.02, 0.3, 3.0}, {0.05, 0.3, 0.2})};
  const DerivedTargets d = DeriveTargets(modes, {0.0, 2.5});
  EXPECT_DOUBLE_EQ(d.participation_min, 0.15);
  EXPECT_DOUBLE_EQ(d.decay_min, 0.1 * 2 * M_PI * 0.05);
  EXPECT_NE(d.participation_reason.find("sample 1 (t = 2.5 s)"), std::string::npos) << d.participation_reason;
  EXPECT_NE(d.decay_reason.find("sample 0 (t = 0 s)"), std::string::npos) << d.decay_reason;
  EXPECT_NE(d.decay_reason.find("(lowered)"), std::string::npos) << d.decay_reason;
  // A given π_min replaces the first rule; the floor follows its EE set (now the 0.01 Hz mode).
  const DerivedTargets given = DeriveTargets(modes, {0.0, 2.5}, 0.1);
  EXPECT_EQ(given.participation_min, 0.1);
  EXPECT_DOUBLE_EQ(given.decay_min, 0.1 * 2 * M_PI * 0.01);
}

TEST(DesignTargets, ASampleWithoutEeModesIsRefusedNamingIt) {
  const std::vector<Modes> modes = {MakeModes({1.0, 2.0}, {0.5, 0.4}), MakeModes({1.0, 2.0}, {0.0, 0.0})};
  const std::string e = ErrorOf(modes, {0.0, 2.5});
  EXPECT_NE(e.find("sample 1"), std::string::npos) << e;
  EXPECT_NE(e.find("no open-loop mode moves the EE"), std::string::npos) << e;
}

// A design whose closed loop has no EE mode at a sample (π_min = 1: no mode is all EE) fails
// there, naming the sample, instead of reading ζ = 1, σ = inf as a pass.
TEST(DesignTargets, DesignWithoutEeModesFailsNamingTheSample) {
  DesignOptions options;
  options.samples = 2;
  options.synthesis.tie_tolerance = 0.0;
  options.synthesis.max_iterations = 20;
  options.derive_decay_min = true;  // derive σ_min for the given π_min
  options.synthesis.participation_min = 1.0;
  options.date = "2026-01-01T00:00:00Z";
  const Trajectory line = Trajectory::Line({0, 0, 0}, {0.5, 0, 0}, 2.0);
  // The decay-floor rule needs EE modes too: derived, it refuses the design before any synthesis.
  try {
    DesignSchedule(PaperRobot(), line, options);
    ADD_FAILURE() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no sample has EE modes"), std::string::npos) << e.what();
  }
  options.derive_decay_min = false;  // σ_min as set: the design runs and fails at every sample
  const ScheduleDesign design = DesignSchedule(PaperRobot(), line, options);
  ASSERT_FALSE(design.ok());
  ASSERT_GE(design.failures.size(), 2u);
  EXPECT_NE(design.failures[0].find("sample 0 (t = 0 s): no EE mode"), std::string::npos)
      << design.failures[0];
  EXPECT_NE(design.failures[1].find("sample 1 (t = 2 s): no EE mode"), std::string::npos)
      << design.failures[1];
  for (const SampleDesign& s : design.samples) EXPECT_EQ(s.figures.num_ee_modes, 0);
}

}  // namespace
}  // namespace cdpm

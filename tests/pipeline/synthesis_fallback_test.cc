// The synthesis never returns a point less stable than the points it was given (gain_synthesis.h):
// on the long-span robot's sample 5 (t = 40·5/11 s of long-span-line, 12 samples) the derived
// decay floor 0.1166 1/s is out of the winches' reach for the 0.19 Hz cable-swing mode, and SLSQP
// stopped at gains on their bound with the closed loop unstable (spectral abscissa +0.044 1/s,
// the previous main). The result is now the more stable of the optimiser's point, its start and
// zero feedback, checked here by an independent closed-loop analysis of the returned gains.
#include <gtest/gtest.h>

#include <string>

#include "cdpm/design/closed_loop.h"
#include "cdpm/design/fe_model.h"
#include "cdpm/design/gain_synthesis.h"
#include "cdpm/design/nominal_point.h"
#include "cdpm/design/schedule_synthesis.h"
#include "cdpm/runtime/robot_description.h"
#include "cdpm/design/trajectory.h"

namespace cdpm {
namespace {

std::string Source(const std::string& relative) { return std::string(CDPM_SOURCE_DIR) + "/" + relative; }

TEST(SynthesisFallback, InfeasibleFloorKeepsAStableStartOnLongSpan) {
  const RobotDescription robot = LoadRobotFile(Source("examples/robots/long-span.json"));
  const Trajectory path = LoadTrajectoryFile(Source("examples/trajectories/long-span-line.json"));
  const FeModel model(robot);
  const TrajectoryPoint p = path.Evaluate(40.0 * 5.0 / 11.0);
  const NominalPoint at = ComputeNominalPoint(model, p.position, p.acceleration, IkMethod::kSag,
                                              StructuralDamping{0.0, kAssumedStructuralBeta}, "s5");
  DesignOptions design;  // the command's actuator and synthesis options
  SynthesisOptions options = design.synthesis;
  options.goal = SynthesisGoal::kMaxDamping;
  options.participation_min = 0.2;
  options.decay_min = 0.1166;  // the rule's floor for this robot (design_targets.h)
  const SynthesisResult result = SynthesizeGains(at.linear, design.actuator, options);
  EXPECT_EQ(result.status, SynthesisStatus::kInfeasible) << result.message;
  EXPECT_NE(result.message.find("kept a start point"), std::string::npos) << result.message;
  const ClosedLoopFigures check =
      AnalyzeClosedLoop(at.linear, design.actuator, result.gains, options.participation_min);
  EXPECT_TRUE(check.stable) << result.message;
  EXPECT_LT(check.spectral_abscissa, 0.0);
  EXPECT_EQ(check.spectral_abscissa, result.figures.spectral_abscissa);
  // Zero tension feedback with the same leak is one of the points given: the result is at least
  // as stable as it.
  const Gains zero{Eigen::MatrixXd::Zero(result.gains.K_T.rows(), result.gains.K_T.cols()),
                   result.gains.K_L};
  const ClosedLoopFigures open =
      AnalyzeClosedLoop(at.linear, design.actuator, zero, options.participation_min);
  EXPECT_LE(check.spectral_abscissa, open.spectral_abscissa);
}

}  // namespace
}  // namespace cdpm

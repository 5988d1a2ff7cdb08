// The sag IK's refusal path (inverse_kinematics.h, docs/modes-command.md "How it is computed"): a
// point with neither a taut-branch configuration nor a proof that none exists is refused in one
// line that names the point, the cable and bound that make it infeasible, and where each solver
// stopped. The point: a corner of the long-span robot (heavy 250 m cables) just outside the
// wrench-feasible set of its straight chords, which an independent computation shows below.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "cdpm/design/inverse_kinematics.h"
#include "cdpm/runtime/input_error.h"
#include "cdpm/runtime/robot_description.h"

namespace cdpm {
namespace {

RobotDescription LongSpan() {
  return LoadRobotFile(std::string(CDPM_SOURCE_DIR) + "/examples/robots/long-span.json");
}

// Whether some T with W T = w (W the unit chords, w the EE weight) has T_min <= T_i <= T_max, for
// four cables: T = T_p + α n over the 1-D null space n of W, each bound an interval of α.
bool ChordTensionsExist(const RobotDescription& robot, const Eigen::Vector3d& p) {
  Eigen::Matrix<double, 3, 4> W;
  for (int i = 0; i < 4; ++i) {
    W.col(i) = (robot.anchors[i] - p).normalized();
  }
  const Eigen::Vector3d w(0.0, 0.0, robot.ee_mass * robot.gravity);
  const Eigen::Vector4d particular = W.transpose() * (W * W.transpose()).inverse() * w;
  const Eigen::Vector4d n = Eigen::FullPivLU<Eigen::Matrix<double, 3, 4>>(W).kernel().col(0);
  double lo = -std::numeric_limits<double>::infinity(), hi = -lo;
  for (int i = 0; i < 4; ++i) {
    for (const double bound : {robot.tension_min, robot.tension_max}) {
      const double alpha = (bound - particular[i]) / n[i];  // T_i reaches the bound here
      const bool above_min = bound == robot.tension_min;
      // T_i grows with α when n_i > 0: T_i >= T_min for α >= alpha, T_i <= T_max for α <= alpha.
      if ((n[i] > 0) == above_min) {
        lo = std::max(lo, alpha);
      } else {
        hi = std::min(hi, alpha);
      }
    }
  }
  return lo <= hi;
}

std::string Refusal(const RobotDescription& robot, const Eigen::Vector3d& p) {
  try {
    SolveInverseKinematicsCertified(FeModel(robot), p, Eigen::Vector3d::Zero(), IkMethod::kSag);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

bool Has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(SagIkRefusal, NoTautConfigurationAndNoProofNamesWhereEachSolverStopped) {
  const RobotDescription robot = LongSpan();
  // The two mirror corners (x and y mirrored): the cable named must follow the geometry.
  const struct {
    Eigen::Vector3d p;
    const char* point;
    const char* cable;
  } cases[] = {{{-120, -120, -60}, "p = (-120, -120, -60) m is unreachable", "cable 0 at "},
               {{-120, 120, -60}, "p = (-120, 120, -60) m is unreachable", "cable 3 at "}};
  for (const auto& c : cases) {
    // Independently: the straight chords admit no tensions within the limits there.
    EXPECT_FALSE(ChordTensionsExist(robot, c.p)) << c.point;
    const std::string m = Refusal(robot, c.p);
    ASSERT_FALSE(m.empty()) << c.point << ": the sag IK returned a configuration";
    EXPECT_TRUE(Has(m, c.point)) << m;
    EXPECT_TRUE(Has(m, "no taut-branch configuration found")) << m;
    // What makes it infeasible: the cable and its bound.
    EXPECT_TRUE(Has(m, c.cable)) << m;
    EXPECT_TRUE(Has(m, "below its T_min = 100 N")) << m;
    // Where each solver stopped: the continuation in the weight and the multiplier Newton.
    EXPECT_TRUE(Has(m, "continuation in the cable weight from the massless solution stopped at 0 % of the weight")) << m;
    EXPECT_TRUE(Has(m, "the multiplier Newton stopped at a least force residual of")) << m;
    EXPECT_TRUE(Has(m, "and no proof that none exists")) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << "one line: " << m;
  }
  // A reachable point of the same robot is not refused (the path is not taken everywhere).
  EXPECT_TRUE(ChordTensionsExist(robot, Eigen::Vector3d(0, 0, 0)));
  EXPECT_EQ(Refusal(robot, Eigen::Vector3d(0, 0, 0)), "");
}

}  // namespace
}  // namespace cdpm

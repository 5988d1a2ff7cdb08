// The seed's paper case (docs/model.md §1) at the circle's centre (0, 0, 0).
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cstdio>

#include "cdpm/design/cable_chain.h"
#include "cdpm/design/inverse_kinematics.h"
#include "cdpm/design/linearization.h"
#include "cdpm/design/modal_analysis.h"
#include "model_test_util.h"

namespace cdpm {
namespace {

TEST(PaperCase, MasslessIkAtTheCentreHasFourEqualTensionsAndTheEeAboveP) {
  const FeModel model(PaperRobot());
  const Equilibrium eq = SolveInverseKinematics(model, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                                                IkMethod::kMassless);
  for (int i = 1; i < 4; ++i) {
    EXPECT_NEAR(eq.L[i], eq.L[0], 1e-12 * eq.L[0]);
    EXPECT_NEAR(eq.tension_ee_end[i], eq.tension_ee_end[0], 1e-9 * eq.tension_ee_end[0]);
    EXPECT_NEAR(eq.tension_anchor_end[i], eq.tension_anchor_end[0], 1e-9 * eq.tension_anchor_end[0]);
  }
  // model.md §3: "the paper case sits about 13 mm above p at the circle's centre".
  const Eigen::Vector3d ee = eq.ee_position();
  EXPECT_NEAR(ee.x(), 0.0, 1e-12);
  EXPECT_NEAR(ee.y(), 0.0, 1e-12);
  EXPECT_GT(ee.z(), 0.012);
  EXPECT_LT(ee.z(), 0.014);
  std::printf("paper case, massless IK at (0, 0, 0): EE at z = %.4f mm, T_ee = %.4f N, T_anchor = %.4f N\n",
              1e3 * ee.z(), eq.tension_ee_end[0], eq.tension_anchor_end[0]);
}

TEST(PaperCase, SagIkAtTheCentreHasFourEqualTensionsAndTheEeAtP) {
  const FeModel model(PaperRobot());
  const Equilibrium eq = SolveInverseKinematics(model, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                                                IkMethod::kSag);
  EXPECT_LT(eq.ee_position().norm(), 1e-9);
  for (int i = 1; i < 4; ++i) {
    EXPECT_NEAR(eq.tension_ee_end[i], eq.tension_ee_end[0], 1e-9 * eq.tension_ee_end[0]);
  }
}

// With the EE fixed, each cable is a fixed-ends chain; at the centre the four are identical.
// A combination of the four cables' copies of one chain mode whose reactions on the EE cancel is
// an exact mode of the whole robot at the chain's frequency, with π = 0. Out-of-plane chain
// modes push the EE horizontally (perpendicular to their vertical plane): 4 combinations, 2
// constraints -> a double frequency. In-plane modes: 4 combinations, 3 constraints -> single.
TEST(PaperCase, CentreSpectrumHasTheSymmetrysDegeneracies) {
  RobotDescription robot = PaperRobot();
  for (int n : {5, 8}) {
    robot.elements_per_cable = n;
    const FeModel model(robot);
    const Equilibrium eq = SolveInverseKinematics(model, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                                                  IkMethod::kMassless);
    const Modes modes = ComputeModes(Linearize(model, eq));
    const CableSpec spec{model.axial_stiffness(0), model.mass_per_length(0), n, model.gravity()};
    const CableChain chain = SolveCableChain(model.anchor(0), eq.ee_position(), eq.L[0], spec);
    const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> fixed(
        CableChainInteriorStiffness(chain.nodes, eq.L[0], spec),
        CableChainInteriorMass(eq.L[0], spec, MassModel::kLumped));
    // Horizontal normal of cable 0's vertical plane.
    const Eigen::Vector3d chord = eq.ee_position() - model.anchor(0);
    const Eigen::Vector3d normal = Eigen::Vector3d(-chord.y(), chord.x(), 0).normalized();
    int out_of_plane_checked = 0;
    for (int j = 0; j < fixed.eigenvalues().size(); ++j) {
      const double f = std::sqrt(fixed.eigenvalues()[j]) / (2 * M_PI);
      if (f > 20.0) continue;  // transverse modes; the axial ones (~150 Hz and up) mix with the EE
      const Eigen::VectorXd v = fixed.eigenvectors().col(j);
      double out = 0.0;
      for (int k = 0; k + 2 < v.size(); k += 3) out += std::pow(normal.dot(v.segment<3>(k)), 2);
      const bool out_of_plane = out > 0.5 * v.squaredNorm();
      int count = 0;
      for (int q = 0; q < modes.frequencies_hz.size(); ++q) {
        if (std::abs(modes.frequencies_hz[q] - f) <= 1e-8 * f) {
          ++count;
          EXPECT_LT(modes.ee_participation[q], 1e-12);
        }
      }
      EXPECT_EQ(count, out_of_plane ? 2 : 1) << "n " << n << " chain mode " << j << " at " << f << " Hz";
      out_of_plane_checked += out_of_plane;
    }
    EXPECT_EQ(out_of_plane_checked, n - 1);
  }
}

}  // namespace
}  // namespace cdpm

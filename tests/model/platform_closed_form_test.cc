// Closed forms of rigid bodies on cables (docs/model.md §9, issue "rigid platforms" §5):
// - the quadrifilar (here rectangular) pendulum of four vertical light stiff cables (n = 1):
//   torsion ω² = g r²/(k² L) (the classical multifilar-pendulum result, e.g. the bifilar/trifilar
//   pendulum of textbooks on moments of inertia), vertical bounce ω² = N (EA + T)/(m L_c), swing on
//   parallel cables ω² = g/L_c (every point of the body moves on a circle of radius L_c), and the
//   rocking ω² = Σ (EA/l) y_i²/I_xx;
// - the point-mass limit: every attachment at G reproduces the version-1 model's equilibrium and
//   modes (plus three neutral rotations);
// - a platform of dihedral (D4) symmetry at its symmetric pose: equal tensions, and the modes
//   that move it sideways come in degenerate pairs.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "cdpm/design/fe_forces.h"
#include "cdpm/design/fe_model.h"
#include "cdpm/design/platform_forces.h"
#include "cdpm/design/linearization.h"
#include "cdpm/design/modal_analysis.h"
#include "cdpm/design/platform_linearization.h"
#include "cdpm/design/platform_statics.h"
#include "cdpm/design/static_equilibrium.h"
#include "platform_test_util.h"

namespace cdpm {
namespace {

using testing::MatricesNear;

std::vector<double> Sorted(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v;
}

using testing::Quadrifilar;

TEST(PlatformClosedForms, QuadrifilarTorsionBounceSwingAndRocking) {
  const Quadrifilar c;
  const PlatformModel model(c.Robot());
  const double g = model.gravity(), T = c.m * g / 4;
  // Unstressed lengths that hold the platform at G = 0 with T = m g/4 each: l = L_c/(1 + T/EA).
  const Eigen::VectorXd L = Eigen::VectorXd::Constant(4, c.H / (1.0 + T / c.ea));
  const PlatformEquilibrium eq =
      SolvePlatformEquilibrium(model, L, model.StraightState(Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity()));
  EXPECT_LT(eq.state.position.norm(), 1e-12);
  // The tensions to the equilibrium's tolerance (model.md §9: ulp(L)·EA/l, 2.4e-6 N here).
  EXPECT_LE((eq.tension_ee_end - Eigen::VectorXd::Constant(4, T)).cwiseAbs().maxCoeff(), eq.tolerance);
  const double Lc = c.H, l = L[0];
  const double r2 = c.a * c.a + c.b * c.b;
  const std::vector<double> expected = Sorted({
      g / Lc, g / Lc,                               // swing on parallel cables (x, y)
      4 * (c.ea + T) / (c.m * Lc),                  // vertical bounce, N = 4
      g * r2 / (c.k * c.k * Lc),                    // torsion, the quadrifilar pendulum
      4 * (c.ea / l) * c.b * c.b / c.ixx,           // rocking about x
      4 * (c.ea / l) * c.a * c.a / c.iyy});         // rocking about y
  const Modes modes = ComputeModes(LinearizePlatform(model, eq));
  ASSERT_EQ(modes.frequencies_hz.size(), 6);
  for (int j = 0; j < 6; ++j) {
    const double w2 = std::pow(2 * M_PI * modes.frequencies_hz[j], 2);
    EXPECT_NEAR(w2, expected[j], 1e-9 * expected[j]) << "mode " << j;
    std::printf("quadrifilar mode %d: f = %.12g Hz, closed form %.12g Hz\n", j,
                modes.frequencies_hz[j], std::sqrt(expected[j]) / (2 * M_PI));
    EXPECT_NEAR(modes.ee_participation[j], 1.0, 1e-12);  // massless cables: all platform
  }
  // The torsion mode is the one that turns about z: its rotational share is the whole energy.
  const double torsion = g * r2 / (c.k * c.k * Lc);
  for (int j = 0; j < 6; ++j) {
    if (std::abs(std::pow(2 * M_PI * modes.frequencies_hz[j], 2) - torsion) < 1e-9 * torsion) {
      EXPECT_NEAR(modes.ee_participation_rotational[j], 1.0, 1e-9);
      EXPECT_GT(std::abs(modes.shapes(5, j)), 0.99 * modes.shapes.col(j).norm());
    }
  }
}

// Every attachment at G (b_i = 0, allowed in code, refused in files) and a tiny inertia: the
// rotation is neutral (zero stiffness, zero coupling) and everything else is the version-1 model.
TEST(PlatformClosedForms, PointMassLimitReproducesTheVersionOneModel) {
  RobotDescription v1 = PaperRobot();
  const FeModel point(v1);
  const Equilibrium eq1 = SolveEquilibrium(point, Eigen::VectorXd::Constant(4, 26.9));
  const Modes modes1 = ComputeModes(Linearize(point, eq1));

  const PlatformModel model(testing::PointMassLimit(v1));
  const int P = model.platform_dof();
  // The same forces, stiffness and mass at the version-1 equilibrium's coordinates, the moment
  // rows and columns exactly zero.
  PlatformState at = model.StraightState(eq1.ee_position(), RotationFromVector({0.1, 0.2, 0.3}));
  at.nodes = eq1.x.head(P);
  Eigen::VectorXd F1, F2;
  Eigen::MatrixXd K1, K2;
  ComputeForces(point, eq1.x, eq1.L, &F1, &K1);
  ComputePlatformForces(model, at, eq1.L, &F2, &K2);
  // F ≈ 0 there: compare to round-off of the terms summed, of the order of the tensions.
  EXPECT_TRUE(MatricesNear(F2.head(P + 3), F1, 1e-15, eq1.tension_ee_end.norm()));
  EXPECT_EQ(F2.tail<3>(), Eigen::Vector3d::Zero());
  EXPECT_TRUE(MatricesNear(K2.topLeftCorner(P + 3, P + 3), K1, 1e-15));
  EXPECT_EQ(K2.rightCols<3>().cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(K2.bottomRows<3>().cwiseAbs().maxCoeff(), 0.0);
  EXPECT_TRUE(MatricesNear(PlatformMassMatrix(model, at, eq1.L).topLeftCorner(P + 3, P + 3),
                           MassMatrix(point, eq1.L), 1e-15));

  // Solved from elsewhere (G 0.2 m off, turned): the version-1 equilibrium, within what the two
  // residuals allow, ‖Δx‖ <= √ndof (r1 + r2)/λ_min(K); the rotation stays as given.
  const PlatformState start = model.StraightState(eq1.ee_position() + Eigen::Vector3d(0.05, -0.03, 0.2),
                                                  RotationFromVector({0.1, 0.2, 0.3}));
  const PlatformEquilibrium eq2 = SolvePlatformEquilibrium(model, eq1.L, start);
  const double lambda_min = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(K1).eigenvalues().minCoeff();
  const double bound = std::sqrt(double(K1.rows())) * (eq1.residual + eq2.residual) / lambda_min;
  Eigen::VectorXd x2(P + 3);
  x2 << eq2.state.nodes, eq2.state.position;
  EXPECT_LE((x2 - eq1.x).norm(), bound);
  EXPECT_LT(bound, 1e-8);
  EXPECT_TRUE(MatricesNear(eq2.state.rotation, start.rotation, 0.0));
  double ea_over_l = 0.0;
  for (int i = 0; i < 4; ++i) ea_over_l = std::max(ea_over_l, point.axial_stiffness(i) * 5 / eq1.L[i]);
  EXPECT_LE((eq2.tension_ee_end - eq1.tension_ee_end).cwiseAbs().maxCoeff(), 2 * ea_over_l * bound);
  EXPECT_LE((eq2.tension_anchor_end - eq1.tension_anchor_end).cwiseAbs().maxCoeff(), 2 * ea_over_l * bound);

  const Modes modes2 = ComputeModes(LinearizePlatform(model, eq2));
  ASSERT_EQ(modes2.frequencies_hz.size(), modes1.frequencies_hz.size() + 3);
  std::vector<double> f2, pi2;
  int neutral = 0;
  for (int j = 0; j < modes2.frequencies_hz.size(); ++j) {
    if (modes2.ee_participation_rotational[j] > 0.999999) {
      ++neutral;
      EXPECT_LT(std::abs(modes2.frequencies_hz[j]), 1e-6) << "a neutral rotation";
      continue;
    }
    EXPECT_LT(modes2.ee_participation_rotational[j], 1e-12);
    f2.push_back(modes2.frequencies_hz[j]);
    pi2.push_back(modes2.ee_participation[j]);
  }
  ASSERT_EQ(neutral, 3);
  for (int j = 0; j < modes1.frequencies_hz.size(); ++j) {
    EXPECT_NEAR(f2[j], modes1.frequencies_hz[j], 1e-9 * modes1.frequencies_hz[j]) << "mode " << j;
    // Degenerate pairs may mix differently; compare π where the frequency is simple.
    const bool simple =
        (j == 0 || modes1.frequencies_hz[j] - modes1.frequencies_hz[j - 1] > 1e-6) &&
        (j + 1 == modes1.frequencies_hz.size() || modes1.frequencies_hz[j + 1] - modes1.frequencies_hz[j] > 1e-6);
    if (simple) {
      EXPECT_NEAR(pi2[j], modes1.ee_participation[j], 1e-8) << "mode " << j;
    }
  }
}

// Eight cables in four crossing pairs (CoGiRo's arrangement): anchor k at the corner angle
// 45° + 90° j ± β, its attachment at 45° + 90° j ∓ γ on the platform's top. D4 maps every cable
// to every other, so the tensions are equal and the modes of the 2-dimensional representation
// (x, y, θx, θy) come in degenerate pairs.
TEST(PlatformClosedForms, SymmetricPlatformGivesEqualTensionsAndDegenerateModes) {
  RobotDescription r = PaperRobot();
  RigidPlatform p;
  r.anchors.clear();
  const double Ra = 9.0, h = 6.0, rp = 0.7, c = 0.25, beta = 0.2, gamma = 0.35;
  for (int j = 0; j < 4; ++j) {
    for (int s : {1, -1}) {
      const double corner = M_PI / 4 + j * M_PI / 2;
      r.anchors.push_back({Ra * std::cos(corner + s * beta), Ra * std::sin(corner + s * beta), h});
      p.attachments.push_back({rp * std::cos(corner - s * gamma), rp * std::sin(corner - s * gamma), c});
    }
  }
  r.cables.assign(8, CableProperties{8.6e5, 0.064});
  r.elements_per_cable = 4;
  r.ee_mass = 91.0;
  r.tension_min = 10.0;
  r.tension_max = 1e5;
  p.inertia = Eigen::Vector3d(12.0, 12.0, 18.0).asDiagonal();
  r.platform = p;
  ValidatePlatformStructure(r);
  const PlatformModel model(r);
  const PlatformIkResult ik = SolvePlatformMasslessIk(model, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity());
  const PlatformEquilibrium& eq = ik.equilibrium;
  const double t0 = eq.tension_ee_end[0];
  EXPECT_TRUE(MatricesNear(eq.tension_ee_end, Eigen::VectorXd::Constant(8, t0), 1e-11));
  EXPECT_TRUE(MatricesNear(eq.tension_anchor_end, Eigen::VectorXd::Constant(8, eq.tension_anchor_end[0]), 1e-11));
  EXPECT_LT(eq.state.position.head<2>().norm(), 1e-10);  // sags straight down
  EXPECT_LT(RotationVector(eq.state.rotation).norm(), 1e-10);

  const Modes modes = ComputeModes(LinearizePlatform(model, eq));
  const int P = model.platform_dof(), size = static_cast<int>(modes.frequencies_hz.size());
  int pairs = 0, simple = 0;
  for (int j = 0; j < size; ++j) {
    if (modes.ee_participation[j] < 0.2) continue;
    const auto v = modes.shapes.col(j).segment<6>(P);
    const double vertical = std::hypot(v[2], v[5]), sideways = std::hypot(v[0], v[1], std::hypot(v[3], v[4]));
    const double f = modes.frequencies_hz[j];
    const bool twin = (j > 0 && std::abs(modes.frequencies_hz[j - 1] - f) < 1e-8 * f) ||
                      (j + 1 < size && std::abs(modes.frequencies_hz[j + 1] - f) < 1e-8 * f);
    if (vertical < 1e-8 * sideways) {
      EXPECT_TRUE(twin) << "sideways platform mode " << j << " at " << f << " Hz has no twin";
      pairs += twin ? 1 : 0;
    } else {
      EXPECT_LT(sideways, 1e-8 * vertical) << "mode " << j << " mixes the representations";
      EXPECT_FALSE(twin) << "vertical/torsion mode " << j << " at " << f << " Hz is degenerate";
      ++simple;
    }
  }
  EXPECT_GE(pairs, 4);   // swing and rocking in x and y at least
  EXPECT_GE(simple, 2);  // bounce and torsion
}

}  // namespace
}  // namespace cdpm

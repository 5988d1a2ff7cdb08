#include "cdpm/design/closed_loop.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "cdpm/design/fe_model.h"
#include "cdpm/design/inverse_kinematics.h"
#include "cdpm/design/linearization.h"
#include "cdpm/runtime/input_error.h"
#include "synthesis/synthesis_test_models.h"

namespace cdpm {
namespace {

using Complex = std::complex<double>;

std::vector<Complex> Sorted(const Eigen::VectorXcd& values) {
  std::vector<Complex> out(values.data(), values.data() + values.size());
  std::sort(out.begin(), out.end(), [](Complex a, Complex b) {
    return a.real() != b.real() ? a.real() < b.real() : a.imag() < b.imag();
  });
  return out;
}

// Roots of s³ + c2 s² + c1 s + c0 (companion matrix).
Eigen::VectorXcd CubicRoots(double c2, double c1, double c0) {
  Eigen::Matrix3d companion;
  companion << -c2, -c1, -c0, 1, 0, 0, 0, 1, 0;
  return Eigen::EigenSolver<Eigen::Matrix3d>(companion).eigenvalues();
}

// The reduced CDPR: one element per cable, massless cables (n = 1, ρ = 0), the paper robot at
// the circle's centre. With ΔL̇_i = g ΔT_i on every cable (K_T = −g·I in ΔL̇ = −K_T ΔT, K_L = 0)
// each axis a decouples into integral force feedback on a mass on springs (Preumont, "Vibration
// Control of Active Structures", §13.5): s³ + γ s² + Ω_a² s + γ ω_a², γ = (EA·Lc/l²)·g, with
// Ω_a² = K_aa/m (all stiffness) and ω_a² = K_geo,aa/m (geometric stiffness Σ T_i/Lc (I − e eᵀ):
// what remains when the tensions are held), plus the prestress mode ΔL ∈ ker B at exactly −γ.
// Ω_a, ω_a, γ are computed here from the anchors and tensions, not from the LinearModel.
TEST(ReducedCdprTest, ClosedLoopIsIntegralForceFeedbackPerAxis) {
  RobotDescription robot = PaperRobot();
  robot.elements_per_cable = 1;
  for (CableProperties& cable : robot.cables) cable.mass_per_length = 0.0;
  const FeModel fe(robot);
  const Eigen::Vector3d p = Eigen::Vector3d::Zero();
  const Equilibrium eq = SolveInverseKinematics(fe, p, Eigen::Vector3d::Zero(), IkMethod::kSag);
  const LinearModel model = Linearize(fe, eq);
  ASSERT_EQ(model.num_dofs(), 3);

  const double EA = robot.cables[0].axial_stiffness;
  const double m = robot.ee_mass;
  Eigen::Matrix3d K = Eigen::Matrix3d::Zero(), K_geo = Eigen::Matrix3d::Zero();
  const Eigen::Vector3d ee = eq.x.tail<3>();
  const double Lc = (robot.anchors[0] - ee).norm();
  const double l = eq.L(0);
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d d = ee - robot.anchors[i];
    ASSERT_NEAR(d.norm(), Lc, 1e-9);  // symmetric configuration
    ASSERT_NEAR(eq.L(i), l, 1e-9);
    const Eigen::Vector3d e = d / d.norm();
    const double T = EA * (d.norm() - eq.L(i)) / eq.L(i);
    K += (EA / eq.L(i)) * e * e.transpose() + (T / d.norm()) * (Eigen::Matrix3d::Identity() - e * e.transpose());
    K_geo += (T / d.norm()) * (Eigen::Matrix3d::Identity() - e * e.transpose());
  }
  ASSERT_LT(std::abs(K(0, 1)) + std::abs(K(0, 2)) + std::abs(K(1, 2)), 1e-9 * K.norm());

  for (double g : {1e-5, 1e-4, 5e-4}) {  // [m/(s·N)]
    const double gamma = EA * Lc / (l * l) * g;
    Gains gains{-g * Eigen::Matrix4d::Identity(), Eigen::Vector4d::Zero()};
    const Eigen::MatrixXd a_cl = ClosedLoopMatrix(model, ActuatorModel{}, gains);
    ASSERT_EQ(a_cl.rows(), 10);
    const std::vector<Complex> actual = Sorted(Eigen::EigenSolver<Eigen::MatrixXd>(a_cl).eigenvalues());
    Eigen::VectorXcd expected_values(10);
    for (int a = 0; a < 3; ++a) {
      expected_values.segment<3>(3 * a) = CubicRoots(gamma, K(a, a) / m, gamma * K_geo(a, a) / m);
    }
    expected_values(9) = -gamma;
    const std::vector<Complex> expected = Sorted(expected_values);
    double scale = 0.0;
    for (Complex z : expected) scale = std::max(scale, std::abs(z));
    for (int k = 0; k < 10; ++k) {
      EXPECT_NEAR(actual[k].real(), expected[k].real(), 1e-9 * scale) << "g " << g << " k " << k;
      EXPECT_NEAR(actual[k].imag(), expected[k].imag(), 1e-9 * scale) << "g " << g << " k " << k;
    }
    // The prestress mode does not move the EE; every other mode is all EE.
    const ClosedLoopFigures figures = AnalyzeClosedLoop(model, ActuatorModel{}, gains);
    int prestress = 0;
    for (const ClosedLoopMode& mode : figures.modes) {
      if (std::abs(mode.eigenvalue + gamma) < 1e-9 * scale && mode.ee_participation < 1e-12) {
        ++prestress;
      } else {
        EXPECT_NEAR(mode.ee_participation, 1.0, 1e-12);
      }
    }
    EXPECT_EQ(prestress, 1);
  }
}

// Σ λ = trace(A_cl) (sums over the spectrum). model.md §5 law, u = ΔL̇ = −K_T ΔT − K_L ΔL:
//   Σ Re λ = −tr(K_T D) − tr(K_L) − tr(M⁻¹C_d)                        (rate)
//   Σ Re λ = −tr(M⁻¹C_d), whatever K_T                                 (length)
// The issue writes the rate identity as tr(K_T D) − tr(M⁻¹C_d): that is the same identity for
// the law ΔL̇ = +K_T ΔT with K_L = 0 (the sign convention of its reduced-CDPR example).
class TraceTest : public ::testing::TestWithParam<int> {};

TEST_P(TraceTest, SumOfEigenvaluesMatchesTraceIdentities) {
  const int n = GetParam();
  const LinearModel model = testing::PaperLinearModel({0.7, -0.4, 0.2}, n, 1e-5);
  LinearModel damped = model;  // add mass-proportional damping too
  damped.damping += 0.03 * model.mass;
  const int N = model.num_cables();
  std::mt19937 random(7);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  const double g = 1.0 / model.feedthrough.cwiseAbs().mean();  // normalised gain 1 [1/s]
  Eigen::MatrixXd K_T(N, N);
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) K_T(i, j) = 20.0 * g * uniform(random);
  Eigen::VectorXd K_L(N);
  for (int i = 0; i < N; ++i) K_L(i) = 1.0 + uniform(random);
  const Gains gains{K_T, K_L};
  const double tr_damping = damped.mass.llt().solve(damped.damping).trace();
  const Eigen::MatrixXd D = damped.feedthrough.asDiagonal();

  const Eigen::VectorXcd rate =
      Eigen::EigenSolver<Eigen::MatrixXd>(ClosedLoopMatrix(damped, ActuatorModel{}, gains),
                                          false)
          .eigenvalues();
  const double rate_expected = -(K_T * D).trace() - K_L.sum() - tr_damping;
  EXPECT_NEAR(rate.real().sum(), rate_expected, 1e-8 * std::abs(rate_expected));
  // The issue's form, with its sign convention (ΔL̇ = +K ΔT, K = −K_T) and no leak:
  const Eigen::VectorXcd iff =
      Eigen::EigenSolver<Eigen::MatrixXd>(
          ClosedLoopMatrix(damped, ActuatorModel{}, Gains{K_T, Eigen::VectorXd::Zero(N)}), false)
          .eigenvalues();
  const Eigen::MatrixXd K_issue = -K_T;
  EXPECT_NEAR(iff.real().sum(), (K_issue * D).trace() - tr_damping,
              1e-8 * std::abs(tr_damping + (K_issue * D).trace()));

  const ActuatorModel length{ActuatorKind::kLength, 0.0};
  const double length_gain = 0.2 * g;  // well away from a singular I + K_T D
  const Eigen::VectorXcd length_values =
      Eigen::EigenSolver<Eigen::MatrixXd>(
          ClosedLoopMatrix(damped, length, Gains{length_gain * K_T / (20.0 * g), Eigen::VectorXd::Zero(N)}),
          false)
          .eigenvalues();
  EXPECT_NEAR(length_values.real().sum(), -tr_damping, 1e-8 * tr_damping);

  // With a winch lag the lag states add −N/τ and the command rows move to them.
  const ActuatorModel lagged{ActuatorKind::kRate, 0.05};
  const Eigen::VectorXcd lag_values =
      Eigen::EigenSolver<Eigen::MatrixXd>(ClosedLoopMatrix(damped, lagged, gains), false)
          .eigenvalues();
  EXPECT_NEAR(lag_values.real().sum(), -N / 0.05 - tr_damping, 1e-8 * (N / 0.05 + tr_damping));
}

INSTANTIATE_TEST_SUITE_P(ElementsPerCable, TraceTest, ::testing::Values(1, 5));

TEST(ClosedLoopTest, StateCountsAndInputErrors) {
  const LinearModel model = testing::PaperLinearModel(Eigen::Vector3d::Zero(), 2, 0.0);
  const int n = model.num_dofs(), N = model.num_cables();
  const Gains gains{Eigen::MatrixXd::Zero(N, N), Eigen::VectorXd::Ones(N)};
  EXPECT_EQ(ClosedLoopMatrix(model, ActuatorModel{}, gains).rows(), 2 * n + N);
  EXPECT_EQ(ClosedLoopMatrix(model, ActuatorModel{ActuatorKind::kRate, 0.1}, gains).rows(),
            2 * n + 2 * N);
  EXPECT_EQ(ClosedLoopMatrix(model, ActuatorModel{ActuatorKind::kLength, 0.0}, gains).rows(),
            2 * n);
  EXPECT_THROW(ClosedLoopMatrix(model, ActuatorModel{ActuatorKind::kLength, 0.1}, gains),
               InputError);
  EXPECT_THROW(ClosedLoopMatrix(model, ActuatorModel{}, Gains{Eigen::MatrixXd::Zero(3, 3),
                                                              Eigen::VectorXd::Ones(N)}),
               InputError);
  // Length: K_T = −D⁻¹ makes I + K_T D singular.
  const Gains singular{-Eigen::MatrixXd(model.feedthrough.cwiseInverse().asDiagonal()),
                       Eigen::VectorXd::Zero(N)};
  EXPECT_THROW(ClosedLoopMatrix(model, ActuatorModel{ActuatorKind::kLength, 0.0}, singular),
               InputError);
}

TEST(ClosedLoopTest, FiguresAreConsistentWithTheModes) {
  const LinearModel model = testing::PaperLinearModel(Eigen::Vector3d::Zero(), 3, 1e-5);
  const int N = model.num_cables();
  const double g = 1.0 / model.feedthrough.cwiseAbs().mean();
  const Gains gains{-30.0 * g * Eigen::MatrixXd::Identity(N, N), Eigen::VectorXd::Ones(N)};
  const ClosedLoopFigures f = AnalyzeClosedLoop(model, ActuatorModel{}, gains, 0.2);
  double min_damping = 1.0, min_decay = INFINITY, abscissa = -INFINITY;
  int ee = 0, total = 0;
  for (const ClosedLoopMode& mode : f.modes) {
    total += mode.eigenvalue.imag() > 0.0 ? 2 : 1;
    abscissa = std::max(abscissa, mode.eigenvalue.real());
    EXPECT_NEAR(mode.damping, -mode.eigenvalue.real() / std::abs(mode.eigenvalue), 1e-15);
    EXPECT_GE(mode.ee_participation, 0.0);
    EXPECT_LE(mode.ee_participation, 1.0 + 1e-15);
    if (mode.ee_participation >= 0.2) {
      ++ee;
      min_damping = std::min(min_damping, mode.damping);
      min_decay = std::min(min_decay, mode.decay);
    }
  }
  EXPECT_EQ(total, 2 * model.num_dofs() + N);
  EXPECT_EQ(f.num_ee_modes, ee);
  EXPECT_GT(ee, 0);
  EXPECT_EQ(f.min_ee_damping, min_damping);
  EXPECT_EQ(f.min_ee_decay, min_decay);
  EXPECT_EQ(f.spectral_abscissa, abscissa);
  EXPECT_EQ(f.stable, abscissa < 0.0);
}

}  // namespace
}  // namespace cdpm

#include "cdpm/design/mode_limits.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <memory>

#include <Eigen/Eigenvalues>
#include <nlohmann/json.hpp>

#include "cdpm/design/inverse_kinematics.h"
#include "cdpm/design/linearization.h"
#include "cdpm/design/lqr.h"
#include "cdpm/design/lqr_reference.h"
#include "cdpm/design/modal_analysis.h"
#include "cdpm/design/nominal_point.h"
#include "cdpm/runtime/input_error.h"

namespace cdpm {
namespace {

using Complex = std::complex<double>;

double Zeta(Complex l) { return -l.real() / std::abs(l); }

// The paper robot with 2 elements per cable (15 dofs, 34 rate states) at the circle's start, with
// the design's assumed β = 1e-5 s: small enough for a full-plant Riccati solve per check.
class ModeLimitsSmall : public ::testing::Test {
 protected:
  void SetUp() override {
    RobotDescription robot = PaperRobot();
    robot.elements_per_cable = 2;
    model_ = std::make_unique<FeModel>(robot);
    nominal_ = ComputeNominalPoint(*model_, {1.0, 0.0, 0.0}, Eigen::Vector3d::Zero(), IkMethod::kSag,
                                   StructuralDamping{0.0, 1e-5}, "test");
  }
  std::unique_ptr<FeModel> model_;
  NominalPoint nominal_;
  ActuatorModel rate_;
};

// The per-mode LQR is solved on the mode's subsystem [q, q̇, ΔL]. Here the full-state LQR of the
// WHOLE plant (OpenLoopPlant, 34 states) with the same weights — mode energy ω² q² + q̇², q = φᵀ M Δx,
// plus q_L ‖ΔL‖² with q_L = w ‖φᵀB‖²/ω², as mode_limits.h documents — is solved independently: its
// closed-loop eigenvalues that are not open-loop ones must have the least ζ the analysis reports.
TEST_F(ModeLimitsSmall, ModalSubsystemLqrEqualsFullPlantLqr) {
  const LinearModel& lm = nominal_.linear;
  const Modes modes = ComputeModes(lm);
  Eigen::MatrixXd A, B;
  OpenLoopPlant(lm, rate_, &A, &B);
  const int n = lm.num_dofs(), N = lm.num_cables(), ns = static_cast<int>(A.rows());
  const Eigen::VectorXcd open = Eigen::EigenSolver<Eigen::MatrixXd>(A, false).eigenvalues();
  const double r = 1e-2;
  ModeLimitsOptions options;
  options.decade_min = options.decade_max = std::log10(r);
  options.max_effort = 1e12;
  options.max_frequency_hz = 20.0;
  const ModeLimitsReport report = AnalyzeModeLimits(*model_, nominal_.equilibrium, lm, rate_, nullptr, options);
  ASSERT_GE(report.modes.size(), 3u);
  int checked = 0;
  for (const ModeLimit& m : report.modes) {
    // The lowest mode (a cable swing) and every EE mode.
    if (m.index != 1 && !m.is_ee_mode) continue;
    const Eigen::VectorXd phi = modes.shapes.col(m.index - 1);
    const double omega = 2 * M_PI * modes.frequencies_hz[m.index - 1];
    const Eigen::VectorXd Mphi = lm.mass * phi;
    Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(ns, ns);
    Q.topLeftCorner(n, n) = omega * omega * Mphi * Mphi.transpose();
    Q.block(n, n, n, n) = Mphi * Mphi.transpose();
    const double b2 = (phi.transpose() * lm.input).squaredNorm();
    Q.block(2 * n, 2 * n, N, N).diagonal().setConstant(options.winch_offset_weight * b2 / (omega * omega));
    const LqrSolution full = SolveLqr(A, B, Q, r * Eigen::MatrixXd::Identity(N, N));
    ASSERT_TRUE(full.solved()) << "mode " << m.index << ": " << full.message;
    const Eigen::VectorXcd closed = Eigen::EigenSolver<Eigen::MatrixXd>(A - B * full.K, false).eigenvalues();
    double least = 1.0;
    int moved = 0;
    for (int k = 0; k < closed.size(); ++k) {
      double distance = HUGE_VAL;
      for (int j = 0; j < open.size(); ++j) distance = std::min(distance, std::abs(closed(k) - open(j)));
      // An untouched mode: exactly, K has no component on it; numerically the full-plant Riccati
      // solution carries rounding on the lightly damped modes (their Hamiltonian pairs ±λ are only
      // 2σ ≈ 4e-4 1/s apart), which moves them by ~1e-6 |λ|. The subsystem's poles move by O(|λ|).
      if (distance <= 1e-4 * std::max(1.0, std::abs(closed(k)))) continue;
      ++moved;
      least = std::min(least, Zeta(closed(k)));
    }
    // The subsystem's 2 + N poles moved (two N-fold integrator poles at 0 included).
    EXPECT_EQ(moved, 2 + N) << "mode " << m.index;
    EXPECT_NEAR(m.lqr_best_damping, least, 1e-6) << "mode " << m.index;
    EXPECT_GT(m.lqr_best_damping, 10 * m.open_loop_damping) << "mode " << m.index;
    ++checked;
  }
  EXPECT_GE(checked, 2);
}

// Without feedback (K = 0) the "scheduled" column is the open loop: each mode is matched to its
// own eigenvalue (ζ, f) and the open-loop ζ is Rayleigh's α/(2ω) + βω/2 (model.md §1).
TEST_F(ModeLimitsSmall, ZeroGainsReproduceTheOpenLoop) {
  const int N = nominal_.linear.num_cables();
  const Gains zero{Eigen::MatrixXd::Zero(N, N), Eigen::VectorXd::Zero(N)};
  ModeLimitsOptions options;
  options.max_frequency_hz = 20.0;
  const ModeLimitsReport report =
      AnalyzeModeLimits(*model_, nominal_.equilibrium, nominal_.linear, rate_, &zero, options);
  ASSERT_TRUE(report.with_gains);
  for (const ModeLimit& m : report.modes) {
    const double omega = 2 * M_PI * m.frequency_hz;
    EXPECT_NEAR(m.open_loop_damping, 1e-5 * omega / 2, 1e-12) << "mode " << m.index;
    EXPECT_NEAR(m.scheduled_damping, m.open_loop_damping, 1e-9) << "mode " << m.index;
    EXPECT_NEAR(m.scheduled_frequency_hz, m.frequency_hz * std::sqrt(1 - std::pow(m.open_loop_damping, 2)),
                1e-9 * m.frequency_hz) << "mode " << m.index;
  }
}

// The indices follow their definitions in mode_limits.h; the EE modes dominate both.
TEST_F(ModeLimitsSmall, IndicesFollowTheirDefinitions) {
  const LinearModel& lm = nominal_.linear;
  const Modes modes = ComputeModes(lm);
  ModeLimitsOptions options;
  options.max_frequency_hz = 20.0;
  options.sensor_sets = {SensorSet{true, false, false}, SensorSet{false, false, false}, SensorSet{true, true, true}};
  const ModeLimitsReport report = AnalyzeModeLimits(*model_, nominal_.equilibrium, lm, rate_, nullptr, options);
  EXPECT_EQ(report.sensor_set_names[1], "winch");
  double best_ee_observability = 0.0, least_ee_control = HUGE_VAL;
  for (const ModeLimit& m : report.modes) {
    const Eigen::VectorXd phi = modes.shapes.col(m.index - 1);
    const double omega = 2 * M_PI * m.frequency_hz;
    const double kappa = (phi.transpose() * lm.input).squaredNorm() / (omega * omega * lm.feedthrough.cwiseAbs().mean());
    EXPECT_NEAR(m.controllability, kappa, 1e-12 * std::max(kappa, 1.0));
    ASSERT_EQ(m.observability.size(), 3u);
    EXPECT_EQ(m.observability[1], 0.0);  // winch offsets see no open-loop mode
    EXPECT_LE(m.observability[0], m.observability[2] + 1e-15);  // a larger set sees at least as much
    if (m.is_ee_mode) {
      best_ee_observability = std::max(best_ee_observability, m.observability[0]);
      least_ee_control = std::min(least_ee_control, m.controllability);
    }
  }
  EXPECT_DOUBLE_EQ(best_ee_observability, 1.0);
  // The lowest mode, a cable swing, is far less controllable than any EE mode (not every cable mode
  // is: the in-plane modes that change the sag couple to the lengths).
  ASSERT_FALSE(report.modes.front().is_ee_mode);
  EXPECT_LT(report.modes.front().controllability, 0.1 * least_ee_control);
}

TEST_F(ModeLimitsSmall, BadOptionsAndGainsThrow) {
  ModeLimitsOptions bad;
  bad.max_frequency_hz = 0.0;
  EXPECT_THROW(bad.Validate(), InputError);
  bad = ModeLimitsOptions{};
  bad.decade_min = 3.0;
  bad.decade_max = 1.0;
  EXPECT_THROW(bad.Validate(), InputError);
  const Gains wrong{Eigen::MatrixXd::Zero(3, 3), Eigen::VectorXd::Zero(3)};
  EXPECT_THROW(AnalyzeModeLimits(*model_, nominal_.equilibrium, nominal_.linear, rate_, &wrong), InputError);
}

TEST_F(ModeLimitsSmall, JsonAndTableCarryEveryMode) {
  const ModeLimitsReport report =
      AnalyzeModeLimits(*model_, nominal_.equilibrium, nominal_.linear, rate_, nullptr);
  const nlohmann::json j = nlohmann::json::parse(ModeLimitsJson(report));
  ASSERT_EQ(j.at("modes").size(), report.modes.size());
  EXPECT_FALSE(j.at("with_schedule").get<bool>());
  EXPECT_FALSE(j["modes"][0].contains("scheduled_damping"));
  EXPECT_EQ(j.at("sensor_sets").size(), 3u);
  const std::string table = ModeLimitsTable(report);
  EXPECT_EQ(std::count(table.begin(), table.end(), '\n'), static_cast<long>(1 + report.modes.size() + 3));
}

// The vibration reference: its H2 cost of the three EE impulses equals the impulse responses'
// cost integral, recomputed from the eigen-decomposition of the closed loop (independent of P).
TEST_F(ModeLimitsSmall, VibrationLqrCostIsTheImpulseResponseIntegral) {
  const LinearModel& lm = nominal_.linear;
  const VibrationLqrReference ref = ComputeVibrationLqr(lm, rate_);
  ASSERT_TRUE(ref.lqr.solved()) << ref.lqr.message;
  Eigen::MatrixXd A, B;
  OpenLoopPlant(lm, rate_, &A, &B);
  const Eigen::MatrixXd F = A - B * ref.lqr.K;
  const Eigen::MatrixXd W = ref.state_weight + ref.lqr.K.transpose() * ref.command_weight * ref.lqr.K;
  const Eigen::EigenSolver<Eigen::MatrixXd> eig(F);
  const Eigen::MatrixXcd V = eig.eigenvectors();
  const Eigen::VectorXcd lambda = eig.eigenvalues();
  const Eigen::MatrixXcd VWV = V.adjoint() * W.cast<Complex>() * V;
  double total = 0.0;
  for (int a = 0; a < 3; ++a) {
    const Eigen::VectorXcd c = V.partialPivLu().solve(ref.impulse_states.col(a).cast<Complex>());
    Complex J = 0.0;
    for (int i = 0; i < F.rows(); ++i) {
      for (int k = 0; k < F.rows(); ++k) J += std::conj(c(i)) * c(k) * VWV(i, k) / -(std::conj(lambda(i)) + lambda(k));
    }
    EXPECT_NEAR(J.real(), ref.impulse_cost[a], 1e-6 * ref.impulse_cost[a]) << "axis " << a;
    total += J.real();
  }
  EXPECT_NEAR(ref.h2_cost, total, 1e-6 * total);
  // A unit impulse moves the EE by Δv = 1/m_EE: the impulse state has that velocity on its axis.
  EXPECT_NEAR(ref.impulse_states(lm.num_dofs() + lm.ee_dof + 1, 1), 1.0 / lm.mass(lm.ee_dof + 1, lm.ee_dof + 1), 1e-12);
}

}  // namespace
}  // namespace cdpm

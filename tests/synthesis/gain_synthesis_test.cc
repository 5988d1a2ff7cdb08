#include "cdpm/design/gain_synthesis.h"

#include <cmath>

#include <gtest/gtest.h>

#include "cdpm/runtime/input_error.h"
#include "synthesis/synthesis_test_models.h"

namespace cdpm {
namespace {

// A. Preumont, "Vibration Control of Active Structures" (3rd ed., Springer 2011), §13.5,
// integral force feedback: s³ + g s² + Ω² s + g ω² = 0 has its largest damping
// ζ* = (Ω − ω)/(2ω) at g* = Ω·sqrt(Ω/ω) (exact for this cubic when ω < Ω <= 3ω).
// Three axes with Ω/ω = 1.5 at different scales: each axis has ζ* = 0.25 at its own g*, so the
// max-min over the axes is reached only with every axis at its optimum.
// Param: the backend, and for NLopt whether COBYLA (derivative-free) starts it. The optimum
// must be found to 1e-6 in ζ (the requirement) — except after a COBYLA start, where
// SLSQP stops 1.5e-5 short (known limitation, docs/synthesis.md): that path is held to 2e-5.
class IffTest : public ::testing::TestWithParam<std::pair<SolverBackend, bool>> {};

TEST_P(IffTest, MaxDampingMatchesPreumontClosedForm) {
  const Eigen::Vector3d omega(1.0, 2.0, 3.5);  // ω_a [rad/s]
  const double ratio = 1.5;                     // Ω_a / ω_a
  const Eigen::Vector3d big_omega = ratio * omega;
  const LinearModel model = testing::IffModel(big_omega, omega);
  SynthesisOptions options;
  options.solver = GetParam().first;
  options.nlopt_cobyla_start = GetParam().second;
  options.structure = GainStructure::kDiagonal;
  options.leak_min = options.leak_max = 0.0;  // pure IFF
  options.decay_min = 0.0;
  options.tie_tolerance = 0.0;  // no tie-breaking phase: the optimum is unique
  options.modal_cutoff_hz = 0.0;
  options.gain_bound = 50.0;
  options.tolerance = 1e-10;
  options.participation_min = 0.5;
  const ActuatorModel actuator{ActuatorKind::kRate, 0.0};
  const SynthesisResult result = SynthesizeGains(model, actuator, options);
  ASSERT_EQ(result.status, SynthesisStatus::kConverged) << result.message;
  const double zeta_star = (ratio - 1.0) / 2.0;
  EXPECT_NEAR(result.figures.min_ee_damping, zeta_star, GetParam().second ? 2e-5 : 1e-6)
      << result.message;
  for (int a = 0; a < 3; ++a) {
    const double g_star = big_omega(a) * std::sqrt(ratio);
    // ζ(g) is flat at its maximum (ζ* − ζ ∝ (g − g*)²), so g is determined to ~sqrt(1e-6).
    EXPECT_NEAR(-result.gains.K_T(a, a), g_star, (GetParam().second ? 1e-2 : 2e-3) * g_star)
        << "axis " << a;
    EXPECT_EQ(result.gains.K_L(a), 0.0);
  }
  EXPECT_TRUE(result.figures.stable);
}

INSTANTIATE_TEST_SUITE_P(Backends, IffTest,
                         ::testing::Values(std::make_pair(SolverBackend::kIpopt, false),
                                           std::make_pair(SolverBackend::kNlopt, false),
                                           std::make_pair(SolverBackend::kNlopt, true)));

// The baseline scan on the same cubic with three identical axes: one common g is optimal.
TEST(BaselineScanTest, FindsPreumontOptimumOfIdenticalAxes) {
  const double ratio = 2.0;  // Ω/ω: ζ* = 0.5 at g* = Ω·sqrt(2)
  const Eigen::Vector3d omega = Eigen::Vector3d::Constant(3.0);
  const LinearModel model = testing::IffModel(ratio * omega, omega);
  SynthesisOptions options;
  options.decay_min = 0.0;
  options.gain_bound = 100.0;
  options.participation_min = 0.5;
  const SynthesisResult result = ScanDecentralizedGain(model, ActuatorModel{}, options, 0.0);
  ASSERT_EQ(result.status, SynthesisStatus::kConverged) << result.message;
  EXPECT_NEAR(result.figures.min_ee_damping, 0.5 * (ratio - 1.0), 1e-6);
  EXPECT_NEAR(-result.gains.K_T(0, 0), ratio * 3.0 * std::sqrt(ratio), 1e-3 * ratio * 3.0);
  EXPECT_TRUE(result.gains.K_T.isDiagonal());
  EXPECT_EQ(result.gains.K_L, Eigen::Vector3d::Zero());
}

LinearModel SmallPaperModel() {
  return testing::PaperLinearModel({0.5, -0.3, 0.0}, 2, 1e-5);  // 15 dofs, fast
}

// Ipopt and NLopt on the same problem reach the same optimum. min-effort (smallest ‖K‖ with
// min EE ζ >= 0.5) has an isolated optimum here; both must meet the target in the independent
// check and agree on the optimal gain norm.
TEST(BackendComparisonTest, MinEffortAgrees) {
  const LinearModel model = SmallPaperModel();
  const double d_ref = model.feedthrough.cwiseAbs().mean();
  double norms[2];
  for (int b = 0; b < 2; ++b) {
    SynthesisOptions options;
    options.goal = SynthesisGoal::kMinEffort;
    options.damping_target = 0.5;
    options.modal_cutoff_hz = 0.0;  // same model for both: no reduced-model floor margins
    options.solver = b == 0 ? SolverBackend::kIpopt : SolverBackend::kNlopt;
    const SynthesisResult result = SynthesizeGains(model, ActuatorModel{}, options);
    ASSERT_EQ(result.status, SynthesisStatus::kConverged) << result.message;
    EXPECT_GE(result.figures.min_ee_damping, 0.5 - 1e-6);
    EXPECT_TRUE(result.figures.stable);
    norms[b] = std::hypot((result.gains.K_T * d_ref).norm(), result.gains.K_L.norm());
  }
  EXPECT_NEAR(norms[0], norms[1], 2e-3 * norms[1]);
}

// The result's figures are those of AnalyzeClosedLoop on the full model, not the optimiser's.
TEST(SynthesisTest, FiguresAreTheIndependentCheck) {
  const LinearModel model = SmallPaperModel();
  const SynthesisResult result = SynthesizeGains(model, ActuatorModel{}, SynthesisOptions{});
  ASSERT_EQ(result.status, SynthesisStatus::kConverged) << result.message;
  const ClosedLoopFigures check = AnalyzeClosedLoop(model, ActuatorModel{}, result.gains, 0.2);
  EXPECT_EQ(result.figures.min_ee_damping, check.min_ee_damping);
  EXPECT_EQ(result.figures.min_ee_decay, check.min_ee_decay);
  EXPECT_EQ(result.figures.spectral_abscissa, check.spectral_abscissa);
  EXPECT_TRUE(check.stable);
  EXPECT_GE(check.min_ee_decay, 0.5 - 1e-6);
}

// Warm-started from its own solution, min-effort returns to the same optimum value (one branch
// of solutions). The minimiser itself is only weakly determined along the K_T/K_L trade-off
// (measured: K_L moves by ~5% for a 1e-5 change of the norm), so the value is compared.
// (max-damping is degenerate at this robot, see docs/synthesis.md.)
TEST(SynthesisTest, WarmStartFromTheSolutionStaysThere) {
  const LinearModel model = SmallPaperModel();
  SynthesisOptions options;
  options.goal = SynthesisGoal::kMinEffort;
  options.damping_target = 0.5;
  options.modal_cutoff_hz = 0.0;
  const SynthesisResult result = SynthesizeGains(model, ActuatorModel{}, options);
  ASSERT_EQ(result.status, SynthesisStatus::kConverged) << result.message;
  const SynthesisResult again = SynthesizeGains(model, ActuatorModel{}, options, &result.gains);
  ASSERT_EQ(again.status, SynthesisStatus::kConverged) << again.message;
  const double d_ref = model.feedthrough.cwiseAbs().mean();
  auto norm = [&](const Gains& g) { return std::hypot((g.K_T * d_ref).norm(), g.K_L.norm()); };
  // Never worse than the point it starts from; equal to the cold run's convergence accuracy
  // (SLSQP stops when its steps stall: measured 1.6e-4 relative here).
  EXPECT_LE(norm(again.gains), norm(result.gains) * (1 + 1e-9));
  EXPECT_NEAR(norm(again.gains), norm(result.gains), 1e-3 * norm(result.gains));
  EXPECT_GE(again.figures.min_ee_damping, 0.5 - 1e-6);
  EXPECT_LT((again.gains.K_T - result.gains.K_T).norm(), 0.02 * result.gains.K_T.norm());
}

TEST(SynthesisFailureTest, UnreachableDampingTargetIsAResult) {
  const LinearModel model = SmallPaperModel();
  for (SolverBackend solver : {SolverBackend::kIpopt, SolverBackend::kNlopt}) {
    SynthesisOptions options;
    options.solver = solver;
    options.goal = SynthesisGoal::kMinEffort;
    options.damping_target = 0.95;
    options.gain_bound = 2.0;  // far too small a loop gain for ζ = 0.95
    const SynthesisResult result = SynthesizeGains(model, ActuatorModel{}, options);
    EXPECT_EQ(result.status, SynthesisStatus::kInfeasible) << result.message;
    EXPECT_NE(result.message.find("damping_target"), std::string::npos) << result.message;
    EXPECT_LT(result.figures.min_ee_damping, 0.95);
  }
}

TEST(SynthesisFailureTest, InfeasibleDecayFloorIsAResult) {
  const LinearModel model = SmallPaperModel();
  SynthesisOptions options;
  options.decay_min = 500.0;  // no EE mode can decay that fast within the bounds
  const SynthesisResult result = SynthesizeGains(model, ActuatorModel{}, options);
  EXPECT_EQ(result.status, SynthesisStatus::kInfeasible) << result.message;
  EXPECT_NE(result.message.find("decay_min"), std::string::npos) << result.message;
}

TEST(SynthesisFailureTest, IterationLimitIsAResult) {
  const LinearModel model = SmallPaperModel();
  SynthesisOptions options;
  options.max_iterations = 2;
  options.modal_cutoff_hz = 0.0;
  const SynthesisResult result = SynthesizeGains(model, ActuatorModel{}, options);
  EXPECT_EQ(result.status, SynthesisStatus::kMaxIterations) << result.message;
  EXPECT_EQ(result.gains.K_T.rows(), model.num_cables());
}

TEST(SynthesisFailureTest, BadOptionsAndWarmStartsThrowInputError) {
  const LinearModel model = SmallPaperModel();
  auto message = [&](SynthesisOptions options, const Gains* warm = nullptr) {
    try {
      SynthesizeGains(model, ActuatorModel{}, options, warm);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  SynthesisOptions options;
  options.leak_min = 2.0;
  options.leak_max = 1.0;
  EXPECT_EQ(message(options), "synthesis.leak_max = 1: must be finite and >= leak_min");
  options = SynthesisOptions{};
  options.participation_min = 0.0;
  EXPECT_EQ(message(options), "synthesis.participation_min = 0: must be in (0, 1]");
  const Gains wrong{Eigen::MatrixXd::Zero(3, 3), Eigen::VectorXd::Ones(3)};
  EXPECT_EQ(message(SynthesisOptions{}, &wrong), "warm_start.K_T: expected 4 × 4, got 3 × 3");
  EXPECT_THROW(SynthesizeGains(model, ActuatorModel{ActuatorKind::kLength, 0.1}, SynthesisOptions{}),
               InputError);
}

}  // namespace
}  // namespace cdpm

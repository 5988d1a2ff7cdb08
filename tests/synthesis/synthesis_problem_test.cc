// Finite-difference checks of the synthesis problem's derivatives (objective and constraint
// slots, from eigenvalue sensitivities dλ = u dA v) for every actuator model and goal form.
#include "synthesis_problem.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "first_order_plant.h"
#include "spectrum.h"
#include "synthesis/synthesis_test_models.h"

namespace cdpm::detail {
namespace {

struct Case {
  const char* name;
  ActuatorKind kind;
  double lag;
  GainStructure structure;
  ProblemSpec::Epigraph epigraph;
  bool minimise_norm;
};
void PrintTo(const Case& c, std::ostream* out) { *out << c.name; }

class GradientTest : public ::testing::TestWithParam<Case> {};

TEST_P(GradientTest, MatchesCentralDifferences) {
  const Case& c = GetParam();
  // Off-centre (no symmetry, so no repeated eigenvalues), 2 elements per cable: 15 dofs.
  const LinearModel model = testing::PaperLinearModel({1.0, -0.6, 0.3}, 2, 1e-4);
  const double d_ref = model.feedthrough.cwiseAbs().mean();
  const ActuatorModel actuator{c.kind, c.lag};
  Spectrum spectrum(model, ModalPlant(model, {}, 1.0 / d_ref), actuator);
  GainLayout layout;
  layout.num_cables = model.num_cables();
  layout.structure = c.structure;
  layout.leak_free = c.kind == ActuatorKind::kRate;
  ProblemSpec spec;
  spec.epigraph = c.epigraph;
  spec.minimise_norm = c.minimise_norm;
  spec.norm_scale = 7.0;
  spec.damping_floor = 0.3;
  spec.decay_floor = 0.5;
  spec.participation_min = 0.05;
  SynthesisProblem problem(&spectrum, layout, spec);

  std::mt19937 random(42);
  std::uniform_real_distribution<double> noise(-1.0, 1.0);
  const int N = model.num_cables();
  // A moderate gain (normalised units): damping sign for rate, small for length.
  const double g = c.kind == ActuatorKind::kRate ? -20.0 : -0.3;
  Eigen::MatrixXd K_T = g * Eigen::MatrixXd::Identity(N, N);
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) K_T(i, j) += 0.2 * std::abs(g) * noise(random);
  const Eigen::VectorXd K_L = Eigen::VectorXd::Constant(N, 1.5) + 0.5 * Eigen::VectorXd::Ones(N);
  Eigen::VectorXd x(problem.num_variables());
  x.head(layout.num_gains()) = layout.Pack(K_T, K_L);
  if (c.epigraph != ProblemSpec::Epigraph::kNone) x(x.size() - 1) = 0.1;

  double f = NAN;
  Eigen::VectorXd grad_f, constraints;
  Eigen::MatrixXd jacobian;
  ASSERT_TRUE(problem.Evaluate(x, &f, &grad_f, &constraints, &jacobian));
  ASSERT_TRUE(grad_f.allFinite());
  ASSERT_TRUE(jacobian.allFinite());
  Eigen::VectorXd fd_grad(x.size());
  Eigen::MatrixXd fd_jac(constraints.size(), x.size());
  for (int i = 0; i < x.size(); ++i) {
    const double h = std::cbrt(2.2e-16) * std::max(std::abs(x(i)), 1.0);
    Eigen::VectorXd xp = x, xm = x;
    xp(i) += h;
    xm(i) -= h;
    double fp, fm;
    Eigen::VectorXd gp, gm, cp, cm;
    Eigen::MatrixXd jp, jm;
    ASSERT_TRUE(problem.Evaluate(xp, &fp, &gp, &cp, &jp));
    ASSERT_TRUE(problem.Evaluate(xm, &fm, &gm, &cm, &jm));
    fd_grad(i) = (fp - fm) / (2 * h);
    fd_jac.col(i) = (cp - cm) / (2 * h);
  }
  const double grad_error = (grad_f - fd_grad).norm() / std::max(fd_grad.norm(), 1e-8);
  EXPECT_LT(grad_error, 1e-6) << "analytic\n" << grad_f.transpose() << "\nfd\n" << fd_grad.transpose();
  int active_rows = 0;
  for (int r = 0; r < constraints.size(); ++r) {
    if (constraints(r) == -1.0 && jacobian.row(r).isZero()) continue;  // empty slot
    ++active_rows;
    // Relative 1e-6, plus the differences' own noise: eigenvalues are computed to
    // ~eps·‖A_cl‖ ≈ 1e-13 (balanced ‖A_cl‖ ~ 1e3), which central differences with h ≈ 1e-4
    // turn into ~1e-9 per entry (measured 1e-10..1e-8, growing as h shrinks: noise, not
    // truncation). Rows of nearly uncontrollable cable modes have |∇c| ~ 1e-7..1e-5.
    EXPECT_LT((jacobian.row(r) - fd_jac.row(r)).norm(), 1e-6 * jacobian.row(r).norm() + 1e-7)
        << "constraint row " << r << " = " << constraints(r) << "\nanalytic " << jacobian.row(r)
        << "\nfd       " << fd_jac.row(r);
  }
  EXPECT_GT(active_rows, 6);  // the slots are really filled
}

INSTANTIATE_TEST_SUITE_P(
    Cases, GradientTest,
    ::testing::Values(
        Case{"RateFullMaxDamping", ActuatorKind::kRate, 0.0, GainStructure::kFull,
             ProblemSpec::Epigraph::kDamping, false},
        Case{"RateDiagonalMaxDecay", ActuatorKind::kRate, 0.0, GainStructure::kDiagonal,
             ProblemSpec::Epigraph::kDecay, false},
        Case{"RateLagFullMinNorm", ActuatorKind::kRate, 0.02, GainStructure::kFull,
             ProblemSpec::Epigraph::kNone, true},
        Case{"LengthFullMaxDamping", ActuatorKind::kLength, 0.0, GainStructure::kFull,
             ProblemSpec::Epigraph::kDamping, false}),
    [](const ::testing::TestParamInfo<Case>& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace cdpm::detail

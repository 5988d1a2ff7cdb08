// The min-vibration cost's adjoint gradient (energy_evaluator.h) against central differences,
// for every actuator model, and its independence of the plant's realisation.
#include "energy_evaluator.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "cdpm/design/vibration_energy.h"
#include "first_order_plant.h"
#include "spectrum.h"
#include "synthesis_problem.h"
#include "support/finite_difference.h"
#include "support/matrix_compare.h"
#include "synthesis/synthesis_test_models.h"

namespace cdpm::detail {
namespace {

struct Case {
  const char* name;
  ActuatorKind kind;
  double lag;
  bool reduced;  // a truncated modal plant instead of every mode
  double tension = 0.0;  // w_T [m/N] of the tension rows of z (rate only)
};
void PrintTo(const Case& c, std::ostream* out) { *out << c.name; }

class EnergyGradientTest : public ::testing::TestWithParam<Case> {};

TEST_P(EnergyGradientTest, MatchesCentralDifferences) {
  const Case& c = GetParam();
  // Off-centre (no symmetry), 2 elements per cable: 15 dofs.
  const LinearModel model = testing::PaperLinearModel({1.0, -0.6, 0.3}, 2, 1e-4);
  const int N = model.num_cables();
  const double d_ref = model.feedthrough.cwiseAbs().mean();
  const ActuatorModel actuator{c.kind, c.lag};
  const FirstOrderPlant plant =
      ModalPlant(model, c.reduced ? ModalSelection{40.0, 1e-2} : ModalSelection{}, 1.0 / d_ref);
  VibrationWeights w;
  w.rate = 0.2;
  w.offset = 0.8;
  w.impulse_y = 2.0;
  w.tension = c.tension;
  const Eigen::Vector4d length_rate(0.1, -0.2, 0.05, 0.15);
  EnergyEvaluator evaluator(model, plant, actuator, w, length_rate);

  std::mt19937 random(42);
  std::uniform_real_distribution<double> noise(-1.0, 1.0);
  const double g = c.kind == ActuatorKind::kRate ? -20.0 : -0.3;
  Eigen::MatrixXd K_T = g * Eigen::MatrixXd::Identity(N, N);
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) K_T(i, j) += 0.2 * std::abs(g) * noise(random);
  Eigen::VectorXd K_L = Eigen::VectorXd::Constant(N, 3.0);
  if (c.kind == ActuatorKind::kLength) K_L.setZero();
  for (int i = 0; i < N && c.kind == ActuatorKind::kRate; ++i) K_L(i) += noise(random);

  double j = 0.0;
  Eigen::MatrixXd dK_T = Eigen::MatrixXd::Constant(N, N, NAN);
  Eigen::VectorXd dK_L = Eigen::VectorXd::Constant(N, NAN);
  ASSERT_TRUE(evaluator.Evaluate(K_T, K_L, &j, &dK_T, &dK_L));
  ASSERT_GT(j, 0.0);
  const bool rate = c.kind == ActuatorKind::kRate;
  Eigen::VectorXd x(N * N + N);
  x << Eigen::Map<const Eigen::VectorXd>(K_T.data(), N * N), K_L;
  auto cost = [&](const Eigen::VectorXd& y) {
    Eigen::MatrixXd kt = Eigen::Map<const Eigen::MatrixXd>(y.data(), N, N);
    double value = NAN;
    EXPECT_TRUE(evaluator.Evaluate(kt, y.tail(N), &value, nullptr, nullptr));
    return Eigen::VectorXd::Constant(1, value);
  };
  const Eigen::MatrixXd fd = testing::CentralDifferences(cost, x);
  Eigen::VectorXd analytic(N * N + N);
  analytic << Eigen::Map<const Eigen::VectorXd>(dK_T.data(), N * N), dK_L;
  if (!rate) analytic.tail(N).setZero();  // K_L does not enter the length loop
  EXPECT_TRUE(testing::MatricesNear(analytic.transpose(), fd, 1e-6));
}

// The min-vibration objective of the synthesis problem with the continuity term toward a warm
// start, J/J_s + μ ½‖k − k_w‖² / ‖k_w‖² (synthesis_problem.h), against central differences.
TEST(EnergyObjectiveTest, ContinuityTermGradientMatchesCentralDifferences) {
  const LinearModel model = testing::PaperLinearModel({1.0, -0.6, 0.3}, 2, 1e-4);
  const int N = model.num_cables();
  const double d_ref = model.feedthrough.cwiseAbs().mean();
  const ActuatorModel actuator{ActuatorKind::kRate, 0.0};
  Spectrum spectrum(model, ModalPlant(model, {}, 1.0 / d_ref), actuator);
  EnergyEvaluator evaluator(model, spectrum.plant(), actuator, VibrationWeights{},
                            Eigen::Vector4d(0.1, -0.2, 0.05, 0.15));
  GainLayout layout;
  layout.num_cables = N;
  layout.leak_free = true;
  std::mt19937 random(7);
  std::uniform_real_distribution<double> noise(-1.0, 1.0);
  Eigen::MatrixXd K_T = -20.0 * Eigen::MatrixXd::Identity(N, N);
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) K_T(i, j) += 4.0 * noise(random);
  const Eigen::VectorXd K_L = Eigen::VectorXd::Constant(N, 3.0);
  const Eigen::VectorXd x = layout.Pack(K_T, K_L);
  Eigen::VectorXd anchor = x;
  for (int i = 0; i < anchor.size(); ++i) anchor(i) += 3.0 * noise(random);
  ProblemSpec spec;
  spec.damping_floor = 0.3;
  spec.decay_floor = 0.5;
  spec.participation_min = 0.05;
  spec.energy = &evaluator;
  spec.energy_scale = 1e-3;
  spec.anchor = anchor;
  spec.anchor_weight = 0.1;
  SynthesisProblem problem(&spectrum, layout, spec);
  double f = NAN;
  Eigen::VectorXd grad, c;
  Eigen::MatrixXd jac;
  ASSERT_TRUE(problem.Evaluate(x, &f, &grad, &c, &jac));
  // Without the term the objective is J/J_s alone: the term's value is what it says.
  ProblemSpec plain = spec;
  plain.anchor_weight = 0.0;
  SynthesisProblem without(&spectrum, layout, plain);
  double f0 = NAN;
  Eigen::VectorXd grad0;
  ASSERT_TRUE(without.Evaluate(x, &f0, &grad0, &c, &jac));
  EXPECT_NEAR(f - f0, 0.05 * (x - anchor).squaredNorm() / anchor.squaredNorm(), 1e-12 * f);
  auto cost = [&](const Eigen::VectorXd& y) {
    double value = NAN;
    Eigen::VectorXd g, cy;
    Eigen::MatrixXd jy;
    EXPECT_TRUE(problem.Evaluate(y, &value, &g, &cy, &jy));
    return Eigen::VectorXd::Constant(1, value);
  };
  EXPECT_TRUE(testing::MatricesNear(grad.transpose(), testing::CentralDifferences(cost, x), 1e-6));
  EXPECT_GT((grad - grad0).norm(), 1e-3 * grad.norm());  // the term is really in the gradient
}

INSTANTIATE_TEST_SUITE_P(
    Actuators, EnergyGradientTest,
    ::testing::Values(Case{"rate", ActuatorKind::kRate, 0.0, false},
                      Case{"rate_reduced", ActuatorKind::kRate, 0.0, true},
                      Case{"rate_lag", ActuatorKind::kRate, 0.05, false},
                      Case{"length", ActuatorKind::kLength, 0.0, false},
                      Case{"rate_tension", ActuatorKind::kRate, 0.0, false, 1e-3},
                      Case{"rate_reduced_tension", ActuatorKind::kRate, 0.0, true, 1e-3},
                      Case{"rate_lag_tension", ActuatorKind::kRate, 0.05, false, 1e-3}),
    [](const ::testing::TestParamInfo<Case>& info) { return std::string(info.param.name); });

TEST(EnergyEvaluatorTest, ModalPlantWithEveryModeEqualsThePhysicalModel) {
  // Keeping every mode is a similarity transform of the physical plant, and the directions are
  // projected exactly: J must agree with VibrationEnergy on the physical coordinates.
  const LinearModel model = testing::PaperLinearModel({0.4, 0.3, -0.2}, 2, 1e-4);
  const int N = model.num_cables();
  const double d_ref = model.feedthrough.cwiseAbs().mean();
  const Eigen::Vector4d length_rate(0.1, -0.2, 0.05, 0.15);
  VibrationWeights w;
  for (const ActuatorModel actuator :
       {ActuatorModel{}, ActuatorModel{ActuatorKind::kRate, 0.05}}) {
    EnergyEvaluator modal(model, ModalPlant(model, {}, 1.0 / d_ref), actuator, w, length_rate);
    const Eigen::MatrixXd k_hat = -15.0 * Eigen::MatrixXd::Identity(N, N);
    const Eigen::VectorXd K_L = Eigen::VectorXd::Constant(N, 8.0);
    double j_modal = 0.0;
    ASSERT_TRUE(modal.Evaluate(k_hat, K_L, &j_modal, nullptr, nullptr));
    const Gains physical{k_hat / d_ref, K_L};
    const double j_physical = VibrationEnergy(model, actuator, physical, w, length_rate);
    EXPECT_NEAR(j_modal, j_physical, 1e-8 * j_physical);
  }
}

}  // namespace
}  // namespace cdpm::detail

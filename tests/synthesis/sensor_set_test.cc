// The sensor sets of the synthesis (gains.h; docs/synthesis.md, "Sensor sets"): the closed loop
// with anchor-end tension and EE velocity feedback against a hand-assembled one, the modal plant's
// new rows against the physical plant, and the derivatives of every goal form (eigenvalue slots,
// min-vibration energy) with respect to the new gain blocks K_A and K_V by central differences.
#include <cmath>
#include <random>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "cdpm/design/closed_loop.h"
#include "cdpm/design/gain_synthesis.h"
#include "cdpm/design/vibration_energy.h"
#include "cdpm/runtime/input_error.h"
#include "energy_evaluator.h"
#include "first_order_plant.h"
#include "spectrum.h"
#include "support/finite_difference.h"
#include "support/matrix_compare.h"
#include "synthesis/synthesis_test_models.h"
#include "synthesis_problem.h"

namespace cdpm::detail {
namespace {

const SensorSet kAnchor{true, true, false};
const SensorSet kVelocity{true, false, true};
const SensorSet kAll{true, true, true};

// Physical gains with every block of `sensors` filled (random, fixed seed) around a damping
// decentralised tension gain g/d_ref.
Gains RandomGains(const LinearModel& model, const SensorSet& sensors, double g, unsigned seed) {
  const int N = model.num_cables();
  const double d_ref = model.feedthrough.cwiseAbs().mean();
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> noise(-1.0, 1.0);
  Gains gains;
  gains.K_T = (g / d_ref) * Eigen::MatrixXd::Identity(N, N);
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) gains.K_T(i, j) += 0.2 * std::abs(g) / d_ref * noise(random);
  gains.K_L = Eigen::VectorXd::Constant(N, 3.0);
  for (int i = 0; i < N; ++i) gains.K_L(i) += noise(random);
  if (sensors.anchor_tension) {
    gains.K_A = Eigen::MatrixXd::Zero(N, N);
    for (int i = 0; i < N; ++i)
      for (int j = 0; j < N; ++j) gains.K_A(i, j) = 0.1 * std::abs(g) / d_ref * noise(random);
  }
  if (sensors.ee_velocity) {
    gains.K_V = Eigen::MatrixXd::Zero(N, 3);
    for (int i = 0; i < N; ++i)
      for (int a = 0; a < 3; ++a) gains.K_V(i, a) = 0.3 * noise(random);
  }
  return gains;
}

TEST(SensorSetTest, ClosedLoopMatchesAHandAssembledOne) {
  // Rate, τ = 0: M Δẍ + C_d Δẋ + K Δx = B ΔL,
  //   ΔL̇ = −K_T (C Δx + D ΔL) − K_A (C_a Δx + D_a ΔL) − K_V Δẋ_EE − K_L ΔL,
  // written out from the LinearModel's matrices without first_order_plant.h.
  const LinearModel model = testing::PaperLinearModel({0.8, -0.4, 0.2}, 2, 1e-4);
  const int n = model.num_dofs(), N = model.num_cables();
  const Gains gains = RandomGains(model, kAll, -20.0, 7);
  const Eigen::MatrixXd minv = model.mass.llt().solve(Eigen::MatrixXd::Identity(n, n));
  Eigen::MatrixXd expected = Eigen::MatrixXd::Zero(2 * n + N, 2 * n + N);
  expected.block(0, n, n, n).setIdentity();
  expected.block(n, 0, n, n) = -minv * model.stiffness;
  expected.block(n, n, n, n) = -minv * model.damping;
  expected.block(n, 2 * n, n, N) = minv * model.input;
  expected.block(2 * n, 0, N, n) = -gains.K_T * model.output - gains.K_A * model.anchor_output;
  Eigen::MatrixXd velocity_rows = Eigen::MatrixXd::Zero(3, n);
  velocity_rows.middleCols(model.ee_dof, 3).setIdentity();
  expected.block(2 * n, n, N, n) = -gains.K_V * velocity_rows;
  expected.block(2 * n, 2 * n, N, N) =
      -gains.K_T * Eigen::MatrixXd(model.feedthrough.asDiagonal()) -
      gains.K_A * Eigen::MatrixXd(model.anchor_feedthrough.asDiagonal());
  expected.block(2 * n, 2 * n, N, N).diagonal() -= gains.K_L;
  const Eigen::MatrixXd actual = ClosedLoopMatrix(model, ActuatorModel{}, gains);
  EXPECT_TRUE(testing::MatricesNear(actual, expected, 1e-12));
  // The anchor rows are the first element's (a fixed anchor node): not the EE-end rows.
  EXPECT_GT((model.anchor_output - model.output).norm(), 1e-3 * model.output.norm());
  EXPECT_TRUE((model.anchor_feedthrough.array() < 0.0).all());
}

TEST(SensorSetTest, TensionOnlyGainsAreUnchangedByEmptyBlocks) {
  const LinearModel model = testing::PaperLinearModel({0.8, -0.4, 0.2}, 2, 1e-4);
  const Gains tension = RandomGains(model, SensorSet{}, -20.0, 3);
  Gains zero_blocks = tension;
  zero_blocks.K_A = Eigen::MatrixXd::Zero(4, 4);
  zero_blocks.K_V = Eigen::MatrixXd::Zero(4, 3);
  EXPECT_TRUE(testing::MatricesNear(ClosedLoopMatrix(model, ActuatorModel{}, zero_blocks),
                                    ClosedLoopMatrix(model, ActuatorModel{}, tension), 0.0));
  Gains wrong = tension;
  wrong.K_V = Eigen::MatrixXd::Zero(4, 2);
  EXPECT_THROW(ClosedLoopMatrix(model, ActuatorModel{}, wrong), InputError);
  LinearModel no_anchor = model;
  no_anchor.anchor_output.resize(0, 0);
  EXPECT_THROW(ClosedLoopMatrix(no_anchor, ActuatorModel{}, zero_blocks), InputError);
}

TEST(SensorSetTest, ModalPlantWithEveryModeHasThePhysicalSpectrum) {
  // Keeping every mode is a similarity transform: same closed-loop eigenvalues with the velocity
  // and anchor rows (and the plant units: K̂ = K · d_ref for tensions, K̂_V = K_V).
  const LinearModel model = testing::PaperLinearModel({0.8, -0.4, 0.2}, 2, 1e-4);
  const double d_ref = model.feedthrough.cwiseAbs().mean();
  for (const ActuatorModel actuator :
       {ActuatorModel{}, ActuatorModel{ActuatorKind::kRate, 0.03}, ActuatorModel{ActuatorKind::kLength, 0.0}}) {
    const bool rate = actuator.kind == ActuatorKind::kRate;
    Gains gains = RandomGains(model, kAll, rate ? -20.0 : -0.3, 11);
    if (!rate) gains.K_L.setZero();
    const FirstOrderPlant modal = ModalPlant(model, {}, 1.0 / d_ref, kAll);
    Eigen::MatrixXd k_hat = gains.Stacked() * d_ref;
    k_hat.rightCols(3) = gains.K_V;
    Eigen::MatrixXd a_modal;
    ASSERT_TRUE(AssembleClosedLoop(modal, actuator, k_hat, gains.K_L, &a_modal));
    Eigen::VectorXcd modal_lambda = a_modal.eigenvalues();
    Eigen::VectorXcd physical_lambda = ClosedLoopMatrix(model, actuator, gains).eigenvalues();
    auto sorted = [](Eigen::VectorXcd v) {
      std::sort(v.data(), v.data() + v.size(), [](std::complex<double> a, std::complex<double> b) {
        return a.real() != b.real() ? a.real() < b.real() : a.imag() < b.imag();
      });
      return v;
    };
    modal_lambda = sorted(modal_lambda);
    physical_lambda = sorted(physical_lambda);
    ASSERT_EQ(modal_lambda.size(), physical_lambda.size());
    const double scale = physical_lambda.cwiseAbs().maxCoeff();
    EXPECT_LT((modal_lambda - physical_lambda).cwiseAbs().maxCoeff(), 1e-8 * scale)
        << ActuatorKindName(actuator.kind);
  }
}

struct Case {
  const char* name;
  ActuatorKind kind;
  double lag;
  GainStructure structure;
  ProblemSpec::Epigraph epigraph;
  SensorSet sensors;
};
void PrintTo(const Case& c, std::ostream* out) { *out << c.name; }

class SensorGradientTest : public ::testing::TestWithParam<Case> {};

TEST_P(SensorGradientTest, SlotsMatchCentralDifferences) {
  const Case& c = GetParam();
  const LinearModel model = testing::PaperLinearModel({1.0, -0.6, 0.3}, 2, 1e-4);
  const double d_ref = model.feedthrough.cwiseAbs().mean();
  const ActuatorModel actuator{c.kind, c.lag};
  Spectrum spectrum(model, ModalPlant(model, {}, 1.0 / d_ref, c.sensors), actuator);
  GainLayout layout;
  layout.num_cables = model.num_cables();
  layout.structure = c.structure;
  layout.leak_free = c.kind == ActuatorKind::kRate;
  layout.anchor_tension = c.sensors.anchor_tension;
  layout.ee_velocity = c.sensors.ee_velocity;
  ProblemSpec spec;
  spec.epigraph = c.epigraph;
  spec.minimise_norm = c.epigraph == ProblemSpec::Epigraph::kNone;
  spec.damping_floor = 0.3;
  spec.decay_floor = 0.5;
  spec.participation_min = 0.05;
  SynthesisProblem problem(&spectrum, layout, spec);
  const bool rate = c.kind == ActuatorKind::kRate;
  Gains gains = RandomGains(model, c.sensors, rate ? -20.0 : -0.3, 42);
  Eigen::MatrixXd k_hat = gains.Stacked() * d_ref;
  if (c.sensors.ee_velocity) k_hat.rightCols(3) = gains.K_V;
  Eigen::VectorXd x(problem.num_variables());
  x.head(layout.num_gains()) = layout.Pack(k_hat, gains.K_L);
  if (c.epigraph != ProblemSpec::Epigraph::kNone) x(x.size() - 1) = 0.1;
  // The new blocks are variables: the layout has more than K_T and K_L.
  const int N = model.num_cables();
  const int tension_entries = c.structure == GainStructure::kFull ? N * N : N;
  EXPECT_EQ(layout.num_gains(), tension_entries * (c.sensors.anchor_tension ? 2 : 1) +
                                    (c.sensors.ee_velocity ? 3 * N : 0) + (rate ? N : 0));

  double f = NAN;
  Eigen::VectorXd grad_f, constraints;
  Eigen::MatrixXd jacobian;
  ASSERT_TRUE(problem.Evaluate(x, &f, &grad_f, &constraints, &jacobian));
  auto values = [&](const Eigen::VectorXd& y) {
    double fy = NAN;
    Eigen::VectorXd gy, cy;
    Eigen::MatrixXd jy;
    EXPECT_TRUE(problem.Evaluate(y, &fy, &gy, &cy, &jy));
    Eigen::VectorXd out(cy.size() + 1);
    out << fy, cy;
    return out;
  };
  const Eigen::MatrixXd fd = testing::CentralDifferences(values, x);
  EXPECT_TRUE(testing::MatricesNear(grad_f.transpose(), fd.row(0), 1e-6));
  int active_rows = 0, new_block_rows = 0;
  const int first_new = tension_entries;  // k: K_T's entries first, then K_A's and K_V's
  const int new_entries = layout.num_gains() - tension_entries - (rate ? N : 0);
  for (int r = 0; r < constraints.size(); ++r) {
    if (constraints(r) == -1.0 && jacobian.row(r).isZero()) continue;  // empty slot
    ++active_rows;
    const Eigen::RowVectorXd analytic = jacobian.row(r), numeric = fd.row(r + 1);
    EXPECT_LT((analytic - numeric).norm(), 1e-6 * analytic.norm() + 1e-7)
        << "constraint row " << r << "\nanalytic " << analytic << "\nfd       " << numeric;
    if (analytic.segment(first_new, new_entries).norm() > 1e-6 * analytic.norm()) ++new_block_rows;
  }
  EXPECT_GT(active_rows, 6);
  EXPECT_GT(new_block_rows, 0);  // the new blocks really move the eigenvalues
}

INSTANTIATE_TEST_SUITE_P(
    Cases, SensorGradientTest,
    ::testing::Values(
        Case{"RateAnchorMaxDamping", ActuatorKind::kRate, 0.0, GainStructure::kFull,
             ProblemSpec::Epigraph::kDamping, kAnchor},
        Case{"RateVelocityMaxDecay", ActuatorKind::kRate, 0.0, GainStructure::kFull,
             ProblemSpec::Epigraph::kDecay, kVelocity},
        Case{"RateLagAllMinNorm", ActuatorKind::kRate, 0.02, GainStructure::kFull,
             ProblemSpec::Epigraph::kNone, kAll},
        Case{"RateDiagonalAllMaxDamping", ActuatorKind::kRate, 0.0, GainStructure::kDiagonal,
             ProblemSpec::Epigraph::kDamping, kAll},
        Case{"LengthAllMaxDamping", ActuatorKind::kLength, 0.0, GainStructure::kFull,
             ProblemSpec::Epigraph::kDamping, kAll}),
    [](const ::testing::TestParamInfo<Case>& info) { return std::string(info.param.name); });

struct EnergyCase {
  const char* name;
  ActuatorKind kind;
  double lag;
  bool reduced;
};
void PrintTo(const EnergyCase& c, std::ostream* out) { *out << c.name; }

class SensorEnergyGradientTest : public ::testing::TestWithParam<EnergyCase> {};

TEST_P(SensorEnergyGradientTest, MatchesCentralDifferences) {
  const EnergyCase& c = GetParam();
  const LinearModel model = testing::PaperLinearModel({1.0, -0.6, 0.3}, 2, 1e-4);
  const int N = model.num_cables();
  const double d_ref = model.feedthrough.cwiseAbs().mean();
  const ActuatorModel actuator{c.kind, c.lag};
  const FirstOrderPlant plant = ModalPlant(
      model, c.reduced ? ModalSelection{40.0, 1e-2} : ModalSelection{}, 1.0 / d_ref, kAll);
  VibrationWeights w;
  w.rate = 0.2;
  w.offset = 0.8;
  w.impulse_y = 2.0;
  const Eigen::Vector4d length_rate(0.1, -0.2, 0.05, 0.15);
  EnergyEvaluator evaluator(model, plant, actuator, w, length_rate);
  const bool rate = c.kind == ActuatorKind::kRate;
  Gains gains = RandomGains(model, kAll, rate ? -20.0 : -0.3, 42);  // K_T: the tension-only test's
  if (!rate) gains.K_L.setZero();
  // J needs a strictly stable loop: smaller extra blocks than the spectrum test's.
  gains.K_A *= rate ? 0.2 : 0.02;
  gains.K_V *= rate ? 0.1 : 1e-3;  // length: [s], ΔL itself follows the velocity
  ASSERT_LT(AnalyzeClosedLoop(model, actuator, gains).spectral_abscissa, 0.0);
  Eigen::MatrixXd k_hat = gains.Stacked() * d_ref;
  k_hat.rightCols(3) = gains.K_V;
  const int m = static_cast<int>(k_hat.cols());
  ASSERT_EQ(m, 2 * N + 3);
  double j = 0.0;
  Eigen::MatrixXd dK = Eigen::MatrixXd::Constant(N, m, NAN);
  Eigen::VectorXd dK_L = Eigen::VectorXd::Constant(N, NAN);
  ASSERT_TRUE(evaluator.Evaluate(k_hat, gains.K_L, &j, &dK, &dK_L));
  ASSERT_GT(j, 0.0);
  Eigen::VectorXd x(N * m + N);
  x << Eigen::Map<const Eigen::VectorXd>(k_hat.data(), N * m), gains.K_L;
  auto cost = [&](const Eigen::VectorXd& y) {
    const Eigen::MatrixXd k = Eigen::Map<const Eigen::MatrixXd>(y.data(), N, m);
    double value = NAN;
    EXPECT_TRUE(evaluator.Evaluate(k, y.tail(N), &value, nullptr, nullptr));
    return Eigen::VectorXd::Constant(1, value);
  };
  // Steps on the scale of each block: the length actuator's K_V entries are ~1e-3 s, so the
  // default step floor of cbrt(eps)·1 would be a 0.6 % change of them (truncation, not the gradient).
  Eigen::VectorXd scale = Eigen::VectorXd::Ones(x.size());
  if (!rate) scale.segment(N * (m - 3), N * 3).setConstant(1e-3);
  const Eigen::MatrixXd fd = testing::CentralDifferences(cost, x, scale);
  Eigen::VectorXd analytic(N * m + N);
  analytic << Eigen::Map<const Eigen::VectorXd>(dK.data(), N * m), dK_L;
  if (!rate) analytic.tail(N).setZero();
  EXPECT_TRUE(testing::MatricesNear(analytic.transpose(), fd, 1e-6));
  EXPECT_GT(dK.rightCols(N + 3).norm(), 1e-6 * dK.norm());  // K_A and K_V matter to J
}

INSTANTIATE_TEST_SUITE_P(
    Actuators, SensorEnergyGradientTest,
    ::testing::Values(EnergyCase{"rate", ActuatorKind::kRate, 0.0, false},
                      EnergyCase{"rate_reduced", ActuatorKind::kRate, 0.0, true},
                      EnergyCase{"rate_lag", ActuatorKind::kRate, 0.05, false},
                      EnergyCase{"length", ActuatorKind::kLength, 0.0, false}),
    [](const ::testing::TestParamInfo<EnergyCase>& info) { return std::string(info.param.name); });

TEST(SensorSetTest, SensorListNamesRoundTrip) {
  for (const SensorSet set : {SensorSet{}, kAnchor, kVelocity, kAll}) {
    EXPECT_EQ(SensorSetFromList(set.ListName()), set) << set.ListName();
  }
  EXPECT_EQ(SensorSetFromList("ee-velocity,ee-tension"), kVelocity);
  EXPECT_THROW(SensorSetFromList("anchor-tension"), InputError);        // no EE tensions
  EXPECT_THROW(SensorSetFromList("ee-tension,ee-tension"), InputError);  // twice
  EXPECT_THROW(SensorSetFromList("ee-tension,imu"), InputError);
  EXPECT_THROW(SensorSetFromList(""), InputError);
}

}  // namespace
}  // namespace cdpm::detail

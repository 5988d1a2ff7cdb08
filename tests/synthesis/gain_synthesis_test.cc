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
class IffTest : public ::testing::TestWithParam<SolverBackend> {};

TEST_P(IffTest, MaxDampingMatchesPreumontClosedForm) {
  const Eigen::Vector3d omega(1.0, 2.0, 3.5);  // ω_a [rad/s]
  const double ratio = 1.5;                     // Ω_a / ω_a
  const Eigen::Vector3d big_omega = ratio * omega;
  const LinearModel model = testing::IffModel(big_omega, omega);
  SynthesisOptions options;
  options.solver = GetParam();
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
  EXPECT_NEAR(result.figures.min_ee_damping, zeta_star, 1e-6) << result.message;
  for (int a = 0; a < 3; ++a) {
    const double g_star = big_omega(a) * std::sqrt(ratio);
    // ζ(g) is flat at its maximum (ζ* − ζ ∝ (g − g*)²), so g is determined to ~sqrt(1e-6).
    EXPECT_NEAR(-result.gains.K_T(a, a), g_star, 2e-3 * g_star) << "axis " << a;
    EXPECT_EQ(result.gains.K_L(a), 0.0);
  }
  EXPECT_TRUE(result.figures.stable);
}

INSTANTIATE_TEST_SUITE_P(Backends, IffTest,
                         ::testing::Values(SolverBackend::kIpopt, SolverBackend::kNlopt));

}  // namespace
}  // namespace cdpm

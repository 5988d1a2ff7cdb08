// Synthesis on rigid-platform robots (docs/model.md §9, issue 14 §6–7):
// - the closed-loop figures a platform design records, recomputed by a separate code path (the
//   closed-loop matrix assembled here from M, C_d, K, B, C, D and the gains, Eigen's own
//   EigenSolver, the platform's kinetic-energy participation computed here);
// - the point-mass limit: a platform with every attachment at G and a tiny inertia gives the
//   point-mass robot's linear model (its rotation exactly decoupled) and so its gains;
// - a schedule along a trajectory with orientation records the orientation per sample;
// - what a platform design refuses (one line each).
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <string>

#include "cdpm/design/closed_loop.h"
#include "cdpm/design/gain_synthesis.h"
#include "cdpm/design/nominal_model.h"
#include "cdpm/design/schedule_synthesis.h"
#include "cdpm/design/trajectory_target.h"
#include "cdpm/runtime/input_error.h"
#include "model/platform_test_util.h"

namespace cdpm {
namespace {

struct IndependentFigures {
  double min_ee_damping = 1.0;
  double spectral_abscissa = -INFINITY;
  int ee_modes = 0;
};

// Rate actuator, τ = 0, s = [Δx; Δẋ; ΔL]: M Δẍ + C_d Δẋ + K Δx = B ΔL and
// ΔL̇ = −K_T (C Δx + D ΔL) − K_L ΔL; ζ = −Re λ/|λ| over the modes whose platform kinetic energy
// v_pᴴ W v_p is at least π_min of v_pᴴ W v_p + Σ_j m_j |v_j|² (model.md §9).
IndependentFigures Recompute(const LinearModel& m, const Eigen::MatrixXd& K_T, const Eigen::VectorXd& K_L,
                             double participation_min) {
  const int n = m.num_dofs(), N = m.num_cables();
  const Eigen::MatrixXd Minv = m.mass.inverse();
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2 * n + N, 2 * n + N);
  A.block(0, n, n, n).setIdentity();
  A.block(n, 0, n, n) = -Minv * m.stiffness;
  A.block(n, n, n, n) = -Minv * m.damping;
  A.block(n, 2 * n, n, N) = Minv * m.input;
  A.block(2 * n, 0, N, n) = -K_T * m.output;
  A.block(2 * n, 2 * n, N, N) = -K_T * m.feedthrough.asDiagonal();
  A.block(2 * n, 2 * n, N, N).diagonal() -= K_L;
  const Eigen::EigenSolver<Eigen::MatrixXd> eig(A);
  EXPECT_EQ(eig.info(), Eigen::Success);
  IndependentFigures f;
  for (int k = 0; k < A.rows(); ++k) {
    const std::complex<double> lambda = eig.eigenvalues()(k);
    f.spectral_abscissa = std::max(f.spectral_abscissa, lambda.real());
    const Eigen::VectorXcd v = eig.eigenvectors().col(k).head(n);
    if (v.norm() <= 1e-9 * eig.eigenvectors().col(k).norm()) continue;  // a winch-only mode
    const Eigen::VectorXcd p = v.segment(m.ee_dof, 6);
    const double platform = (p.adjoint() * m.ee_weight * p)(0, 0).real();
    double cables = 0.0;
    for (int j = 0; j < n; ++j) cables += m.participation_weight(j) * std::norm(v(j));
    if (platform < participation_min * (platform + cables)) continue;
    ++f.ee_modes;
    const double zeta = lambda.real() < 0 && lambda.imag() == 0 ? 1.0 : -lambda.real() / std::abs(lambda);
    f.min_ee_damping = std::min(f.min_ee_damping, zeta);
  }
  return f;
}

RobotDescription SixCablePlatform() { return testing::PlatformLayout(0); }

// A slow vertical line under the six-cable layout, turning the platform by 0.08 rad about z.
Trajectory TurningLine(const RobotDescription& robot) {
  return Trajectory::Line({0.2, 0.1, 3.6}, {-0.1, 0.2, 4.2}, 4.0)
      .WithOrientationWaypoints({0.0, 4.0}, {robot.platform->orientation,
                                             robot.platform->orientation + Eigen::Vector3d(0, 0, 0.08)});
}

TEST(PlatformSynthesis, RecordedFiguresAgreeWithAnIndependentClosedLoop) {
  const RobotDescription robot = SixCablePlatform();
  DesignOptions options;
  options.samples = 4;
  options.threads = 2;
  options.derive_participation_min = options.derive_decay_min = true;
  const Trajectory path = TurningLine(robot);
  const ScheduleDesign design = DesignSchedule(robot, path, options);
  ASSERT_TRUE(design.ok()) << design.failures.front();
  const NominalModel model(robot);
  const double pi_min = design.schedule.design->participation_min;
  for (const ScheduleSample& sample : design.schedule.samples) {
    // A fresh IK and linearisation at the trajectory's pose.
    const NominalPoint fresh = model.Compute(TrajectoryTarget(path, sample.s, robot), IkMethod::kSag,
                                             {design.structural_alpha, design.structural_beta}, "fresh");
    EXPECT_LE((fresh.equilibrium.L - sample.lengths).cwiseAbs().maxCoeff(), 1e-9) << sample.s;
    const IndependentFigures f = Recompute(fresh.linear, sample.K_T, sample.K_L, pi_min);
    EXPECT_GT(f.ee_modes, 0) << sample.s;
    EXPECT_NEAR(f.min_ee_damping, sample.min_ee_damping, 1e-6) << sample.s;
    EXPECT_NEAR(f.spectral_abscissa, sample.spectral_abscissa, 1e-6 * std::max(1.0, std::abs(f.spectral_abscissa)))
        << sample.s;
    EXPECT_LT(f.spectral_abscissa, 0.0) << sample.s;
    // The schedule records the pose it was designed at.
    ASSERT_EQ(sample.ee_orientation.size(), 3);
    const OrientationPoint o = path.EvaluateOrientation(sample.s, robot.platform->orientation);
    EXPECT_LE((RotationFromVector(sample.ee_orientation) - o.rotation).cwiseAbs().maxCoeff(), 1e-9) << sample.s;
    EXPECT_LE((sample.ee_position - path.Evaluate(sample.s).position).norm(), 1e-9) << sample.s;
  }
}

// The version-1 paper robot and the same robot as a platform with every b_i = 0 and I_G = 1e-6 I
// (allowed in code, refused in files): the platform's rotation has no stiffness, input or output
// and no inertial coupling, and the rest of its linear model is the point mass's, so the synthesis
// on it (the rotation left out, as it must be: a neutral dof is never strictly stable) gives the
// point mass's gains.
TEST(PlatformSynthesis, PointMassLimitGivesThePointMassGains) {
  const RobotDescription v1 = PaperRobot();
  RobotDescription v2 = v1;
  RigidPlatform platform;
  platform.attachments.assign(4, Eigen::Vector3d::Zero());
  platform.inertia = 1e-6 * Eigen::Matrix3d::Identity();
  v2.platform = platform;
  const StructuralDamping damping{0.0, kAssumedStructuralBeta};
  NominalTarget target;
  target.position = {0.6, -0.4, 0.2};
  target.acceleration = {-0.3, 0.2, 0.0};
  const NominalPoint one = NominalModel(v1).Compute(target, IkMethod::kSag, damping, "v1");
  const NominalPoint two = NominalModel(v2).Compute(target, IkMethod::kSag, damping, "v2");
  const LinearModel& a = one.linear;
  const LinearModel& b = two.linear;
  const int P = b.ee_dof, n = a.num_dofs();  // the point mass: P + 3 dofs
  ASSERT_EQ(P + 3, n);
  ASSERT_EQ(b.num_dofs(), n + 3);
  EXPECT_EQ(b.stiffness.middleRows(P + 3, 3).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(b.stiffness.middleCols(P + 3, 3).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(b.input.middleRows(P + 3, 3).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(b.output.middleCols(P + 3, 3).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(b.mass.block(0, P + 3, n, 3).cwiseAbs().maxCoeff(), 0.0);
  LinearModel reduced = a;  // b without its rotation, in the point mass's form
  reduced.mass = b.mass.topLeftCorner(n, n);
  reduced.stiffness = b.stiffness.topLeftCorner(n, n);
  reduced.damping = b.damping.topLeftCorner(n, n);
  reduced.input = b.input.topRows(n);
  reduced.output = b.output.leftCols(n);
  reduced.feedthrough = b.feedthrough;
  reduced.participation_weight = b.participation_weight.head(n);
  reduced.participation_weight.tail<3>() = b.ee_weight.diagonal().head<3>();
  // Relative (Frobenius) agreement: the two IKs stop within 1e-9 m of each other.
  EXPECT_TRUE(testing::MatricesNear(reduced.stiffness, a.stiffness, 1e-8));
  EXPECT_TRUE(testing::MatricesNear(reduced.damping, a.damping, 1e-8));
  EXPECT_TRUE(testing::MatricesNear(reduced.mass, a.mass, 1e-10));
  EXPECT_TRUE(testing::MatricesNear(reduced.input, a.input, 1e-8));
  EXPECT_TRUE(testing::MatricesNear(reduced.output, a.output, 1e-8));
  EXPECT_TRUE(testing::MatricesNear(reduced.feedthrough, a.feedthrough, 1e-8));
  EXPECT_TRUE(testing::MatricesNear(reduced.participation_weight, a.participation_weight, 1e-10));
  EXPECT_LE((two.equilibrium.L - one.equilibrium.L).cwiseAbs().maxCoeff(), 1e-9);

  const SynthesisOptions options;
  const SynthesisResult gains_one = SynthesizeGains(a, ActuatorModel{}, options);
  ASSERT_EQ(gains_one.status, SynthesisStatus::kConverged) << gains_one.message;
  // The point mass's gains on the platform limit: the same closed loop.
  const ClosedLoopFigures same = AnalyzeClosedLoop(reduced, ActuatorModel{}, gains_one.gains, options.participation_min);
  EXPECT_NEAR(same.min_ee_damping, gains_one.figures.min_ee_damping, 1e-8);
  EXPECT_NEAR(same.spectral_abscissa, gains_one.figures.spectral_abscissa, 1e-8);
  EXPECT_EQ(same.num_ee_modes, gains_one.figures.num_ee_modes);
  // The same gains where the synthesis is a function of the model: the baseline's scan, and the
  // smooth min-effort goal (min |K| s.t. min EE zeta >= 0.5; measured: K_T 2.8e-5 apart, relative,
  // the optimiser's tolerance). The max-damping goal's result is not: its non-smooth optimum moves
  // with 1e-12 changes of the model (a 3e-12 relative change of K alone moves the point mass's own
  // result from min EE zeta 0.717 to 0.760), so only its closed loop is compared (above).
  const SynthesisResult base_one = ScanDecentralizedGain(a, ActuatorModel{}, options, 1.0);
  const SynthesisResult base_two = ScanDecentralizedGain(reduced, ActuatorModel{}, options, 1.0);
  EXPECT_TRUE(testing::MatricesNear(base_two.gains.K_T, base_one.gains.K_T, 1e-9));
  SynthesisOptions effort = options;
  effort.goal = SynthesisGoal::kMinEffort;
  effort.damping_target = 0.5;
  const SynthesisResult e_one = SynthesizeGains(a, ActuatorModel{}, effort);
  const SynthesisResult e_two = SynthesizeGains(reduced, ActuatorModel{}, effort);
  ASSERT_EQ(e_one.status, SynthesisStatus::kConverged) << e_one.message;
  ASSERT_EQ(e_two.status, SynthesisStatus::kConverged) << e_two.message;
  EXPECT_TRUE(testing::MatricesNear(e_two.gains.K_T, e_one.gains.K_T, 1e-4));
  EXPECT_TRUE(testing::MatricesNear(e_two.gains.K_L, e_one.gains.K_L, 1e-4));
  EXPECT_NEAR(e_two.figures.min_ee_damping, e_one.figures.min_ee_damping, 1e-6);
}

TEST(PlatformSynthesis, RefusesWhatItCannotDesignInOneLine) {
  const RobotDescription robot = SixCablePlatform();
  DesignOptions options;
  options.samples = 2;
  options.synthesis.sensors.anchor_tension = true;
  try {
    DesignSchedule(robot, TurningLine(robot), options);
    FAIL() << "anchor-tension accepted on a platform";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    EXPECT_NE(what.find("design.sensors = ee-tension,anchor-tension: a rigid platform"), std::string::npos) << what;
  }
  // An orientation on a point mass's trajectory.
  try {
    DesignSchedule(PaperRobot(), TurningLine(robot), DesignOptions{});
    FAIL() << "an orientation accepted for a point mass";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    EXPECT_NE(what.find("trajectory.orientation: the robot has a point-mass EE (version 1)"), std::string::npos)
        << what;
  }
}

}  // namespace
}  // namespace cdpm

// The workspace synthesis (docs/model.md §10): the acceleration sensitivities (lengths, EE- and
// anchor-end tensions) against central differences of the sag IK itself, the comb tree's
// determinism across thread counts, infeasible nodes recorded with the reason, and the written
// file loading in the runtime.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <string>

#include "cdpm/design/fe_model.h"
#include "cdpm/design/nominal_point.h"
#include "cdpm/design/workspace_synthesis.h"
#include "cdpm/runtime/workspace_schedule.h"
#include "cdpm/runtime/input_error.h"
#include "support/finite_difference.h"

namespace cdpm {
namespace {

// The relative norm ‖a − b‖ / max(‖b‖, floor).
double RelativeError(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, double floor) {
  return (a - b).norm() / std::max(b.norm(), floor);
}

// L_a and T_a of AccelerationSensitivity against central differences of ComputeNominalPoint in a
// (the full sag IK with the d'Alembert force −m a, docs/model.md §3), at points across the paper
// workspace, both at a = 0 and at a non-zero acceleration.
TEST(WorkspaceSynthesis, AccelerationSensitivityMatchesFiniteDifferencesOfTheSagIk) {
  const FeModel model(PaperRobot());
  const StructuralDamping damping{0.0, 1e-5};
  const Eigen::Vector3d points[] = {{0.0, 0.0, 0.0}, {3.0, -2.0, -1.5}, {-4.0, 3.0, 0.5}};
  for (const Eigen::Vector3d& p : points) {
    for (const Eigen::Vector3d& a0 : {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.4, -0.3, 0.2)}) {
      const NominalPoint at = ComputeNominalPoint(model, p, a0, IkMethod::kSag, damping, "test");
      Eigen::MatrixXd L_a = Eigen::MatrixXd::Constant(4, 3, NAN), T_a = L_a, A_a = L_a;
      AccelerationSensitivity(model, at, &L_a, &T_a, &A_a);
      const auto lengths = [&](const Eigen::VectorXd& a) -> Eigen::VectorXd {
        return ComputeNominalPoint(model, p, a, IkMethod::kSag, damping, "fd").equilibrium.L;
      };
      const auto tensions = [&](const Eigen::VectorXd& a) -> Eigen::VectorXd {
        return ComputeNominalPoint(model, p, a, IkMethod::kSag, damping, "fd").equilibrium.tension_ee_end;
      };
      const auto anchor_tensions = [&](const Eigen::VectorXd& a) -> Eigen::VectorXd {
        return ComputeNominalPoint(model, p, a, IkMethod::kSag, damping, "fd").equilibrium.tension_anchor_end;
      };
      const Eigen::MatrixXd fd_L = testing::CentralDifferences(lengths, a0);
      const Eigen::MatrixXd fd_T = testing::CentralDifferences(tensions, a0);
      const Eigen::MatrixXd fd_A = testing::CentralDifferences(anchor_tensions, a0);
      EXPECT_LT(RelativeError(L_a, fd_L, 1e-9), 1e-4) << "p = " << p.transpose() << ", a = " << a0.transpose()
                                                      << "\nanalytic\n" << L_a << "\nfd\n" << fd_L;
      EXPECT_LT(RelativeError(T_a, fd_T, 1e-6), 1e-4) << "p = " << p.transpose() << ", a = " << a0.transpose()
                                                      << "\nanalytic\n" << T_a << "\nfd\n" << fd_T;
      // The anchor-end tensions (the anchor-tension sensor's T_a,ref sensitivity).
      EXPECT_LT(RelativeError(A_a, fd_A, 1e-6), 1e-4) << "p = " << p.transpose() << ", a = " << a0.transpose()
                                                      << "\nanalytic\n" << A_a << "\nfd\n" << fd_A;
      // The EE force balance: Σ T_a,i u_i ≈ m I would hold for massless cables; here the sag
      // changes the directions too, so only the vertical column is checked for sign and size.
      EXPECT_GT(T_a.col(2).sum(), 0.0);
    }
  }
}

WorkspaceDesignOptions TinyOptions(int threads) {
  WorkspaceDesignOptions options;
  options.axes = {{UniformAxis(-1.0, 1.0, 3), UniformAxis(-1.0, 1.0, 2), UniformAxis(-0.5, 0.0, 2)}};
  options.design.threads = threads;
  options.design.date = "2026-12-12T09:52:59Z";
  return options;
}

RobotDescription SmallRobot() {
  RobotDescription robot = PaperRobot();
  robot.elements_per_cable = 2;  // small models: the test runs in seconds
  return robot;
}

TEST(WorkspaceSynthesis, IdenticalFilesForOneAndTwoThreads) {
  const WorkspaceDesign one = DesignWorkspaceSchedule(SmallRobot(), TinyOptions(1));
  const WorkspaceDesign two = DesignWorkspaceSchedule(SmallRobot(), TinyOptions(2));
  ASSERT_TRUE(one.ok()) << one.failures.front();
  const std::string text = WorkspaceScheduleToJson(WorkspaceSchedule::FromData(one.schedule));
  EXPECT_EQ(text, WorkspaceScheduleToJson(WorkspaceSchedule::FromData(two.schedule)));
  // Every node feasible and meeting the default goal's constraints, recomputed by the synthesis.
  const WorkspaceSchedule loaded = ParseWorkspaceSchedule(text);
  EXPECT_EQ(loaded.num_feasible_nodes(), 12);
  for (const WorkspaceNode& node : loaded.data().nodes) {
    EXPECT_LT(node.spectral_abscissa, 0.0);
    EXPECT_GT(node.min_ee_damping, 0.0);
  }
  ASSERT_TRUE(loaded.data().design.has_value());
  EXPECT_EQ(loaded.data().design->warm_start, "sweep");
}

// issue 11 §3: every goal; the min-vibration goal designs a region too. Its nodes sit on the goal's
// ζ floor (0.3, the CLI's default for it) instead of the max-damping optimum, which shows the goal
// was used, and the record says how the nodes were kept together (vibration_continuity).
TEST(WorkspaceSynthesis, MinVibrationGoalDesignsARegion) {
  WorkspaceDesignOptions options = TinyOptions(2);
  SynthesisOptions& synthesis = options.design.synthesis;
  synthesis.goal = SynthesisGoal::kMinVibration;
  synthesis.damping_target = kMinVibrationDampingFloor;
  synthesis.vibration_continuity = 100.0;  // the CLI's default for schedules
  const WorkspaceDesign design = DesignWorkspaceSchedule(SmallRobot(), options);
  ASSERT_TRUE(design.ok()) << design.failures.front();
  EXPECT_EQ(design.between_nodes.failing, 0) << design.between_nodes.first_failing;
  const WorkspaceDesign damping = DesignWorkspaceSchedule(SmallRobot(), TinyOptions(2));
  for (std::size_t i = 0; i < design.schedule.nodes.size(); ++i) {
    const WorkspaceNode& node = design.schedule.nodes[i];
    ASSERT_TRUE(node.feasible) << i;
    EXPECT_GE(node.min_ee_damping, kMinVibrationDampingFloor * (1 - 1e-6)) << i;
    EXPECT_LT(node.min_ee_damping, damping.schedule.nodes[i].min_ee_damping - 0.1) << i;
    EXPECT_GE(node.min_ee_decay, synthesis.decay_min) << i;
    EXPECT_LT(node.spectral_abscissa, 0.0) << i;
  }
  const ScheduleProvenance& provenance = design.schedule.provenance;
  EXPECT_EQ(provenance.goal, "min-vibration");
  ASSERT_EQ(provenance.extras.count("vibration_continuity"), 1u);
  EXPECT_EQ(provenance.extras.at("vibration_continuity"), "100");
  EXPECT_EQ(damping.schedule.provenance.extras.count("vibration_continuity"), 0u);
}

TEST(WorkspaceSynthesis, UnreachableNodesAreRecordedWithTheReason) {
  WorkspaceDesignOptions options = TinyOptions(2);
  // z = 9.9 m is 0.1 m below the anchors' plane: the cables cannot hold the EE there.
  options.axes = {{UniformAxis(-1.0, 1.0, 2), UniformAxis(-1.0, 1.0, 2), std::vector<double>{0.0, 9.9}}};
  const WorkspaceDesign design = DesignWorkspaceSchedule(SmallRobot(), options);
  int infeasible = 0;
  for (const WorkspaceNode& node : design.schedule.nodes) {
    if (node.feasible) continue;
    ++infeasible;
    EXPECT_NE(node.reason.find("node"), std::string::npos) << node.reason;
    EXPECT_EQ(node.ee_position.z(), 9.9);
  }
  EXPECT_EQ(infeasible, 4);
  EXPECT_NO_THROW(WorkspaceSchedule::FromData(design.schedule));
}

TEST(WorkspaceSynthesis, OptionsAreValidatedNamingTheField) {
  WorkspaceDesignOptions options = TinyOptions(1);
  options.axes[1] = {0.0, 0.0};
  try {
    DesignWorkspaceSchedule(SmallRobot(), options);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "workspace.axes.y[1] = 0: must be finite and strictly increasing");
  }
}

}  // namespace
}  // namespace cdpm

namespace cdpm {
namespace {

// docs/model.md §10's accuracy: the interpolated nominal lengths against a fresh sag IK at the
// cell centres (the worst place for a tensor-product interpolant) of the paper case's region
// [−5, 5] × [−4, 4] × [−3, 1] m. Measured (printed): the cubic L₀ meets 0.1 mm at 0.5 m spacing
// (not at 1 m), the trilinear one does not at 0.5 m.
double CellCentreError(const FeModel& model, double spacing, WorkspaceInterpolation method) {
  const StructuralDamping damping{0.0, 1e-5};
  WorkspaceScheduleData data;
  data.robot = model.robot();
  data.axes = {{UniformAxis(-5, 5, static_cast<int>(std::lround(10 / spacing)) + 1),
                UniformAxis(-4, 4, static_cast<int>(std::lround(8 / spacing)) + 1),
                UniformAxis(-3, 1, static_cast<int>(std::lround(4 / spacing)) + 1)}};
  data.nominal_interpolation = method;
  const int n = model.num_cables();
  for (const double z : data.axes[2]) {
    for (const double y : data.axes[1]) {
      for (const double x : data.axes[0]) {
        WorkspaceNode node;
        node.feasible = true;
        node.ee_position = Eigen::Vector3d(x, y, z);
        const NominalPoint at =
            ComputeNominalPoint(model, node.ee_position, Eigen::Vector3d::Zero(), IkMethod::kSag, damping, "node");
        node.lengths = at.equilibrium.L;
        node.tensions_ref = at.equilibrium.tension_ee_end;
        node.lengths_acc = node.tensions_acc = Eigen::MatrixXd::Zero(n, 3);
        node.K_T = Eigen::MatrixXd::Zero(n, n);
        node.K_L = Eigen::VectorXd::Ones(n);
        data.nodes.push_back(node);
      }
    }
  }
  const WorkspaceSchedule schedule = WorkspaceSchedule::FromData(data);
  WorkspaceEvaluation out(schedule);
  double worst = 0.0;
  for (std::size_t k = 0; k + 1 < data.axes[2].size(); ++k) {
    for (std::size_t j = 0; j + 1 < data.axes[1].size(); ++j) {
      for (std::size_t i = 0; i + 1 < data.axes[0].size(); ++i) {
        const Eigen::Vector3d p(0.5 * (data.axes[0][i] + data.axes[0][i + 1]),
                                0.5 * (data.axes[1][j] + data.axes[1][j + 1]),
                                0.5 * (data.axes[2][k] + data.axes[2][k + 1]));
        EvaluateWorkspace(schedule, p, Eigen::Vector3d::Zero(), &out, kWorkspaceLengths);
        const NominalPoint fresh =
            ComputeNominalPoint(model, p, Eigen::Vector3d::Zero(), IkMethod::kSag, damping, "centre");
        worst = std::max(worst, (out.lengths - fresh.equilibrium.L).cwiseAbs().maxCoeff());
      }
    }
  }
  return worst;
}

TEST(WorkspaceSynthesis, CubicNominalLengthsMeetATenthOfAMillimetreAtHalfAMetreSpacing) {
  const FeModel model(PaperRobot());
  const double cubic_2 = CellCentreError(model, 2.0, WorkspaceInterpolation::kCubic);
  const double cubic_1 = CellCentreError(model, 1.0, WorkspaceInterpolation::kCubic);
  const double cubic_05 = CellCentreError(model, 0.5, WorkspaceInterpolation::kCubic);
  const double linear_05 = CellCentreError(model, 0.5, WorkspaceInterpolation::kLinear);
  std::printf("max |L_interp - L_sagIK| at cell centres: cubic h = 2 m: %.3e m, 1 m: %.3e m, 0.5 m: %.3e m; "
              "trilinear h = 0.5 m: %.3e m\n", cubic_2, cubic_1, cubic_05, linear_05);
  EXPECT_LT(cubic_05, 1e-4);
  EXPECT_GT(linear_05, 1e-4);  // the reason for the cubic scheme
  EXPECT_GT(cubic_1, 1e-4);    // 1 m is not enough: the spacing is a measured choice
  // O(h³): halving the spacing divides the error by about 8 (at least 5 here).
  EXPECT_GT(cubic_1 / cubic_05, 5.0);
}

}  // namespace
}  // namespace cdpm

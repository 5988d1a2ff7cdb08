// The workspace synthesis (docs/model.md §10): the acceleration sensitivities against central
// differences of the sag IK itself, the comb tree's determinism across thread counts, infeasible
// nodes recorded with the reason, and the written file loading in the runtime.
#include <gtest/gtest.h>

#include <Eigen/Dense>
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
      Eigen::MatrixXd L_a = Eigen::MatrixXd::Constant(4, 3, NAN), T_a = L_a;
      AccelerationSensitivity(model, at, &L_a, &T_a);
      const auto lengths = [&](const Eigen::VectorXd& a) -> Eigen::VectorXd {
        return ComputeNominalPoint(model, p, a, IkMethod::kSag, damping, "fd").equilibrium.L;
      };
      const auto tensions = [&](const Eigen::VectorXd& a) -> Eigen::VectorXd {
        return ComputeNominalPoint(model, p, a, IkMethod::kSag, damping, "fd").equilibrium.tension_ee_end;
      };
      const Eigen::MatrixXd fd_L = testing::CentralDifferences(lengths, a0);
      const Eigen::MatrixXd fd_T = testing::CentralDifferences(tensions, a0);
      EXPECT_LT(RelativeError(L_a, fd_L, 1e-9), 1e-4) << "p = " << p.transpose() << ", a = " << a0.transpose()
                                                      << "\nanalytic\n" << L_a << "\nfd\n" << fd_L;
      EXPECT_LT(RelativeError(T_a, fd_T, 1e-6), 1e-4) << "p = " << p.transpose() << ", a = " << a0.transpose()
                                                      << "\nanalytic\n" << T_a << "\nfd\n" << fd_T;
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

// The stored paper-case workspace schedule (schedules/paper-workspace.json, `make schedules`) is
// still valid for the current code: designed for the current paper robot on the default region
// and grids (SetPaperWorkspaceDefault), every feasible node on the floors (ζ ≥ 0.7,
// σ ≥ 0.5 1/s with the max-damping goal; docs/model.md §10), and its recorded lengths and figures
// reproduced from scratch (fresh sag IK, linearisation, AnalyzeClosedLoop). Between the nodes the
// schedule is checked by tests/validation/stored_workspace_validation_test.cc.
#include <gtest/gtest.h>

#include <string>

#include "cdpm/design/closed_loop.h"
#include "cdpm/design/fe_model.h"
#include "cdpm/design/inverse_kinematics.h"
#include "cdpm/design/nominal_point.h"
#include "cdpm/design/workspace_synthesis.h"
#include "cdpm/runtime/workspace_schedule.h"

namespace cdpm {
namespace {

const std::string kStored = std::string(CDPM_SOURCE_DIR) + "/schedules/paper-workspace.json";

TEST(StoredWorkspaceSchedule, IsTheDefaultRegionForTheCurrentPaperRobot) {
  const WorkspaceSchedule schedule = LoadWorkspaceSchedule(kStored);
  EXPECT_EQ(schedule.fingerprint(), RobotFingerprint(PaperRobot()))
      << "the paper robot changed: regenerate with `make schedules`";
  WorkspaceDesignOptions defaults;
  SetPaperWorkspaceDefault(&defaults);
  ASSERT_TRUE(schedule.has_nominal_grid());
  for (int d = 0; d < 3; ++d) {
    EXPECT_EQ(schedule.axis(d), defaults.axes[static_cast<std::size_t>(d)]) << d;
    EXPECT_EQ(schedule.nominal_axis(d), defaults.nominal_axes[static_cast<std::size_t>(d)]) << d;
  }
  EXPECT_EQ(schedule.data().provenance.goal, "max-damping");
  EXPECT_EQ(schedule.actuator(), ActuatorKind::kRate);
  EXPECT_EQ(schedule.data().nominal_interpolation, WorkspaceInterpolation::kCubic);
}

TEST(StoredWorkspaceSchedule, NodesMeetTheFloorsAndReproduceTheirFigures) {
  const WorkspaceSchedule schedule = LoadWorkspaceSchedule(kStored);
  const WorkspaceScheduleData& data = schedule.data();
  ASSERT_TRUE(data.design.has_value());
  const FeModel model(data.robot);
  ASSERT_EQ(model.elements_per_cable(), data.provenance.elements_per_cable);
  const StructuralDamping damping{data.provenance.structural_alpha, data.provenance.structural_beta};
  const ActuatorModel actuator{data.actuator, data.winch_lag};
  int feasible = 0;
  for (int index = 0; index < schedule.num_nodes(); ++index) {
    const WorkspaceNode& node = data.nodes[index];
    if (!node.feasible) continue;
    ++feasible;
    EXPECT_GE(node.min_ee_damping, 0.7) << index;
    EXPECT_GE(node.min_ee_decay, 0.5) << index;
    const NominalPoint fresh = ComputeNominalPoint(model, node.ee_position, Eigen::Vector3d::Zero(), IkMethod::kSag,
                                                   damping, "node " + std::to_string(index));
    EXPECT_LT((fresh.equilibrium.L - node.lengths).cwiseAbs().maxCoeff(), 1e-9) << index;
    EXPECT_LT((fresh.equilibrium.tension_ee_end - node.tensions_ref).cwiseAbs().maxCoeff(), 1e-6) << index;
    const ClosedLoopFigures f =
        AnalyzeClosedLoop(fresh.linear, actuator, Gains{node.K_T, node.K_L}, data.design->participation_min);
    EXPECT_TRUE(f.stable) << index;
    EXPECT_NEAR(f.min_ee_damping, node.min_ee_damping, 1e-6) << index;
    EXPECT_NEAR(f.spectral_abscissa, node.spectral_abscissa, 1e-6 * std::max(1.0, std::abs(node.spectral_abscissa)))
        << index;
  }
  EXPECT_GT(feasible, 0);
}

// Every 5th node of the nominal grid: the stored L₀ is the current sag IK's.
TEST(StoredWorkspaceSchedule, NominalGridLengthsAreTheCurrentSagIk) {
  const WorkspaceSchedule schedule = LoadWorkspaceSchedule(kStored);
  ASSERT_TRUE(schedule.has_nominal_grid());
  const WorkspaceNominalGrid& grid = *schedule.data().nominal_grid;
  const FeModel model(schedule.data().robot);
  const int mx = static_cast<int>(grid.axes[0].size()), my = static_cast<int>(grid.axes[1].size());
  int checked = 0;
  for (std::size_t index = 0; index < grid.lengths.size(); index += 5) {
    if (grid.lengths[index].size() == 0) continue;
    const int at = static_cast<int>(index);
    const Eigen::Vector3d p(grid.axes[0][at % mx], grid.axes[1][(at / mx) % my], grid.axes[2][at / (mx * my)]);
    const Equilibrium eq = SolveInverseKinematics(model, p, Eigen::Vector3d::Zero(), IkMethod::kSag);
    EXPECT_LT((eq.L - grid.lengths[index]).cwiseAbs().maxCoeff(), 1e-9) << index;
    ++checked;
  }
  EXPECT_GT(checked, 100);
}

}  // namespace
}  // namespace cdpm

// The nominal grid of the workspace synthesis (workspace_synthesis.h, nominal_axes; docs/model.md
// §10): L₀ at its nodes is the sag IK's (copied where a gain node coincides), the file is the same
// for one and two threads, the interpolated L₀ is far closer to a fresh IK than the gain grid's,
// options that do not span the gain grid are refused naming the field, and the default region
// is the box the issue asks for.
#include <gtest/gtest.h>

#include <string>

#include "cdpm/design/fe_model.h"
#include "cdpm/design/inverse_kinematics.h"
#include "cdpm/design/workspace_synthesis.h"
#include "cdpm/runtime/input_error.h"
#include "cdpm/runtime/workspace_schedule.h"

namespace cdpm {
namespace {

RobotDescription SmallRobot() {
  RobotDescription robot = PaperRobot();
  robot.elements_per_cable = 2;  // small models: the test runs in seconds
  return robot;
}

// 2 × 2 × 2 gain nodes 4 m apart, L₀ also on a 1 m nominal grid.
WorkspaceDesignOptions Options(int threads) {
  WorkspaceDesignOptions options;
  options.axes = {{UniformAxis(-2.0, 2.0, 2), UniformAxis(-2.0, 2.0, 2), UniformAxis(-2.0, 0.0, 2)}};
  options.nominal_axes = {{UniformAxis(-2.0, 2.0, 5), UniformAxis(-2.0, 2.0, 5), UniformAxis(-2.0, 0.0, 3)}};
  options.design.threads = threads;
  options.design.date = "2026-12-12T09:52:59Z";
  return options;
}

// max |L_nom − L_IK| at the centres of the 1 m cells.
double CentreError(const WorkspaceSchedule& schedule, const FeModel& model) {
  WorkspaceEvaluation out(schedule);
  double worst = 0.0;
  for (const double x : {-1.5, -0.5, 0.5, 1.5}) {
    for (const double y : {-1.5, 0.5}) {
      for (const double z : {-1.5, -0.5}) {
        const Eigen::Vector3d p(x, y, z);
        EvaluateWorkspace(schedule, p, Eigen::Vector3d::Zero(), &out, kWorkspaceLengths);
        const Equilibrium eq = SolveInverseKinematics(model, p, Eigen::Vector3d::Zero(), IkMethod::kSag);
        worst = std::max(worst, (out.lengths - eq.L).cwiseAbs().maxCoeff());
      }
    }
  }
  return worst;
}

TEST(WorkspaceNominalGridSynthesis, LengthsAreTheSagIkAndBeatTheGainGrid) {
  const WorkspaceDesign one = DesignWorkspaceSchedule(SmallRobot(), Options(1));
  const WorkspaceDesign two = DesignWorkspaceSchedule(SmallRobot(), Options(2));
  ASSERT_TRUE(one.ok()) << one.failures.front();
  ASSERT_TRUE(one.schedule.nominal_grid.has_value());
  const WorkspaceSchedule schedule = WorkspaceSchedule::FromData(one.schedule);
  EXPECT_EQ(WorkspaceScheduleToJson(schedule), WorkspaceScheduleToJson(WorkspaceSchedule::FromData(two.schedule)));
  const FeModel model(SmallRobot());
  const WorkspaceNominalGrid& grid = *one.schedule.nominal_grid;
  ASSERT_EQ(grid.lengths.size(), 75u);
  for (std::size_t index = 0; index < grid.lengths.size(); ++index) {
    const int at = static_cast<int>(index);
    const Eigen::Vector3d p(grid.axes[0][at % 5], grid.axes[1][(at / 5) % 5], grid.axes[2][at / 25]);
    const Equilibrium eq = SolveInverseKinematics(model, p, Eigen::Vector3d::Zero(), IkMethod::kSag);
    ASSERT_EQ(grid.lengths[index].size(), 4) << index;
    EXPECT_LT((grid.lengths[index] - eq.L).cwiseAbs().maxCoeff(), 1e-9) << index;
  }
  // The corner (-2, -2, -2) is gain node 0 and nominal node 0: the same numbers.
  EXPECT_TRUE(grid.lengths[0] == one.schedule.nodes[0].lengths);
  WorkspaceScheduleData coarse = one.schedule;
  coarse.nominal_grid.reset();
  const double with = CentreError(schedule, model);
  const double without = CentreError(WorkspaceSchedule::FromData(coarse), model);
  std::printf("L0 error at the 1 m cell centres: nominal grid %.3e m, gain grid (4 m) only %.3e m\n", with, without);
  EXPECT_LT(with, 0.1 * without);
}

TEST(WorkspaceNominalGridSynthesis, AxesNotSpanningTheGainGridAreRefused) {
  WorkspaceDesignOptions options = Options(1);
  options.nominal_axes[2] = UniformAxis(-2.0, 0.5, 3);
  try {
    DesignWorkspaceSchedule(SmallRobot(), options);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "workspace.nominal_axes.z spans [-2, 0.5]: must span the gain grid's [-2, 0]");
  }
  options.nominal_axes[2] = {-2.0, -2.0, 0.0};
  EXPECT_THROW(DesignWorkspaceSchedule(SmallRobot(), options), InputError);
}

TEST(WorkspaceNominalGridSynthesis, TheDefaultRegionIsTheIssuesBox) {
  WorkspaceDesignOptions options;
  SetPaperWorkspaceDefault(&options);
  const double box[3][2] = {{-5, 5}, {-4, 4}, {-3, 1}};
  const std::size_t gains[3] = {6, 5, 3}, nominal[3] = {21, 17, 9};
  for (std::size_t d = 0; d < 3; ++d) {
    EXPECT_EQ(options.axes[d].front(), box[d][0]);
    EXPECT_EQ(options.axes[d].back(), box[d][1]);
    EXPECT_EQ(options.axes[d].size(), gains[d]);
    EXPECT_EQ(options.nominal_axes[d].size(), nominal[d]);
    EXPECT_EQ(options.nominal_axes[d].front(), box[d][0]);
    EXPECT_EQ(options.nominal_axes[d].back(), box[d][1]);
  }
  EXPECT_NO_THROW(options.Validate());
}

}  // namespace
}  // namespace cdpm

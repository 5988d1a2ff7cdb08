// The nominal grid of a workspace schedule (format version 2; docs/schedule-format.md, "The
// nominal grid"): L₀ is interpolated on it and everything else on the gain grid, it round-trips
// bit for bit, and the reader refuses a nominal grid in a version-1 file, a version-2 file
// without one, and a nominal grid that does not span the gain grid's box.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "cdpm/runtime/input_error.h"
#include "cdpm/runtime/workspace_schedule.h"
#include "runtime/workspace_fixtures.h"

namespace cdpm {
namespace {

using testing::AffineValue;
using testing::ExampleAxes;
using testing::MakeWorkspace;

// A quadratic L₀ on the nominal grid, unlike the gain grid's affine L₀: the cubic scheme
// reproduces it exactly (it is exact on quadratics per axis), the gain grid's nodes would not.
Eigen::VectorXd QuadraticLengths(const Eigen::Vector3d& p) {
  Eigen::VectorXd l(4);
  for (int i = 0; i < 4; ++i) {
    l[i] = 30.0 + 0.2 * i + 0.05 * (i + 1) * p.x() * p.x() - 0.03 * p.y() * p.z() + 0.02 * i * p.y() * p.y();
  }
  return l;
}

WorkspaceNominalGrid QuadraticGrid(const std::array<std::vector<double>, 3>& axes) {
  WorkspaceNominalGrid grid;
  grid.axes = axes;
  for (const double z : axes[2]) {
    for (const double y : axes[1]) {
      for (const double x : axes[0]) grid.lengths.push_back(QuadraticLengths(Eigen::Vector3d(x, y, z)));
    }
  }
  return grid;
}

// Non-uniform, finer than ExampleAxes() and spanning the same box.
std::array<std::vector<double>, 3> FineAxes() {
  return {{{-2.0, -1.25, -0.5, 0.1, 1.0, 2.0, 2.6, 3.0, 3.5, 4.0},
           {-1.0, -0.4, 0.5, 1.2, 2.0, 2.5},
           {-1.0, -0.6, 0.0, 0.4, 0.75}}};
}

WorkspaceScheduleData WithNominalGrid() {
  WorkspaceScheduleData data = MakeWorkspace(ExampleAxes(), AffineValue);
  data.nominal_grid = QuadraticGrid(FineAxes());
  return data;
}

TEST(WorkspaceNominalGrid, LengthsComeFromItTheRestFromTheGainGrid) {
  const WorkspaceSchedule with = WorkspaceSchedule::FromData(WithNominalGrid());
  const WorkspaceSchedule without = WorkspaceSchedule::FromData(MakeWorkspace(ExampleAxes(), AffineValue));
  ASSERT_TRUE(with.has_nominal_grid());
  WorkspaceEvaluation a(with), b(without);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  double worst_quadratic = 0.0, worst_rest = 0.0, smallest_change = INFINITY;
  for (int trial = 0; trial < 300; ++trial) {
    Eigen::Vector3d p, acc(unit(rng) - 0.5, unit(rng) - 0.5, unit(rng) - 0.5);
    for (int d = 0; d < 3; ++d) p[d] = with.box_min()[d] + unit(rng) * (with.box_max()[d] - with.box_min()[d]);
    EvaluateWorkspace(with, p, acc, &a);
    EvaluateWorkspace(without, p, acc, &b);
    EXPECT_EQ(a.status, 0u);
    // L_nom = L₀ (nominal grid, exact on the quadratic) + L_a a (gain grid, as without).
    const Eigen::VectorXd acc_term = b.lengths - [&] {
      WorkspaceEvaluation z(without);
      EvaluateWorkspace(without, p, Eigen::Vector3d::Zero(), &z, kWorkspaceLengths);
      return z.lengths;
    }();
    worst_quadratic = std::max(worst_quadratic, (a.lengths - acc_term - QuadraticLengths(p)).cwiseAbs().maxCoeff());
    worst_rest = std::max({worst_rest, (a.K_T - b.K_T).cwiseAbs().maxCoeff(), (a.K_L - b.K_L).cwiseAbs().maxCoeff(),
                           (a.tensions_ref - b.tensions_ref).cwiseAbs().maxCoeff()});
    smallest_change = std::min(smallest_change, (a.lengths - b.lengths).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst_quadratic, 1e-10);
  EXPECT_EQ(worst_rest, 0.0);
  EXPECT_GT(smallest_change, 1e-3);  // the gain grid's L₀ (27 m + ...) is not what was used
}

TEST(WorkspaceNominalGrid, NominalNodesAreReproducedBitForBit) {
  const WorkspaceSchedule s = WorkspaceSchedule::FromData(WithNominalGrid());
  WorkspaceEvaluation out(s);
  const auto& axes = FineAxes();
  int index = 0;
  for (const double z : axes[2]) {
    for (const double y : axes[1]) {
      for (const double x : axes[0]) {
        EvaluateWorkspace(s, Eigen::Vector3d(x, y, z), Eigen::Vector3d::Zero(), &out, kWorkspaceLengths);
        EXPECT_TRUE(out.lengths == s.data().nominal_grid->lengths[static_cast<std::size_t>(index)]) << index;
        ++index;
      }
    }
  }
}

TEST(WorkspaceNominalGrid, AnInfeasibleNominalNodeFallsBackToTheGainGrid) {
  WorkspaceScheduleData data = WithNominalGrid();
  data.nominal_grid->lengths[0].resize(0);  // the corner (-2, -1, -1)
  const WorkspaceSchedule s = WorkspaceSchedule::FromData(data);
  const WorkspaceSchedule coarse = WorkspaceSchedule::FromData(MakeWorkspace(ExampleAxes(), AffineValue));
  WorkspaceEvaluation a(s), b(coarse);
  const Eigen::Vector3d in_first_cell(-1.9, -0.9, -0.9), farther(1.5, 1.5, 0.3);
  EvaluateWorkspace(s, in_first_cell, Eigen::Vector3d::Zero(), &a, kWorkspaceLengths);
  EvaluateWorkspace(coarse, in_first_cell, Eigen::Vector3d::Zero(), &b, kWorkspaceLengths);
  EXPECT_TRUE(a.lengths == b.lengths);
  EvaluateWorkspace(s, farther, Eigen::Vector3d::Zero(), &a, kWorkspaceLengths);
  EXPECT_LT((a.lengths - QuadraticLengths(farther)).cwiseAbs().maxCoeff(), 1e-10);
}

TEST(WorkspaceNominalGrid, RoundTripIsBitForBitAndVersionTwo) {
  WorkspaceScheduleData data = WithNominalGrid();
  data.nominal_grid->lengths[5].resize(0);
  const WorkspaceSchedule s = WorkspaceSchedule::FromData(data);
  const std::string text = WorkspaceScheduleToJson(s);
  EXPECT_NE(text.find("\"version\": 2,"), std::string::npos);
  EXPECT_NE(text.find("      null,\n"), std::string::npos);  // one nominal node a line
  const WorkspaceSchedule back = ParseWorkspaceSchedule(text);
  EXPECT_EQ(WorkspaceScheduleToJson(back), text);
  ASSERT_TRUE(back.has_nominal_grid());
  EXPECT_TRUE(back.nominal_packed() == s.nominal_packed());
  EXPECT_EQ(back.nominal_feasible(), s.nominal_feasible());
  // Without a nominal grid the file stays version 1.
  const std::string v1 = WorkspaceScheduleToJson(WorkspaceSchedule::FromData(MakeWorkspace(ExampleAxes(), AffineValue)));
  EXPECT_NE(v1.find("\"version\": 1,"), std::string::npos);
  EXPECT_EQ(v1.find("nominal_grid"), std::string::npos);
}

std::string Message(const std::string& text) {
  try {
    ParseWorkspaceSchedule(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "accepted";
}

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

TEST(WorkspaceNominalGrid, ReaderRefusesMismatchesInOneLine) {
  const std::string v2 = WorkspaceScheduleToJson(WorkspaceSchedule::FromData(WithNominalGrid()));
  const std::string v1 = WorkspaceScheduleToJson(WorkspaceSchedule::FromData(MakeWorkspace(ExampleAxes(), AffineValue)));
  EXPECT_EQ(Message(Replace(v2, "\"version\": 2,", "\"version\": 1,")),
            "workspace_schedule.nominal_grid: a nominal grid needs \"version\": 2");
  EXPECT_NE(Message(Replace(v1, "\"version\": 1,", "\"version\": 2,")).find("nominal_grid"), std::string::npos);
  EXPECT_NE(Message(Replace(v2, "\"version\": 2,", "\"version\": 3,")).find("unsupported major version 3"),
            std::string::npos);
  WorkspaceScheduleData shifted = WithNominalGrid();
  shifted.nominal_grid->axes[1].back() = 2.75;
  try {
    WorkspaceSchedule::FromData(shifted);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "workspace_schedule.nominal_grid.axes.y: expected the gain grid's range [-1, 2.5], got [-1, 2.75]");
  }
  WorkspaceScheduleData bad = WithNominalGrid();
  bad.nominal_grid->lengths[3][2] = -1.0;
  try {
    WorkspaceSchedule::FromData(bad);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "workspace_schedule.nominal_grid.lengths[3][2]: expected a positive number below 1e300, got -1");
  }
}

}  // namespace
}  // namespace cdpm

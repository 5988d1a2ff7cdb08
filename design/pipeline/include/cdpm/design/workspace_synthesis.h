#pragma once
// From a robot and a box region to a workspace gain schedule (docs/model.md §10;
// docs/synthesize-command.md, "Workspace schedules"): at every node of a rectilinear grid,
//   1. the static nominal configuration (ComputeNominalPoint, a = 0) and its linearisation;
//   2. the sensitivities L_a = ∂L/∂a, T_a = ∂T/∂a of the inverse kinematics to the commanded
//      acceleration (AccelerationSensitivity below);
//   (with nominal_axes: L₀ at every node of that finer grid, for the interpolation of L₀ alone);
//   3. the gains (SynthesizeGains), warm-started from the node's parent in a fixed spanning
//      tree of the grid (a "comb": a spine along z through the centre column, from it lines
//      along y, from those lines along x), so that neighbours lie on one branch of solutions.
// A node the inverse kinematics cannot reach, or whose tensions leave the robot's limits, is
// recorded as infeasible with the reason. The tree depends on the grid alone and every branch is
// one task, so the result is the same, bit for bit, for any thread count.
#include <Eigen/Core>
#include <array>
#include <functional>
#include <string>
#include <vector>

#include "cdpm/design/fe_model.h"
#include "cdpm/design/nominal_point.h"
#include "cdpm/design/schedule_synthesis.h"
#include "cdpm/design/workspace_distribution.h"
#include "cdpm/runtime/workspace_schedule.h"

namespace cdpm {

struct WorkspaceDesignOptions {
  DesignOptions design;  // goal, structure, solver, targets, bounds, ik, actuator, beta, threads,
                         // date; the trajectory-only fields (samples, smoothing, ...) are unused
  std::array<std::vector<double>, 3> axes;  // the grid [m], each strictly increasing, >= 2 nodes
  bool warm_start = true;  // false: every node from the synthesis' own start (for comparison)
  WorkspaceInterpolation nominal_interpolation = WorkspaceInterpolation::kCubic;
  // Non-empty: a finer grid for L₀ alone (WorkspaceNominalGrid; the sag IK and the tension check
  // at each of its nodes, no gains), each axis spanning the same range as `axes`.
  std::array<std::vector<double>, 3> nominal_axes;
  bool has_nominal_grid() const { return !nominal_axes[0].empty(); }
  // Throws InputError "workspace.axes.x[2] = ...: <rule>", or design.Validate()'s message.
  void Validate() const;
};

// The default workspace of the paper case (docs/synthesize-command.md, "The default region"):
// the box [−5, 5] × [−4, 4] × [−3, 1] m around the paper circle, the gains on a 2 m grid
// (6 × 5 × 3 nodes) and L₀ on a 0.5 m nominal grid (21 × 17 × 9), chosen from the measured
// accuracy / time trade-off given there. Sets axes and nominal_axes of `options`.
void SetPaperWorkspaceDefault(WorkspaceDesignOptions* options);

// n uniformly spaced coordinates from lo to hi (n >= 2), the ends exact.
std::vector<double> UniformAxis(double lo, double hi, int n);

// The spacings of a region given without a grid (docs/synthesize-command.md, "The default
// region"): the gains at most 2 m apart, L₀ on a nominal grid at most 0.5 m apart [m].
constexpr double kDefaultGainSpacing = 2.0;
constexpr double kDefaultNominalSpacing = 0.5;
// Uniform axes over the box [lo, hi] [m], per axis the fewest nodes (>= 2) at most `spacing` apart.
std::array<std::vector<double>, 3> SpacedAxes(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double spacing);

struct WorkspaceNodeDesign {
  SynthesisStatus status = SynthesisStatus::kFailed;
  std::string message;   // the synthesis' message
  int iterations = 0;
  int parent = -1;       // the node whose gains started this one's synthesis (-1: none)
  double gain_norm = 0.0;  // NormalizedGainNorm
  double wall_time_s = 0.0;
  int process = 0;       // the process (MPI rank) that solved it
};

// The closed loop between the nodes, as the design's between-node pass checked it
// (docs/synthesize-command.md, "Between the nodes"): at the edge midpoints, face centres and cell
// centres of the gain grid, with the interpolated gains, against the validation's criteria.
struct WorkspaceBetweenNodes {
  int points = 0;          // checked (a point whose IK fails, or without a feasible corner, is not)
  int failing_before = 0;  // points missing the criteria after the sweep
  int failing = 0;         // after the pass
  int resolves = 0;        // nodes re-solved
  int accepted = 0;        // of those, kept
  int rounds = 0;
  double min_ee_damping = 1.0;  // the least EE ζ over the points, after the pass
  Eigen::Vector3d worst_at = Eigen::Vector3d::Zero();  // [m] where
  double spectral_abscissa = -1e300;  // the largest over the points [1/s]
  std::string first_failing;  // after the pass: one line naming the point and why (empty: none)
};

struct WorkspaceDesign {
  WorkspaceScheduleData schedule;  // ready for WorkspaceSchedule::FromData
  std::vector<WorkspaceNodeDesign> nodes;
  // Every feasible node whose gains break the goal's constraints, one line naming the node
  // (index and position) and why. A schedule with failures must not be used.
  std::vector<std::string> failures;
  std::vector<std::string> notes;
  // The largest relative jump of the normalised gains between grid neighbours (both feasible):
  // ‖K̂_a − K̂_b‖ / max(‖K̂_a‖, ‖K̂_b‖), and the mean over all neighbour pairs.
  double max_neighbour_jump = 0.0;
  double mean_neighbour_jump = 0.0;
  WorkspaceBetweenNodes between_nodes;
  double wall_time_s = 0.0;
  int threads = 1;
  int processes = 1;  // of the distribution
  bool ok() const { return failures.empty(); }
};

// The quasi-static response of the sag IK's lengths and EE-end tensions to the commanded
// acceleration at `nominal` (computed with a = 0 or any a): the d'Alembert force −m a on the EE
// in the force balance, the EE held at p, the tension criterion's optimality kept (docs/model.md
// §3, §10). Solves the linearised IK (interior force balance, EE force balance, T = Wᵀμ on the
// cables not at a bound, ΔT = 0 on those at one) by one dense LU. lengths_acc, tensions_acc:
// N × 3, [m / (m/s²)] and [N / (m/s²)]; anchor_tensions_acc (when not null): the same response
// of the anchor-end tensions, through the linearisation's anchor rows (the anchor-tension sensor).
void AccelerationSensitivity(const FeModel& model, const NominalPoint& nominal,
                             Eigen::MatrixXd* lengths_acc, Eigen::MatrixXd* tensions_acc,
                             Eigen::MatrixXd* anchor_tensions_acc = nullptr);

using WorkspaceProgressCallback = std::function<void(int done, int total)>;

// Runs the design. Throws InputError for invalid options, and when no node is feasible.
// distribution: who solves the chains of the tree (workspace_distribution.h); null: this
// process on options.design.threads threads. With several processes every process calls this
// with the same arguments; steps 1–2 run on each, the result is complete on every process, and
// progress is reported on the root only. An exception while solving a node names the node.
WorkspaceDesign DesignWorkspaceSchedule(const RobotDescription& robot, const WorkspaceDesignOptions& options,
                                        const WorkspaceProgressCallback& progress = {},
                                        JobDistribution* distribution = nullptr);

}  // namespace cdpm

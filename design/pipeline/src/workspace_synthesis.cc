// DesignWorkspaceSchedule (workspace_synthesis.h): nominal points and acceleration sensitivities
// at every grid node, then gains along a fixed spanning tree of the grid.
#include "cdpm/design/workspace_synthesis.h"

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <mutex>
#include <optional>
#include <stdexcept>

#include "cdpm/design/inverse_kinematics.h"
#include "cdpm/design/linearization.h"
#include "cdpm/design/number_format.h"
#include "cdpm/design/parallel_for.h"
#include "cdpm/design/scheduled_gains.h"
#include "cdpm/design/version.h"
#include "cdpm/runtime/demand.h"
#include "cdpm/runtime/input_error.h"
#include "design_criteria.h"
#include "workspace_repair.h"

namespace cdpm {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// The spanning tree the warm starts follow: chains of node indices, each started from `from`
// (-1: a cold start), grouped in stages whose chains are independent of each other.
struct Chain {
  int from = -1;
  std::vector<int> nodes;
};

std::vector<std::vector<Chain>> CombTree(int nx, int ny, int nz) {
  const auto index = [&](int i, int j, int k) { return i + nx * (j + ny * k); };
  const int ic = (nx - 1) / 2, jc = (ny - 1) / 2, kc = (nz - 1) / 2;
  std::vector<std::vector<Chain>> stages(4);
  stages[0].push_back({-1, {index(ic, jc, kc)}});
  // The spine along z through the centre column, both ways from the root.
  Chain up{index(ic, jc, kc), {}}, down{index(ic, jc, kc), {}};
  for (int k = kc + 1; k < nz; ++k) up.nodes.push_back(index(ic, jc, k));
  for (int k = kc - 1; k >= 0; --k) down.nodes.push_back(index(ic, jc, k));
  for (Chain* c : {&up, &down}) {
    if (!c->nodes.empty()) stages[1].push_back(*c);
  }
  // From every spine node, lines along y; from every node of those, lines along x.
  for (int k = 0; k < nz; ++k) {
    Chain plus{index(ic, jc, k), {}}, minus{index(ic, jc, k), {}};
    for (int j = jc + 1; j < ny; ++j) plus.nodes.push_back(index(ic, j, k));
    for (int j = jc - 1; j >= 0; --j) minus.nodes.push_back(index(ic, j, k));
    for (Chain* c : {&plus, &minus}) {
      if (!c->nodes.empty()) stages[2].push_back(*c);
    }
  }
  for (int k = 0; k < nz; ++k) {
    for (int j = 0; j < ny; ++j) {
      Chain plus{index(ic, j, k), {}}, minus{index(ic, j, k), {}};
      for (int i = ic + 1; i < nx; ++i) plus.nodes.push_back(index(i, j, k));
      for (int i = ic - 1; i >= 0; --i) minus.nodes.push_back(index(i, j, k));
      for (Chain* c : {&plus, &minus}) {
        if (!c->nodes.empty()) stages[3].push_back(*c);
      }
    }
  }
  return stages;
}

// Warm-started synthesis; if that run is not usable (as the trajectory synthesis does), or its
// min EE ζ misses the damping target (the branch followed from the parent can end in a poorer
// local optimum: on the paper case's default region 5 of the 90 nodes, at the top z = 1 m, got
// 0.66–0.69 warm and 0.75–0.80 cold), also from the synthesis' own start, keeping the better.
SynthesisResult SolveNode(const LinearModel& model, const DesignOptions& options, const Gains* start) {
  SynthesisResult result = SynthesizeGains(model, options.actuator, options.synthesis, start);
  if (start != nullptr &&
      (!detail::Usable(result) || result.figures.min_ee_damping < options.synthesis.damping_target)) {
    SynthesisResult cold = SynthesizeGains(model, options.actuator, options.synthesis, nullptr);
    cold.iterations += result.iterations;
    if (detail::Better(options.synthesis, model, cold, result)) return cold;
  }
  return result;
}

std::string NodeLabel(int index, int nx, int ny, const Eigen::Vector3d& p) {
  char text[160];
  std::snprintf(text, sizeof text, "node %d (%d, %d, %d) at (%s, %s, %s) m", index, index % nx,
                (index / nx) % ny, index / (nx * ny), FormatShortest(p.x()).c_str(),
                FormatShortest(p.y()).c_str(), FormatShortest(p.z()).c_str());
  return text;
}

}  // namespace

std::vector<double> UniformAxis(double lo, double hi, int n) {
  std::vector<double> axis(static_cast<std::size_t>(std::max(n, 0)));
  for (int i = 0; i < n; ++i) axis[i] = i == n - 1 ? hi : lo + (hi - lo) * i / (n - 1);
  return axis;
}

std::array<std::vector<double>, 3> SpacedAxes(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double spacing) {
  std::array<std::vector<double>, 3> axes;
  for (std::size_t d = 0; d < 3; ++d) {
    const double span = hi[static_cast<Eigen::Index>(d)] - lo[static_cast<Eigen::Index>(d)];
    // 1e-9: a span that is a whole number of spacings gets no extra node from rounding.
    const int cells = std::max(1, static_cast<int>(std::ceil(span / spacing - 1e-9)));
    axes[d] = UniformAxis(lo[static_cast<Eigen::Index>(d)], hi[static_cast<Eigen::Index>(d)], cells + 1);
  }
  return axes;
}

void SetPaperWorkspaceDefault(WorkspaceDesignOptions* options) {
  const Eigen::Vector3d lo(-5.0, -4.0, -3.0), hi(5.0, 4.0, 1.0);
  options->axes = SpacedAxes(lo, hi, kDefaultGainSpacing);
  options->nominal_axes = SpacedAxes(lo, hi, kDefaultNominalSpacing);
}

void WorkspaceDesignOptions::Validate() const {
  const char* names[3] = {"x", "y", "z"};
  const auto check_axis = [](const std::vector<double>& axis, const std::string& field) {
    if (axis.size() < 2) {
      throw InputError(field + " has " + std::to_string(axis.size()) + " nodes: must have >= 2");
    }
    for (std::size_t i = 0; i < axis.size(); ++i) {
      if (!std::isfinite(axis[i]) || (i > 0 && !(axis[i] > axis[i - 1]))) {
        throw InputError(field + "[" + std::to_string(i) + "] = " + FormatShortest(axis[i]) +
                         ": must be finite and strictly increasing");
      }
    }
  };
  for (int d = 0; d < 3; ++d) check_axis(axes[static_cast<std::size_t>(d)], std::string("workspace.axes.") + names[d]);
  if (has_nominal_grid()) {
    for (int d = 0; d < 3; ++d) {
      const auto& axis = nominal_axes[static_cast<std::size_t>(d)];
      const auto& gains = axes[static_cast<std::size_t>(d)];
      const std::string field = std::string("workspace.nominal_axes.") + names[d];
      check_axis(axis, field);
      if (axis.front() != gains.front() || axis.back() != gains.back()) {
        throw InputError(field + " spans [" + FormatShortest(axis.front()) + ", " + FormatShortest(axis.back()) +
                         "]: must span the gain grid's [" + FormatShortest(gains.front()) + ", " +
                         FormatShortest(gains.back()) + "]");
      }
    }
  }
  design.Validate();
}

void AccelerationSensitivity(const FeModel& model, const NominalPoint& nominal,
                             Eigen::MatrixXd* lengths_acc, Eigen::MatrixXd* tensions_acc,
                             Eigen::MatrixXd* anchor_tensions_acc) {
  const LinearModel& lin = nominal.linear;
  const Equilibrium& eq = nominal.equilibrium;
  const int n = model.num_cables(), e = lin.ee_dof, m_int = e;  // interior dofs are 0 .. e−1
  const int n_el = model.elements_per_cable();
  const Eigen::Vector3d p = eq.ee_position();
  const Eigen::VectorXd& T = eq.tension_ee_end;
  // W: the unit directions of the last elements, EE towards the cable; μ of T = Wᵀ μ on the
  // cables not at a bound (least squares; a cable whose T departs from Wᵀμ sits at its bound).
  Eigen::MatrixXd W(3, n);
  Eigen::VectorXd chord(n);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d d = model.NodePosition(eq.x, i, n_el - 1) - p;
    chord[i] = d.norm();
    W.col(i) = d / chord[i];
  }
  std::vector<bool> at_bound(n, false);
  Eigen::Vector3d mu = (W * W.transpose()).ldlt().solve(W * T);
  const double scale = std::max(1.0, T.cwiseAbs().maxCoeff());
  bool any_bound = false;
  for (int i = 0; i < n; ++i) {
    if (std::fabs(T[i] - W.col(i).dot(mu)) > 1e-6 * scale) {
      at_bound[i] = true;
      any_bound = true;
    }
  }
  if (any_bound) {
    // μ from the free cables only.
    Eigen::MatrixXd Wf(3, n);
    Eigen::VectorXd Tf(n);
    int count = 0;
    for (int i = 0; i < n; ++i) {
      if (at_bound[i]) continue;
      Wf.col(count) = W.col(i);
      Tf[count++] = T[i];
    }
    const Eigen::MatrixXd Wc = Wf.leftCols(count);
    mu = (Wc * Wc.transpose()).completeOrthogonalDecomposition().solve(Wc * Tf.head(count));
  }
  // Unknowns [Δx_interior (m_int); ΔL (n); Δμ (3)]; rows: interior balance, EE balance (the
  // cables' force on the EE changes by m Δa: F + (−m a) = 0), the criterion's optimality.
  const int size = m_int + n + 3;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(size, size);
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(size, 3);
  A.block(0, 0, m_int, m_int) = -lin.stiffness.topLeftCorner(m_int, m_int);
  A.block(0, m_int, m_int, n) = lin.input.topRows(m_int);
  A.block(m_int, 0, 3, m_int) = -lin.stiffness.block(e, 0, 3, m_int);
  A.block(m_int, m_int, 3, n) = lin.input.middleRows(e, 3);
  rhs.block(m_int, 0, 3, 3) = model.robot().ee_mass * Eigen::Matrix3d::Identity();
  for (int i = 0; i < n; ++i) {
    const int row = m_int + 3 + i;
    A.block(row, 0, 1, m_int) = lin.output.block(i, 0, 1, m_int);
    A(row, m_int + i) += lin.feedthrough[i];
    if (at_bound[i]) continue;  // ΔT_i = 0
    // −Δ(u_iᵀ μ) = −μᵀ (I − u uᵀ)/|d| Δx_{n−1} − u_iᵀ Δμ (the EE is held).
    const int dof = model.NodeDof(i, n_el - 1);
    if (dof >= 0) {
      const Eigen::Vector3d u = W.col(i);
      const Eigen::RowVector3d g =
          mu.transpose() * (Eigen::Matrix3d::Identity() - u * u.transpose()) / chord[i];
      A.block(row, dof, 1, 3) -= g;
    }
    A.block(row, m_int + n, 1, 3) = -W.col(i).transpose();
  }
  const Eigen::MatrixXd z = A.partialPivLu().solve(rhs);
  *lengths_acc = z.middleRows(m_int, n);
  *tensions_acc = lin.output.leftCols(m_int) * z.topRows(m_int) +
                  lin.feedthrough.asDiagonal() * z.middleRows(m_int, n);
  if (anchor_tensions_acc != nullptr) {
    *anchor_tensions_acc = lin.anchor_output.leftCols(m_int) * z.topRows(m_int) +
                           lin.anchor_feedthrough.asDiagonal() * z.middleRows(m_int, n);
  }
}

WorkspaceDesign DesignWorkspaceSchedule(const RobotDescription& robot, const WorkspaceDesignOptions& options,
                                        const WorkspaceProgressCallback& progress,
                                        JobDistribution* distribution) {
  options.Validate();
  ThreadedJobDistribution threaded(options.design.threads);
  if (distribution == nullptr) distribution = &threaded;
  const bool root = distribution->process() == 0;
  const Clock::time_point start = Clock::now();
  const DesignOptions& design_options = options.design;
  const FeModel model(robot);
  const int nx = static_cast<int>(options.axes[0].size()), ny = static_cast<int>(options.axes[1].size()),
            nz = static_cast<int>(options.axes[2].size());
  const int count = nx * ny * nz;
  WorkspaceDesign design;
  design.threads = design_options.threads;
  design.processes = distribution->processes();

  // The structural damping, as the trajectory synthesis chooses it (docs/model.md §6).
  StructuralDamping damping = RobotDamping(robot);
  std::string damping_source = "robot";
  if (design_options.structural_beta) {
    damping.beta = *design_options.structural_beta;
    damping_source = "given";
  } else if (damping.alpha == 0.0 && damping.beta == 0.0 &&
             design_options.actuator.kind == ActuatorKind::kRate) {
    damping.beta = kAssumedStructuralBeta;
    damping_source = "assumed";
    design.notes.push_back("structural damping: the robot has none; assuming Rayleigh beta = " +
                           FormatShortest(kAssumedStructuralBeta) + " s (docs/model.md §6)");
  } else if (damping.alpha == 0.0 && damping.beta == 0.0) {
    damping_source = "none";
  }

  std::mutex progress_mutex;
  int done = 0;
  const int total = 2 * count;
  const auto tick = [&](int steps) {
    std::lock_guard<std::mutex> lock(progress_mutex);
    done += steps;
    if (progress && root) progress(done, total);
  };

  // 1–2. Nominal points and sensitivities: independent per node.
  std::vector<std::optional<NominalPoint>> nominal(count);
  WorkspaceScheduleData& data = design.schedule;
  data.robot = robot;
  data.actuator = design_options.actuator.kind;
  data.winch_lag = design_options.actuator.winch_lag;
  data.axes = options.axes;
  data.nominal_interpolation = options.nominal_interpolation;
  data.sensors = ScheduleSensorsOf(design_options.synthesis.sensors);
  if (data.sensors.ee_velocity) {
    throw InputError("workspace: --sensors " + design_options.synthesis.sensors.ListName() +
                     ": ee-velocity is not available in a workspace schedule (the position-scheduled step has "
                     "no reference velocity); use ee-tension,anchor-tension");
  }
  const bool anchor = data.sensors.anchor_tension;
  data.nodes.assign(count, WorkspaceNode());
  detail::ParallelFor(count, design_options.threads, [&](int index) {
    WorkspaceNode& node = data.nodes[index];
    node.ee_position = Eigen::Vector3d(options.axes[0][index % nx], options.axes[1][(index / nx) % ny],
                                       options.axes[2][index / (nx * ny)]);
    try {
      nominal[index] = ComputeNominalPoint(model, node.ee_position, Eigen::Vector3d::Zero(), design_options.ik,
                                           damping, NodeLabel(index, nx, ny, node.ee_position));
      node.feasible = true;
      node.lengths = nominal[index]->equilibrium.L;
      node.tensions_ref = nominal[index]->equilibrium.tension_ee_end;
      if (anchor) {
        node.anchor_tensions_ref = nominal[index]->equilibrium.tension_anchor_end;
        AccelerationSensitivity(model, *nominal[index], &node.lengths_acc, &node.tensions_acc,
                                &node.anchor_tensions_acc);
      } else {
        AccelerationSensitivity(model, *nominal[index], &node.lengths_acc, &node.tensions_acc);
      }
    } catch (const InputError& e) {
      node.feasible = false;
      node.reason = e.what();
      nominal[index].reset();
    }
    tick(1);
  });
  int feasible = 0;
  for (const auto& n : nominal) feasible += n.has_value();
  if (feasible == 0) {
    throw InputError("workspace: no node of the region is feasible (first: " + data.nodes[0].reason + ")");
  }

  // The nominal grid: L₀ alone (the IK and the tension check, as ComputeNominalPoint does them),
  // copied from the gain grid where a node coincides with one of its nodes.
  if (options.has_nominal_grid()) {
    WorkspaceNominalGrid& grid = data.nominal_grid.emplace();
    grid.axes = options.nominal_axes;
    const int mx = static_cast<int>(grid.axes[0].size()), my = static_cast<int>(grid.axes[1].size()),
              mz = static_cast<int>(grid.axes[2].size());
    grid.lengths.assign(static_cast<std::size_t>(mx) * my * mz, Eigen::VectorXd());
    const auto gain_index = [](const std::vector<double>& gains, double v) {
      const auto it = std::lower_bound(gains.begin(), gains.end(), v);
      return it != gains.end() && *it == v ? static_cast<int>(it - gains.begin()) : -1;
    };
    detail::ParallelFor(mx * my * mz, design_options.threads, [&](int index) {
      const int ijk[3] = {index % mx, (index / mx) % my, index / (mx * my)};
      const Eigen::Vector3d p(grid.axes[0][ijk[0]], grid.axes[1][ijk[1]], grid.axes[2][ijk[2]]);
      int g[3];
      for (int d = 0; d < 3; ++d) g[d] = gain_index(options.axes[static_cast<std::size_t>(d)], p[d]);
      if (g[0] >= 0 && g[1] >= 0 && g[2] >= 0) {
        const WorkspaceNode& node = data.nodes[g[0] + nx * (g[1] + ny * g[2])];
        if (node.feasible) grid.lengths[index] = node.lengths;
        return;
      }
      try {
        const Equilibrium eq = SolveInverseKinematics(model, p, Eigen::Vector3d::Zero(), design_options.ik);
        CheckTensionLimits(model, eq, "nominal grid");
        grid.lengths[index] = eq.L;
      } catch (const InputError&) {
        grid.lengths[index].resize(0);
      }
    });
    int infeasible = 0;
    for (const Eigen::VectorXd& l : grid.lengths) infeasible += l.size() == 0;
    if (infeasible > 0) {
      design.notes.push_back("nominal grid: " + std::to_string(infeasible) + " of " +
                             std::to_string(grid.lengths.size()) + " nodes infeasible");
    }
  }

  // 3. Gains along the tree, stage by stage; the chains of a stage in parallel (threads or
  // processes: the distribution).
  std::vector<SynthesisResult> results(count);
  std::vector<bool> solved(count, false);
  design.nodes.assign(count, WorkspaceNodeDesign());
  const int process = distribution->process();
  for (const std::vector<Chain>& stage : CombTree(nx, ny, nz)) {
    const auto solve_chain = [&](int c) {
      const Chain& chain = stage[c];
      WorkspaceChainOutcome outcome;
      outcome.reserve(chain.nodes.size());  // `previous` may point into it
      // The last usable node of this branch (the chain's origin, then its own nodes).
      const SynthesisResult* previous =
          chain.from >= 0 && solved[chain.from] && detail::Usable(results[chain.from]) ? &results[chain.from] : nullptr;
      int previous_index = previous ? chain.from : -1;
      for (const int index : chain.nodes) {
        if (!nominal[index]) continue;
        const Clock::time_point node_start = Clock::now();
        const Gains* warm = options.warm_start && previous ? &previous->gains : nullptr;
        WorkspaceNodeOutcome node;
        node.index = index;
        node.parent = warm ? previous_index : -1;
        node.process = process;
        try {
          node.result = SolveNode(nominal[index]->linear, design_options, warm);
        } catch (const InputError& e) {
          throw InputError(NodeLabel(index, nx, ny, data.nodes[index].ee_position) + ": " + e.what());
        } catch (const std::exception& e) {
          throw std::runtime_error(NodeLabel(index, nx, ny, data.nodes[index].ee_position) + ": " + e.what());
        }
        node.wall_time_s = SecondsSince(node_start);
        outcome.push_back(std::move(node));
        if (detail::Usable(outcome.back().result)) {
          previous = &outcome.back().result;
          previous_index = index;
        }
      }
      return outcome;
    };
    std::vector<WorkspaceChainOutcome> outcomes;
    const auto chain_done = [&](int c) { tick(static_cast<int>(stage[c].nodes.size())); };
    RunWorkspaceStage(distribution, static_cast<int>(stage.size()), solve_chain, chain_done, &outcomes);
    for (const WorkspaceChainOutcome& outcome : outcomes) {
      for (const WorkspaceNodeOutcome& node : outcome) {
        const int index = node.index;
        CDPM_DEMAND(index >= 0 && index < count && nominal[index]);
        results[index] = node.result;
        solved[index] = true;
        WorkspaceNodeDesign& record = design.nodes[index];
        record.parent = node.parent;
        record.process = node.process;
        record.status = node.result.status;
        record.message = node.result.message;
        record.iterations = node.result.iterations;
        record.gain_norm = NormalizedGainNorm(nominal[index]->linear, node.result.gains);
        record.wall_time_s = node.wall_time_s;
      }
    }
  }

  // 4. Between the nodes: the interpolated gains checked, and nodes re-solved where they fail
  // (workspace_repair.h); the nodes' gains and figures written into the schedule.
  design.between_nodes = detail::RepairBetweenNodes(model, options, damping, nominal, distribution, &data, &results,
                                                    &design.nodes);
  if (design.between_nodes.failing > 0) {
    design.notes.push_back("between the nodes: " + std::to_string(design.between_nodes.failing) + " of " +
                           std::to_string(design.between_nodes.points) +
                           " points miss the criteria after the pass, first " + design.between_nodes.first_failing);
  }

  // Failures; neighbour jumps.
  for (int index = 0; index < count; ++index) {
    if (!nominal[index]) continue;
    const WorkspaceNode& node = data.nodes[index];
    const SynthesisResult& r = results[index];
    const std::string violation =
        detail::Usable(r) ? detail::ConstraintViolation(design_options.synthesis, r.figures) : r.message;
    if (!violation.empty()) {
      const std::string rank =
          design.processes > 1 ? "rank " + std::to_string(design.nodes[index].process) + ", " : "";
      design.failures.push_back(rank + NodeLabel(index, nx, ny, node.ee_position) + ": " + violation);
    }
  }
  double jump_sum = 0.0;
  int jump_count = 0;
  for (int index = 0; index < count; ++index) {
    if (!nominal[index]) continue;
    const int ijk[3] = {index % nx, (index / nx) % ny, index / (nx * ny)};
    const int sizes[3] = {nx, ny, nz}, strides[3] = {1, nx, nx * ny};
    for (int d = 0; d < 3; ++d) {
      if (ijk[d] + 1 >= sizes[d]) continue;
      const int other = index + strides[d];
      if (!nominal[other]) continue;
      const double jump =
          detail::RelativeDifference(detail::NormalizedGains(nominal[index]->linear, results[index].gains),
                                     detail::NormalizedGains(nominal[other]->linear, results[other].gains));
      design.max_neighbour_jump = std::max(design.max_neighbour_jump, jump);
      jump_sum += jump;
      ++jump_count;
    }
  }
  design.mean_neighbour_jump = jump_count > 0 ? jump_sum / jump_count : 0.0;
  if (feasible < count) {
    design.notes.push_back(std::to_string(count - feasible) + " of " + std::to_string(count) +
                           " nodes infeasible (recorded with the reason)");
  }

  // Provenance and the design record.
  ScheduleProvenance& prov = data.provenance;
  const SynthesisOptions& synthesis = design_options.synthesis;
  prov.goal = SynthesisGoalName(synthesis.goal);
  prov.solver = SolverBackendName(synthesis.solver);
  prov.tool_version = std::string("cdpm-design ") + ToolVersion();
  prov.date = design_options.date.empty() ? IsoDateUtc(std::time(nullptr)) : design_options.date;
  prov.structural_alpha = damping.alpha;
  prov.structural_beta = damping.beta;
  prov.elements_per_cable = model.elements_per_cable();
  prov.extras["max_neighbour_gain_jump"] = FormatShortest(design.max_neighbour_jump);
  // Recorded only when used, so that the files of designs without them stay as they were.
  if (design.between_nodes.accepted > 0) {
    prov.extras["between_nodes_resolved"] = std::to_string(design.between_nodes.accepted);
  }
  if (synthesis.goal == SynthesisGoal::kMinVibration) {
    prov.extras["vibration_continuity"] = FormatShortest(synthesis.vibration_continuity);
  }
  WorkspaceDesignRecord record;
  record.ik = IkMethodName(design_options.ik);
  record.goal = prov.goal;
  record.structure = GainStructureName(synthesis.structure);
  record.warm_start = options.warm_start ? "sweep" : "none";
  record.damping_target = synthesis.damping_target;
  record.decay_min = synthesis.decay_min;
  record.participation_min = synthesis.participation_min;
  record.gain_bound = synthesis.gain_bound;
  record.structural_damping = damping_source;
  data.design = record;
  design.wall_time_s = SecondsSince(start);
  return design;
}

}  // namespace cdpm

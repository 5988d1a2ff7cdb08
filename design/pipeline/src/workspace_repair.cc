// The between-node pass of the workspace synthesis (workspace_repair.h).
#include "workspace_repair.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <utility>

#include "cdpm/design/closed_loop_criteria.h"
#include "cdpm/design/number_format.h"
#include "cdpm/design/parallel_for.h"
#include "cdpm/design/scheduled_gains.h"
#include "cdpm/design/synthesis_bytes.h"
#include "cdpm/runtime/input_error.h"
#include "design_criteria.h"

namespace cdpm::detail {
namespace {

// Rounds of re-solves: each round re-checks every point with the gains the previous one kept.
// Measured on the default region with anchor tension: the failing points are gone after the
// first or second round; a third finds nothing new to try.
constexpr int kMaxRounds = 3;
// Closed-loop checks per job of a distribution (≈ 3 ms each on the paper case, n = 5).
constexpr int kPointsPerJob = 8;

// A point between the nodes and the feasible grid nodes around it (2, 4 or 8 minus the infeasible).
struct BetweenPoint {
  Eigen::Vector3d p;
  std::vector<int> corners;
};

// Edge midpoints, face centres and cell centres of the grid: every point whose corners differ on
// at least one axis, i.e. (i + s_x / 2, j + s_y / 2, k + s_z / 2) with s ∈ {0, 1}³ \ {0}.
std::vector<BetweenPoint> BetweenPoints(const WorkspaceScheduleData& data) {
  const auto& ax = data.axes;
  const int n[3] = {static_cast<int>(ax[0].size()), static_cast<int>(ax[1].size()), static_cast<int>(ax[2].size())};
  std::vector<BetweenPoint> points;
  for (int shift = 1; shift < 8; ++shift) {
    const int s[3] = {shift & 1, (shift >> 1) & 1, (shift >> 2) & 1};
    for (int k = 0; k + s[2] < n[2]; ++k) {
      for (int j = 0; j + s[1] < n[1]; ++j) {
        for (int i = 0; i + s[0] < n[0]; ++i) {
          BetweenPoint point;
          const int at[3] = {i, j, k};
          for (int d = 0; d < 3; ++d) {
            const auto& axis = ax[static_cast<std::size_t>(d)];
            point.p[d] = s[d] ? 0.5 * (axis[at[d]] + axis[at[d] + 1]) : axis[at[d]];
          }
          for (int c = 0; c < 8; ++c) {
            if ((c & ~shift) != 0) continue;  // only the axes the point is between
            const int node = (i + (c & 1)) + n[0] * ((j + ((c >> 1) & 1)) + n[1] * (k + ((c >> 2) & 1)));
            if (data.nodes[node].feasible) point.corners.push_back(node);
          }
          if (!point.corners.empty()) points.push_back(std::move(point));
        }
      }
    }
  }
  return points;
}

bool NodeMeetsTargets(const SynthesisOptions& options, const SynthesisResult& r) {
  return Usable(r) && ConstraintViolation(options, r.figures).empty() &&
         PointShortfall(r.figures, ClosedLoopTargets{options.damping_target, options.decay_min},
                        options.participation_min)
             .empty();
}

// How a set of points fares: fewer failing first, then a higher least ζ.
struct Score {
  int failing = 0;
  double min_damping = std::numeric_limits<double>::infinity();
  bool BetterThan(const Score& other) const {
    return failing < other.failing || (failing == other.failing && min_damping > other.min_damping + 1e-9);
  }
};

class BetweenNodeChecker {
 public:
  BetweenNodeChecker(const FeModel& model, const WorkspaceDesignOptions& options, const StructuralDamping& damping,
                     const WorkspaceScheduleData& data)
      : options_(options), targets_{std::max(0.0, options.design.synthesis.damping_target -
                                                      kWorkspaceBetweenNodesDampingMargin),
                                    options.design.synthesis.decay_min} {
    std::vector<BetweenPoint> all = BetweenPoints(data);
    std::vector<std::optional<NominalPoint>> nominal(all.size());
    ParallelFor(static_cast<int>(all.size()), options.design.threads, [&](int i) {
      try {
        nominal[i] = ComputeNominalPoint(model, all[i].p, Eigen::Vector3d::Zero(), options.design.ik, damping,
                                         "between the nodes");
      } catch (const InputError&) {
        nominal[i].reset();  // infeasible there: the validation names such a point, not the design
      }
    });
    for (std::size_t i = 0; i < all.size(); ++i) {
      if (!nominal[i]) continue;
      points_.push_back(std::move(all[i]));
      nominal_.push_back(std::move(*nominal[i]));
    }
  }

  int size() const { return static_cast<int>(points_.size()); }
  const BetweenPoint& point(int i) const { return points_[static_cast<std::size_t>(i)]; }
  std::string Shortfall(const ClosedLoopFigures& f) const {
    return PointShortfall(f, targets_, options_.design.synthesis.participation_min);
  }

  // The closed loop at point i with the schedule's interpolated gains.
  ClosedLoopFigures Figures(const WorkspaceSchedule& schedule, int i) const {
    WorkspaceEvaluation evaluation(schedule);
    EvaluateWorkspace(schedule, point(i).p, Eigen::Vector3d::Zero(), &evaluation, kWorkspaceGains);
    return AnalyzeClosedLoop(nominal_[static_cast<std::size_t>(i)].linear,
                             ActuatorModel{schedule.data().actuator, schedule.data().winch_lag}, GainsOf(evaluation),
                             options_.design.synthesis.participation_min);
  }

  // Every point, as jobs of `distribution`.
  std::vector<ClosedLoopFigures> All(const WorkspaceSchedule& schedule, JobDistribution* distribution) const {
    const int jobs = (size() + kPointsPerJob - 1) / kPointsPerJob;
    std::vector<ByteBuffer> bytes;
    distribution->RunJobs(
        jobs,
        [&](int job) {
          ByteWriter out;
          for (int i = job * kPointsPerJob; i < std::min(size(), (job + 1) * kPointsPerJob); ++i) {
            PutClosedLoopFigures(Figures(schedule, i), &out);
          }
          return std::move(out.buffer());
        },
        nullptr, &bytes);
    std::vector<ClosedLoopFigures> figures;
    figures.reserve(static_cast<std::size_t>(size()));
    for (const ByteBuffer& job : bytes) {
      ByteReader in(job);
      while (!in.at_end()) figures.push_back(GetClosedLoopFigures(&in));
    }
    return figures;
  }

  // The points with `node` among their corners, and how they fare (this process' threads).
  Score Around(const WorkspaceSchedule& schedule, const std::vector<int>& near) const {
    std::vector<ClosedLoopFigures> figures(near.size());
    ParallelFor(static_cast<int>(near.size()), options_.design.threads,
                [&](int j) { figures[static_cast<std::size_t>(j)] = Figures(schedule, near[static_cast<std::size_t>(j)]); });
    Score score;
    for (const ClosedLoopFigures& f : figures) {
      score.failing += !Shortfall(f).empty();
      score.min_damping = std::min(score.min_damping, f.num_ee_modes > 0 ? f.min_ee_damping : 0.0);
    }
    return score;
  }

 private:
  const WorkspaceDesignOptions& options_;
  ClosedLoopTargets targets_;
  std::vector<BetweenPoint> points_;
  std::vector<NominalPoint> nominal_;
};

// The two corners of a point whose normalised gains differ most (the first such pair).
std::pair<int, int> MostDifferentPair(const BetweenPoint& point, const std::vector<std::optional<NominalPoint>>& nominal,
                                      const std::vector<SynthesisResult>& results) {
  std::pair<int, int> pair{-1, -1};
  double largest = -1.0;
  for (std::size_t a = 0; a < point.corners.size(); ++a) {
    for (std::size_t b = a + 1; b < point.corners.size(); ++b) {
      const int i = point.corners[a], j = point.corners[b];
      const double jump = RelativeDifference(NormalizedGains(nominal[i]->linear, results[i].gains),
                                             NormalizedGains(nominal[j]->linear, results[j].gains));
      if (jump > largest) largest = jump, pair = {i, j};
    }
  }
  return pair;
}

// "between-node re-solve of node 7 at (1, -2, -1) m: " (an exception's prefix).
std::string ResolveLabel(const WorkspaceScheduleData& data, int node) {
  const Eigen::Vector3d& p = data.nodes[static_cast<std::size_t>(node)].ee_position;
  return "between-node re-solve of node " + std::to_string(node) + " at (" + FormatShortest(p.x()) + ", " +
         FormatShortest(p.y()) + ", " + FormatShortest(p.z()) + ") m: ";
}

}  // namespace

void SetWorkspaceNodeGains(const std::vector<SynthesisResult>& results, WorkspaceScheduleData* data) {
  const bool anchor = data->sensors.anchor_tension;
  for (std::size_t index = 0; index < data->nodes.size(); ++index) {
    WorkspaceNode& node = data->nodes[index];
    if (!node.feasible) continue;
    const SynthesisResult& r = results[index];
    node.K_T = r.gains.K_T;
    node.K_L = r.gains.K_L;
    if (anchor) node.K_A = r.gains.K_A;
    node.min_ee_damping = r.figures.min_ee_damping;
    node.min_ee_decay = std::isfinite(r.figures.min_ee_decay) ? r.figures.min_ee_decay : 0.0;
    node.spectral_abscissa = r.figures.spectral_abscissa;
  }
}

WorkspaceBetweenNodes RepairBetweenNodes(const FeModel& model, const WorkspaceDesignOptions& options,
                                         const StructuralDamping& damping,
                                         const std::vector<std::optional<NominalPoint>>& nominal,
                                         JobDistribution* distribution, WorkspaceScheduleData* data,
                                         std::vector<SynthesisResult>* results,
                                         std::vector<WorkspaceNodeDesign>* records) {
  const SynthesisOptions& synthesis = options.design.synthesis;
  const BetweenNodeChecker checker(model, options, damping, *data);
  WorkspaceBetweenNodes out;
  out.points = checker.size();
  // The points around every node (those with it as a corner).
  std::vector<std::vector<int>> around(data->nodes.size());
  for (int i = 0; i < checker.size(); ++i) {
    for (int node : checker.point(i).corners) around[static_cast<std::size_t>(node)].push_back(i);
  }
  const auto schedule_of = [&] {
    SetWorkspaceNodeGains(*results, data);
    return WorkspaceSchedule::FromData(*data);
  };
  std::vector<std::pair<int, int>> tried;  // (node, start node) re-solves already made
  std::vector<ClosedLoopFigures> figures;
  for (int round = 0;; ++round) {
    const WorkspaceSchedule schedule = schedule_of();
    figures = checker.All(schedule, distribution);
    std::vector<int> failing;
    for (int i = 0; i < checker.size(); ++i) {
      if (!checker.Shortfall(figures[static_cast<std::size_t>(i)]).empty()) failing.push_back(i);
    }
    if (round == 0) out.failing_before = static_cast<int>(failing.size());
    if (failing.empty() || round == kMaxRounds || !options.warm_start) break;
    // The re-solves of this round: for each failing point, its most different pair, both ways.
    std::vector<std::pair<int, int>> tasks;
    for (int i : failing) {
      const auto [a, b] = MostDifferentPair(checker.point(i), nominal, *results);
      if (a < 0 || !Usable((*results)[a]) || !Usable((*results)[b])) continue;
      for (const std::pair<int, int>& task : {std::pair<int, int>{a, b}, std::pair<int, int>{b, a}}) {
        if (std::find(tried.begin(), tried.end(), task) == tried.end()) {
          tried.push_back(task);
          tasks.push_back(task);
        }
      }
    }
    if (tasks.empty()) break;
    out.rounds = round + 1;
    std::vector<ByteBuffer> bytes;
    distribution->RunJobs(
        static_cast<int>(tasks.size()),
        [&](int t) {
          const auto [node, from] = tasks[static_cast<std::size_t>(t)];
          ByteWriter writer;
          try {
            PutSynthesisResult(SynthesizeGains(nominal[node]->linear, options.design.actuator, synthesis,
                                               &(*results)[from].gains),
                               &writer);
          } catch (const InputError& e) {
            throw InputError(ResolveLabel(*data, node) + e.what());
          } catch (const std::exception& e) {
            throw std::runtime_error(ResolveLabel(*data, node) + e.what());
          }
          return std::move(writer.buffer());
        },
        nullptr, &bytes);
    out.resolves += static_cast<int>(tasks.size());
    for (std::size_t t = 0; t < tasks.size(); ++t) {  // in task order: deterministic
      const int node = tasks[t].first;
      ByteReader reader(bytes[t]);
      SynthesisResult candidate = GetSynthesisResult(&reader);
      if (!NodeMeetsTargets(synthesis, candidate)) continue;
      const std::vector<int>& near = around[static_cast<std::size_t>(node)];
      const Score before = checker.Around(schedule_of(), near);
      SynthesisResult saved = std::move((*results)[node]);
      candidate.iterations += saved.iterations;
      (*results)[node] = std::move(candidate);
      if (checker.Around(schedule_of(), near).BetterThan(before)) {
        ++out.accepted;
        (*records)[node].parent = tasks[t].second;
        (*records)[node].iterations = (*results)[node].iterations;
        (*records)[node].status = (*results)[node].status;
        (*records)[node].message = (*results)[node].message;
        (*records)[node].gain_norm = NormalizedGainNorm(nominal[node]->linear, (*results)[node].gains);
      } else {
        (*results)[node] = std::move(saved);
      }
    }
  }
  SetWorkspaceNodeGains(*results, data);
  // The figures after the pass (those of its last check).
  for (int i = 0; i < checker.size(); ++i) {
    const ClosedLoopFigures& f = figures[static_cast<std::size_t>(i)];
    out.spectral_abscissa = std::max(out.spectral_abscissa, f.spectral_abscissa);
    const double zeta = f.num_ee_modes > 0 ? f.min_ee_damping : 0.0;
    if (zeta < out.min_ee_damping) out.min_ee_damping = zeta, out.worst_at = checker.point(i).p;
    const std::string shortfall = checker.Shortfall(f);
    if (!shortfall.empty() && out.failing++ == 0) {
      const Eigen::Vector3d& p = checker.point(i).p;
      out.first_failing = "(" + FormatShortest(p.x()) + ", " + FormatShortest(p.y()) + ", " +
                          FormatShortest(p.z()) + ") m: " + shortfall;
    }
  }
  return out;
}

}  // namespace cdpm::detail

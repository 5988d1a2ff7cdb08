// Phase 1a of DesignSchedule (design_phases.h): samples inserted where the runtime's interpolation
// of the nominal lengths misses the IK between samples, around the active set's changes.
//
// Why: where the tension criterion's active set changes (a cable reaches or leaves a bound), L(s)
// has a kink, which a spline through uniform samples rounds off (redundant-eight: 10 mm at 16
// samples, 0.94 mm only at 160). A sample at the kink itself cuts that error to a few mm, and a
// second round of halving the intervals still off brings it under the tolerance with a fraction
// of the samples a uniform grid needs. The schedule format already takes non-uniform s.
#include <algorithm>
#include <map>

#include "cdpm/design/inverse_kinematics.h"
#include "cdpm/design/nominal_point.h"
#include "cdpm/design/number_format.h"
#include "cdpm/design/parallel_for.h"
#include "cdpm/runtime/schedule_interpolator.h"
#include "design_phases.h"

namespace cdpm::detail {
namespace {

// The bisection of an active-set change stops at this fraction of the trajectory's duration: a
// sample that far from the kink adds at most (slope jump × that) to the interpolation error.
constexpr double kKinkTimeTolerance = 1e-7;
// A candidate closer than this fraction of its interval to a sample is that sample.
constexpr double kMinSeparation = 1e-3;

// max |L interpolated − L IK| over the points between samples k and k+1, for every interval [m].
std::vector<double> IntervalLengthErrors(const DesignState& state) {
  const GainSchedule schedule = GainSchedule::FromData(BuildScheduleData(state));
  ScheduleWorkspace workspace(schedule);
  ScheduleEvaluation evaluation(schedule);
  std::vector<double> errors(state.plan.num_intervals, 0.0);
  for (int i = 0; i < state.plan.num_between(); ++i) {
    Evaluate(schedule, state.plan.between_times[i], &workspace, &evaluation);
    const double e = (evaluation.lengths - state.between_nominal[i].equilibrium.L).cwiseAbs().maxCoeff();
    double& worst = errors[state.plan.interval_of[i]];
    worst = std::max(worst, e);
  }
  return errors;
}

// Point masses only: a rigid platform's nominal points carry no active set (nominal_point.h), so
// its intervals never bracket a change.
Eigen::VectorXi BoundsAt(const DesignState& state, double t) {
  const TrajectoryPoint point = state.trajectory.Evaluate(t);
  return TensionBoundsKey(SolveInverseKinematicsCertified(state.model.point_mass(), point.position,
                                                          point.acceleration, state.options.ik)
                              .certificate);
}

// Where the active set leaves `from` between t0 (set `from`) and t1 (another set), by bisection.
double ActiveSetChange(const DesignState& state, double t0, double t1, const Eigen::VectorXi& from) {
  const double tolerance = kKinkTimeTolerance * state.plan.duration;
  while (t1 - t0 > tolerance) {
    const double mid = 0.5 * (t0 + t1);
    (BoundsAt(state, mid) == from ? t0 : t1) = mid;
  }
  return 0.5 * (t0 + t1);
}

struct Bracket {
  int interval;
  double t0, t1;
  const Eigen::VectorXi* from;
};

// The sample and between points of interval k in order, with their nominal points.
std::vector<std::pair<double, const NominalPoint*>> IntervalPoints(const DesignState& state, int k) {
  const SamplePlan& plan = state.plan;
  const int next = (k + 1) % plan.count;
  std::vector<std::pair<double, const NominalPoint*>> points{{plan.times[k], &state.nominal[k]}};
  for (int i = 0; i < plan.num_between(); ++i) {
    if (plan.interval_of[i] == k) points.push_back({plan.between_times[i], &state.between_nominal[i]});
  }
  points.push_back({next == 0 ? plan.duration : plan.times[next], &state.nominal[next]});
  return points;
}

bool HasActiveSetChange(const DesignState& state, int k) {
  const auto points = IntervalPoints(state, k);
  for (std::size_t j = 0; j + 1 < points.size(); ++j) {
    if (points[j].second->tension_bounds != points[j + 1].second->tension_bounds) return true;
  }
  return false;
}

// The times to insert into the failing intervals: every active-set change between neighbouring
// points of the interval (samples and the points between), else its midpoint.
std::vector<double> Insertions(const DesignState& state, const std::vector<int>& failing) {
  const SamplePlan& plan = state.plan;
  std::vector<Bracket> brackets;
  for (int k : failing) {
    const auto points = IntervalPoints(state, k);
    for (std::size_t j = 0; j + 1 < points.size(); ++j) {
      const Eigen::VectorXi& from = points[j].second->tension_bounds;
      if (from != points[j + 1].second->tension_bounds) {
        brackets.push_back({k, points[j].first, points[j + 1].first, &from});
      }
    }
  }
  std::vector<double> kinks(brackets.size());
  ParallelFor(static_cast<int>(brackets.size()), state.options.threads, [&](int b) {
    kinks[b] = ActiveSetChange(state, brackets[b].t0, brackets[b].t1, *brackets[b].from);
  });
  std::vector<double> times;
  for (int k : failing) {
    const double t0 = plan.times[k];
    const double t1 = (k + 1) % plan.count == 0 ? plan.duration : plan.times[k + 1];
    const double gap = kMinSeparation * (t1 - t0);
    bool inserted = false;
    for (std::size_t b = 0; b < brackets.size(); ++b) {
      if (brackets[b].interval != k || kinks[b] - t0 < gap || t1 - kinks[b] < gap) continue;
      times.push_back(kinks[b]);
      inserted = true;
    }
    if (!inserted) times.push_back(0.5 * (t0 + t1));
  }
  return times;
}

}  // namespace

void RefineSamples(DesignState* state) {
  const double tolerance = state->options.nominal_length_tolerance;
  if (!(tolerance > 0.0)) return;
  const int requested = state->plan.count;
  const int max_count = kMaxSampleFactor * requested;
  // Only on a trajectory along which the active set changes: the kinks are what uniform samples
  // cannot follow. A smooth trajectory sampled coarsely is left as requested (validate says so);
  // once kinks make the plan non-uniform, every interval off by more is refined (the natural
  // spline's end intervals too: L'' is not 0 there, the acceleration term of the IK).
  bool kinks = false;
  for (int k = 0; k < state->plan.num_intervals && !kinks; ++k) kinks = HasActiveSetChange(*state, k);
  if (!kinks) return;
  double worst = 0.0;
  for (;;) {
    const std::vector<double> errors = IntervalLengthErrors(*state);
    std::vector<int> failing;
    for (int k = 0; k < state->plan.num_intervals; ++k) {
      if (errors[k] > tolerance) failing.push_back(k);
    }
    worst = errors.empty() ? 0.0 : *std::max_element(errors.begin(), errors.end());
    if (failing.empty()) break;
    const std::vector<double> inserted = Insertions(*state, failing);
    if (state->plan.count + static_cast<int>(inserted.size()) > max_count) {
      state->design.notes.push_back(
          "samples: the interpolated nominal lengths miss the IK by " + FormatSignificant(1e3 * worst, 3) +
          " mm between samples, and " + std::to_string(max_count) +
          " samples (the refinement's limit) would not be enough to bring them under " +
          FormatSignificant(1e3 * tolerance, 3) + " mm");
      break;
    }
    std::map<double, NominalPoint> known;
    for (int k = 0; k < state->plan.count; ++k) known.emplace(state->plan.times[k], state->nominal[k]);
    for (int i = 0; i < state->plan.num_between(); ++i) {
      known.emplace(state->plan.between_times[i], state->between_nominal[i]);
    }
    std::vector<double> times = state->plan.times;
    times.insert(times.end(), inserted.begin(), inserted.end());
    std::sort(times.begin(), times.end());
    state->plan = MakeSamplePlan(state->trajectory, std::move(times));
    ComputeNominals(state, &known);
  }
  const int count = state->plan.count;
  state->smoothed.assign(count, false);
  state->repair_margin.assign(count, 0.0);
  if (count > requested) {
    state->design.notes.push_back(
        "samples: " + std::to_string(count - requested) + " inserted (" + std::to_string(count) +
        " in all) where the interpolated nominal lengths missed the IK by more than " +
        FormatSignificant(1e3 * tolerance, 3) + " mm between samples, at the tension bounds' changes or "
        "halfway; now " + FormatSignificant(1e3 * worst, 3) + " mm at most");
  }
}

}  // namespace cdpm::detail

// Phases 4–6 of DesignSchedule (design_phases.h): the schedule of the current gains, every figure
// recomputed at and between the samples (or kept from the same point with the same gains, bit for
// bit), and the verdict.
#include <algorithm>
#include <optional>
#include <vector>

#include "cdpm/design/closed_loop_criteria.h"
#include "cdpm/design/number_format.h"
#include "cdpm/design/parallel_for.h"
#include "cdpm/design/scheduled_gains.h"
#include "cdpm/runtime/schedule_interpolator.h"
#include "design_phases.h"

namespace cdpm::detail {

ScheduleData BuildScheduleData(const DesignState& state) {
  const SamplePlan& plan = state.plan;
  const DesignOptions& options = state.options;
  ScheduleData data;
  data.robot = state.model.robot();
  data.actuator = options.actuator.kind;
  data.winch_lag = options.actuator.winch_lag;
  data.variable = "time";
  data.s_min = 0.0;
  data.s_max = plan.periodic ? plan.duration : plan.times.back();
  data.periodic = plan.periodic;
  data.interpolation = options.interpolation;
  data.nominal_interpolation = options.nominal_interpolation;
  data.sensors = ScheduleSensorsOf(options.synthesis.sensors);
  data.samples.resize(plan.count);
  const int N = state.model.num_cables();
  const bool have_gains = !state.results.empty();  // before the synthesis: zero gains
  for (int k = 0; k < plan.count; ++k) {
    const Equilibrium& eq = state.nominal[k].equilibrium;
    ScheduleSample& sample = data.samples[k];
    const Gains gains = have_gains ? state.results[k].gains
                                   : Gains{Eigen::MatrixXd::Zero(N, N), Eigen::VectorXd::Zero(N),
                                           Eigen::MatrixXd::Zero(N, N),
                                           Eigen::MatrixXd::Zero(N, state.model.is_platform() ? 6 : 3)};
    sample.s = plan.times[k];
    sample.ee_position = eq.ee_position();
    if (state.model.is_platform()) sample.ee_orientation = state.nominal[k].ee_rotation_vector();
    sample.lengths = eq.L;
    sample.tensions_ref = eq.tension_ee_end;
    sample.K_T = gains.K_T;
    sample.K_L = options.actuator.kind == ActuatorKind::kLength ? Eigen::VectorXd::Zero(N) : gains.K_L;
    if (data.sensors.anchor_tension) {
      sample.K_A = gains.K_A;
      sample.anchor_tensions_ref = eq.tension_anchor_end;
    }
    if (data.sensors.ee_velocity) {
      sample.K_V = gains.K_V;
      // v_ref: the nominal EE velocity (the feedback acts on the deviation from the motion); a
      // platform's twist [v_G; ω], ω in the world frame (docs/schedule-format.md).
      sample.ee_velocity_ref = state.trajectory.Evaluate(sample.s).velocity;
      if (state.model.is_platform()) {
        const Eigen::Vector3d v = sample.ee_velocity_ref;
        const Eigen::Vector3d omega =
            state.trajectory.EvaluateOrientation(sample.s, state.model.platform().platform().orientation)
                .angular_velocity;
        sample.ee_velocity_ref.resize(6);
        sample.ee_velocity_ref << v, omega;
      }
    }
  }
  return data;
}

// The figures are filled by Check.
void FillSchedule(DesignState* state) {
  ScheduleDesign& design = state->design;
  const int count = state->plan.count;
  design.schedule = BuildScheduleData(*state);
  design.samples.resize(count);
  for (int k = 0; k < count; ++k) {
    const ScheduleSample& sample = design.schedule.samples[k];
    const SynthesisResult& result = state->results[k];
    SampleDesign& out = design.samples[k];
    out.s = sample.s;
    out.desired = state->trajectory.Evaluate(sample.s);
    out.ee_position = sample.ee_position;
    out.lengths = sample.lengths;
    out.tensions_ref = sample.tensions_ref;
    out.gains = GainsOf(sample);
    out.gain_norm = NormalizedGainNorm(state->Linear(k), out.gains);
    out.status = result.status;
    out.message = result.message;
    out.iterations = result.iterations;
    out.smoothed = state->smoothed[k];
  }
}

ClosedLoopFigures BetweenFigures(const DesignState& state, const GainSchedule& schedule, int i) {
  ScheduleWorkspace workspace(schedule);
  ScheduleEvaluation evaluation(schedule);
  Evaluate(schedule, state.plan.between_times[i], &workspace, &evaluation);
  const Gains gains = GainsOf(evaluation);
  if (std::optional<ClosedLoopFigures> known = state.between_figures.Find(i, gains)) {
    return *std::move(known);
  }
  ClosedLoopFigures figures = AnalyzeClosedLoop(state.between_nominal[i].linear, state.options.actuator,
                                                gains, state.options.synthesis.participation_min);
  state.between_figures.Add(i, gains, figures);
  return figures;
}

// The repair calls it serially, candidate after candidate: its points are analysed one per
// thread, in order, and it stops after the first group with a failing point (the answer of a
// point-by-point scan; at most threads − 1 points more).
bool IntervalPasses(const DesignState& state, const GainSchedule& schedule, int k) {
  const SamplePlan& plan = state.plan;
  std::vector<int> points;
  for (int i = 0; i < plan.num_between(); ++i) {
    if (plan.interval_of[i] == k) points.push_back(i);
  }
  const int group = std::max(1, state.options.threads);
  std::vector<ClosedLoopFigures> figures(points.size());
  for (std::size_t first = 0; first < points.size(); first += group) {
    const int size = static_cast<int>(std::min<std::size_t>(group, points.size() - first));
    ParallelFor(size, group, [&](int j) {
      figures[first + j] = BetweenFigures(state, schedule, points[first + j]);
    });
    for (int j = 0; j < size; ++j) {
      if (!PointShortfall(figures[first + j], state.Targets(), state.options.synthesis.participation_min)
               .empty()) {
        return false;
      }
    }
  }
  return true;
}

// At the samples, and between them with the gains the runtime interpolates there.
void Check(DesignState* state) {
  ScheduleDesign& design = state->design;
  const GainSchedule interpolated = GainSchedule::FromData(design.schedule);
  const int count = state->plan.count, num_between = state->plan.num_between();
  const double participation_min = state->options.synthesis.participation_min;
  design.midpoints.resize(num_between);
  state->progress.Start("validation", count + num_between);
  ParallelFor(count + num_between, state->options.threads, [&](int task) {
    if (task < count) {
      SampleDesign& out = design.samples[task];
      // The synthesis' figures are AnalyzeClosedLoop of this model, actuator and π_min: for the
      // same gains bit for bit, recomputing them would give the same bits.
      const SynthesisResult& result = state->results[task];
      out.figures = SameGains(out.gains, result.gains)
                        ? result.figures
                        : AnalyzeClosedLoop(state->Linear(task), state->options.actuator, out.gains,
                                            participation_min);
    } else {
      const int i = task - count;
      MidpointCheck& out = design.midpoints[i];
      out.s = state->plan.between_times[i];
      out.interval = state->plan.interval_of[i];
      out.figures = BetweenFigures(*state, interpolated, i);
    }
    state->progress.Tick();
  });
}

void Judge(DesignState* state) {
  const SynthesisOptions& synthesis = state->options.synthesis;
  ScheduleDesign& design = state->design;
  const int count = state->plan.count;
  for (int k = 0; k < count; ++k) {
    SampleDesign& out = design.samples[k];
    design.schedule.samples[k].min_ee_damping = out.figures.min_ee_damping;
    design.schedule.samples[k].spectral_abscissa = out.figures.spectral_abscissa;
    const std::string where = "sample " + std::to_string(k) + " (t = " + TimeText(out.s) + " s)";
    if (!Usable(state->results[k])) {
      design.failures.push_back(where + ": synthesis " + ToString(out.status) + ": " + out.message);
    } else if (const std::string v = ConstraintViolation(synthesis, out.figures); !v.empty()) {
      design.failures.push_back(where + ": " + v);
    } else if (const std::string c = PointShortfall(out.figures, state->Targets(),
                                                    synthesis.participation_min);
               !c.empty()) {
      design.failures.push_back(where + ": " + c);
    } else if (out.status == SynthesisStatus::kMaxIterations) {
      design.notes.push_back(where + ": iteration limit reached (constraints met): " + out.message);
    }
    const int next = (k + 1) % count;
    if (next == 0 && !state->plan.periodic) continue;
    out.change_to_next = RelativeDifference(state->Normalized(k), state->Normalized(next));
    if (out.change_to_next > state->options.jump_threshold) {
      design.notes.push_back("gain jump between samples " + std::to_string(k) + " and " +
                             std::to_string(next) + ": " + FormatFixed(100 * out.change_to_next, 1) +
                             "% of the gain norm");
    }
  }
  // Between samples: the validation's criteria at the validation's points (closed_loop_criteria.h),
  // so a schedule without failures passes its closed-loop scan.
  for (const MidpointCheck& mid : design.midpoints) {
    if (const std::string c = PointShortfall(mid.figures, state->Targets(), synthesis.participation_min);
        !c.empty()) {
      design.failures.push_back("between samples " + std::to_string(mid.interval) + " and " +
                                std::to_string((mid.interval + 1) % count) + " at t = " +
                                TimeText(mid.s) + " s: with the interpolated gains, " + c);
    }
  }
}

}  // namespace cdpm::detail

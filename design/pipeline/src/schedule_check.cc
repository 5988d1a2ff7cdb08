// Phases 4–6 of DesignSchedule (design_phases.h): the schedule of the current gains, every figure
// recomputed from scratch at and between the samples, and the verdict.
#include "cdpm/design/number_format.h"
#include "cdpm/design/parallel_for.h"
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
  data.samples.resize(plan.count);
  for (int k = 0; k < plan.count; ++k) {
    const Equilibrium& eq = state.nominal[k].equilibrium;
    ScheduleSample& sample = data.samples[k];
    sample.s = plan.times[k];
    sample.ee_position = eq.ee_position();
    sample.lengths = eq.L;
    sample.tensions_ref = eq.tension_ee_end;
    sample.K_T = state.results[k].gains.K_T;
    sample.K_L = options.actuator.kind == ActuatorKind::kLength
                     ? Eigen::VectorXd::Zero(state.model.num_cables())
                     : state.results[k].gains.K_L;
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
    out.gains = Gains{sample.K_T, sample.K_L};
    out.gain_norm = NormalizedGainNorm(state->Linear(k), out.gains);
    out.status = result.status;
    out.message = result.message;
    out.iterations = result.iterations;
    out.smoothed = state->smoothed[k];
  }
}

ClosedLoopFigures MidpointFigures(const DesignState& state, const GainSchedule& schedule, int k) {
  ScheduleWorkspace workspace(schedule);
  ScheduleEvaluation evaluation(schedule);
  Evaluate(schedule, state.plan.mid_times[k], &workspace, &evaluation);
  return AnalyzeClosedLoop(state.mid_nominal[k].linear, state.options.actuator,
                           Gains{evaluation.K_T, evaluation.K_L},
                           state.options.synthesis.participation_min);
}

// At the samples, and between them with the gains the runtime interpolates there.
void Check(DesignState* state) {
  ScheduleDesign& design = state->design;
  const GainSchedule interpolated = GainSchedule::FromData(design.schedule);
  const int count = state->plan.count, num_midpoints = state->plan.num_midpoints();
  const double participation_min = state->options.synthesis.participation_min;
  design.midpoints.resize(num_midpoints);
  state->progress.Start("validation", count + num_midpoints);
  ParallelFor(count + num_midpoints, state->options.threads, [&](int task) {
    if (task < count) {
      SampleDesign& out = design.samples[task];
      out.figures = AnalyzeClosedLoop(state->Linear(task), state->options.actuator, out.gains,
                                      participation_min);
    } else {
      const int k = task - count;
      design.midpoints[k].s = state->plan.mid_times[k];
      design.midpoints[k].figures = MidpointFigures(*state, interpolated, k);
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
  // Between samples: instability is a failure; a floor missed by the interpolated gains is a
  // note (the optimiser never saw these points; more samples bring them closer).
  for (const MidpointCheck& mid : design.midpoints) {
    const std::string where = "between samples at t = " + TimeText(mid.s) + " s: ";
    if (!mid.figures.stable) {
      design.failures.push_back(where + "the interpolated gains are not strictly stable "
                                "(spectral abscissa " +
                                FormatSignificant(mid.figures.spectral_abscissa, 3) + " 1/s)");
    } else if (const std::string v = ConstraintViolation(synthesis, mid.figures); !v.empty()) {
      design.notes.push_back(where + "with the interpolated gains, " + v);
    }
  }
}

}  // namespace cdpm::detail

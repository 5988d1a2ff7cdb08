// The gain synthesis driver: the optimiser runs (reduced, then full model) and their result; the
// setup, unit conversion and constraint check are synthesis_setup.h, the decentralised gain scan
// (the baseline, and the optimiser's start) decentralized_scan.h.
#include "cdpm/design/gain_synthesis.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>

#include "cdpm/runtime/demand.h"
#include "decentralized_scan.h"
#include "energy_evaluator.h"
#include "first_order_plant.h"
#include "nlp.h"
#include "spectrum.h"
#include "synthesis_option_check.h"
#include "synthesis_problem.h"
#include "synthesis_setup.h"

namespace cdpm {
namespace {

using detail::EnergyEvaluator;
using detail::GainLayout;
using detail::NlpCode;
using detail::NlpOutcome;
using detail::ProblemSpec;
using detail::Setup;
using detail::MakeSetup;
using detail::Violation;
using detail::FiguresText;
using detail::Spectrum;
using detail::SynthesisProblem;

// min-vibration: the optimiser's tolerance on J/J(k₀) and on the gains (relative). J is used to
// rank designs at 1e-2 (smoothing_max_loss) and its reduced-model value is itself 1e-3 off the
// full model's, so iterating it to 1e-8 bought nothing but evaluations (docs/synthesis.md,
// "Cost of the min-vibration goal").
constexpr double kEnergyTolerance = 1e-6;

NlpOutcome Solve(const Setup& setup, detail::Nlp& nlp, const Eigen::VectorXd& x0) {
  detail::NlpSettings settings;
  settings.max_iterations = setup.options.max_iterations;
  settings.tolerance = setup.options.goal == SynthesisGoal::kMinVibration
                           ? std::max(setup.options.tolerance, kEnergyTolerance)
                           : setup.options.tolerance;
  settings.cobyla_start = setup.options.nlopt_cobyla_start;
  return setup.options.solver == SolverBackend::kIpopt ? detail::SolveWithIpopt(nlp, x0, settings)
                                                       : detail::SolveWithNlopt(nlp, x0, settings);
}

ProblemSpec BaseSpec(const Setup& setup) {
  ProblemSpec spec;
  spec.stability_margin = setup.options.stability_margin;
  spec.participation_min = setup.options.participation_min;
  spec.gain_bound = setup.options.gain_bound;
  spec.leak_min = setup.options.leak_min;
  spec.leak_max = setup.options.leak_max;
  return spec;
}

struct GoalRun {
  Eigen::VectorXd k;
  NlpOutcome outcome;  // of the run that produced k
  int iterations = 0;
  int evaluations = 0;
};

// Runs one epigraph problem (maximise t) from k0.
GoalRun RunEpigraph(const Setup& setup, Spectrum* spectrum, const ProblemSpec& spec,
                    const Eigen::VectorXd& k0) {
  SynthesisProblem problem(spectrum, setup.layout, spec);
  double t0 = 0.0;
  if (!problem.EpigraphStart(k0, &t0)) t0 = 0.0;
  Eigen::VectorXd x0(k0.size() + 1);
  x0 << k0, t0;
  GoalRun run;
  run.outcome = Solve(setup, problem, x0);
  run.k = run.outcome.x.head(k0.size());
  run.iterations = run.outcome.iterations;
  return run;
}

// min-vibration: minimise J(k)/J(k0) + μ ½‖k − k_w‖² / ‖k_w‖² from k0 (a strictly stable start),
// with k_w the warm start (μ = 0 without one).
GoalRun RunEnergy(const Setup& setup, Spectrum* spectrum, EnergyEvaluator* energy,
                  ProblemSpec spec, const Eigen::VectorXd& k0, const Eigen::VectorXd* anchor) {
  Eigen::MatrixXd K_T;
  Eigen::VectorXd K_L;
  setup.layout.Unpack(k0, &K_T, &K_L);
  double j0 = 0.0;
  spec.energy = energy;
  spec.energy_scale =
      energy->Evaluate(K_T, K_L, &j0, nullptr, nullptr) && j0 > 0.0 ? j0 : 1.0;
  if (anchor != nullptr && setup.options.vibration_continuity > 0.0) {
    spec.anchor = *anchor;
    spec.anchor_weight = setup.options.vibration_continuity;
  }
  SynthesisProblem problem(spectrum, setup.layout, spec);
  GoalRun run;
  run.outcome = Solve(setup, problem, k0);
  run.k = run.outcome.x;
  run.iterations = run.outcome.iterations;
  return run;
}

GoalRun RunNorm(const Setup& setup, Spectrum* spectrum, ProblemSpec spec,
                const Eigen::VectorXd& k0) {
  spec.minimise_norm = true;
  spec.norm_scale = std::max(k0.norm(), 1.0);
  SynthesisProblem problem(spectrum, setup.layout, spec);
  GoalRun run;
  run.outcome = Solve(setup, problem, k0);
  run.k = run.outcome.x;
  run.iterations = run.outcome.iterations;
  return run;
}

// min ζ, min σ over the EE modes and the spectral abscissa of the spectrum at k.
struct Minima {
  double damping = 1.0;
  double decay = std::numeric_limits<double>::infinity();
  double abscissa = 0.0;
};
bool MinimaAt(const Setup& setup, Spectrum* spectrum, const Eigen::VectorXd& k, Minima* out) {
  Eigen::MatrixXd K_T;
  Eigen::VectorXd K_L;
  setup.layout.Unpack(k, &K_T, &K_L);
  if (!spectrum->Decompose(K_T, K_L)) return false;
  *out = Minima{};
  out->abscissa = spectrum->spectral_abscissa();
  for (const detail::SpectrumMode& mode : spectrum->modes()) {
    if (mode.participation < setup.options.participation_min) continue;
    out->damping = std::min(out->damping, mode.damping);
    out->decay = std::min(out->decay, mode.decay);
  }
  return true;
}

// Extra margins on the floors while optimising on a reduced model, so that its truncation
// error (measured ~1e-3 on σ and ζ at the paper case) does not fail the full-model check and
// force the (~20x more expensive) full-model continuation.
struct FloorMargins {
  double damping = 0.0;
  double decay = 0.0;      // [1/s]
  double stability = 0.0;  // added to stability_margin [1/s]
};
constexpr FloorMargins kReducedMargins{2e-3, 1e-2};
// min-vibration: re-solves on the reduced model with margins corrected by the full model's
// shortfall (SynthesizeGains), and the extra stability margin per round beyond the measured
// full-model abscissa [1/s].
constexpr int kMarginRounds = 3;
constexpr double kStabilityMarginStep = 1e-3;

GoalRun RunGoal(const Setup& setup, Spectrum* spectrum, EnergyEvaluator* energy,
                const Eigen::VectorXd& k0, FloorMargins margins,
                const Eigen::VectorXd* anchor = nullptr) {
  SynthesisOptions o = setup.options;
  o.decay_min += margins.decay;
  o.damping_target += margins.damping;
  ProblemSpec spec = BaseSpec(setup);
  spec.stability_margin += margins.stability;
  GoalRun run;
  switch (o.goal) {
    case SynthesisGoal::kMaxDamping: {
      spec.epigraph = ProblemSpec::Epigraph::kDamping;
      spec.decay_floor = o.decay_min;
      run = RunEpigraph(setup, spectrum, spec, k0);
      Minima at;
      if (o.tie_tolerance <= 0.0 || run.outcome.code != NlpCode::kConverged ||
          !MinimaAt(setup, spectrum, run.k, &at)) {
        break;
      }
      // Phase 2: the smallest gain norm keeping min ζ >= ζ* − tie_tolerance.
      ProblemSpec tie = BaseSpec(setup);
      tie.damping_floor = at.damping - o.tie_tolerance;
      tie.decay_floor = o.decay_min;
      GoalRun second = RunNorm(setup, spectrum, tie, run.k);
      if (second.outcome.code == NlpCode::kConverged) {
        second.iterations += run.iterations;
        run = second;
      } else {
        run.iterations += second.iterations;
      }
      break;
    }
    case SynthesisGoal::kMaxDecay:
      spec.epigraph = ProblemSpec::Epigraph::kDecay;
      spec.damping_floor = o.damping_target;
      run = RunEpigraph(setup, spectrum, spec, k0);
      break;
    case SynthesisGoal::kMinEffort:
      spec.damping_floor = o.damping_target;
      run = RunNorm(setup, spectrum, spec, k0);
      break;
    case SynthesisGoal::kMinVibration:
      CDPM_DEMAND(energy != nullptr);
      spec.damping_floor = o.damping_target;
      spec.decay_floor = o.decay_min;
      run = RunEnergy(setup, spectrum, energy, spec, k0, anchor);
      break;
  }
  return run;
}

SynthesisResult Finish(const Setup& setup, const GoalRun& run, int evaluations,
                       const char* what) {
  SynthesisResult result;
  result.gains = ToPhysical(setup, run.k);
  result.figures = AnalyzeClosedLoop(setup.model, setup.actuator, result.gains,
                                     setup.options.participation_min);
  result.native_code = run.outcome.native_code;
  result.iterations = run.iterations;
  result.evaluations = evaluations;
  if (setup.options.goal == SynthesisGoal::kMinVibration) {
    result.vibration_energy =
        VibrationEnergy(setup.model, setup.actuator, result.gains, setup.options.vibration,
                        setup.options.nominal_length_rate);
  }
  const std::string violation = Violation(setup.options, result.figures);
  std::string head = std::string(SynthesisGoalName(setup.options.goal)) + " (" + what + "): ";
  switch (run.outcome.code) {
    case NlpCode::kConverged:
      result.status = violation.empty() ? SynthesisStatus::kConverged : SynthesisStatus::kInfeasible;
      break;
    case NlpCode::kMaxIterations: result.status = SynthesisStatus::kMaxIterations; break;
    case NlpCode::kInfeasible: result.status = SynthesisStatus::kInfeasible; break;
    case NlpCode::kFailed: result.status = SynthesisStatus::kFailed; break;
  }
  if (result.status == SynthesisStatus::kInfeasible) {
    head += "no gains within the bounds meet the constraints (" +
            (violation.empty() ? std::string("see the figures") : violation) + "); ";
  } else if (!violation.empty()) {
    head += violation + "; ";
  }
  std::string energy;
  if (std::isfinite(result.vibration_energy) || setup.options.goal == SynthesisGoal::kMinVibration) {
    char text[64];
    std::snprintf(text, sizeof(text), ", vibration energy J %.6g", result.vibration_energy);
    energy = text;
  }
  result.message = head + FiguresText(result.figures) + energy + "; " + run.outcome.message;
  return result;
}

// A result that is not a clean optimum (infeasible, failed, or converged but violating the
// constraints on the full model) is never returned less stable than the points the synthesis
// was given: its start (warm start or decentralised scan) and the same leak with zero tension
// feedback. Of the result and these, the one meeting the constraints wins, else the smallest
// spectral abscissa (ties keep the optimiser's point); the message says what was kept and why.
SynthesisResult KeepMostStable(const Setup& setup, SynthesisResult result, const Eigen::VectorXd& k0,
                               const char* start_name) {
  const auto clean = [&](const SynthesisResult& r) {
    return r.status == SynthesisStatus::kConverged && Violation(setup.options, r.figures).empty();
  };
  if (clean(result)) return result;
  Eigen::MatrixXd K_T;
  Eigen::VectorXd K_L;
  setup.layout.Unpack(k0, &K_T, &K_L);
  struct Candidate {
    const char* name;
    Eigen::VectorXd k;
  };
  const Candidate candidates[] = {
      {start_name, k0},
      {"zero feedback (leak only)", setup.layout.Pack(Eigen::MatrixXd::Zero(K_T.rows(), K_T.cols()), K_L)}};
  const auto meets = [&](const ClosedLoopFigures& f) {
    return f.stable && Violation(setup.options, f).empty();
  };
  std::optional<SynthesisResult> kept;
  for (const Candidate& candidate : candidates) {
    GoalRun run;
    run.k = candidate.k;
    run.outcome.code = NlpCode::kInfeasible;
    SynthesisResult trial = Finish(setup, run, result.evaluations, candidate.name);
    const ClosedLoopFigures& best = kept ? kept->figures : result.figures;
    const bool better = meets(trial.figures)
                            ? !meets(best)
                            : !meets(best) && trial.figures.spectral_abscissa < best.spectral_abscissa;
    if (better) kept = std::move(trial);
  }
  if (!kept) return result;
  char text[240];
  std::snprintf(text, sizeof(text),
                "kept a start point: the optimiser's point (%s) has spectral abscissa %.4g 1/s%s; ",
                ToString(result.status), result.figures.spectral_abscissa,
                meets(kept->figures) ? ", the start meets the constraints" : ", the start is more stable");
  kept->status = meets(kept->figures) ? SynthesisStatus::kMaxIterations : SynthesisStatus::kInfeasible;
  kept->native_code = result.native_code;
  kept->full_model_continued = result.full_model_continued;
  kept->iterations = result.iterations;
  kept->message = text + kept->message + " (optimiser: " + result.message + ")";
  return *kept;
}

}  // namespace

SynthesisResult SynthesizeGains(const LinearModel& model, const ActuatorModel& actuator,
                                const SynthesisOptions& options, const Gains* warm_start) {
  Setup setup = MakeSetup(model, actuator, options);
  const int N = model.num_cables();
  const double unit = 1.0 / setup.d_ref;
  Spectrum reduced(model,
                   detail::ModalPlant(model,
                                      {options.modal_cutoff_hz,
                                       options.modal_cutoff_hz > 0 ? options.modal_coupling_min : 0.0},
                                      unit, options.sensors),
                   actuator);
  std::optional<EnergyEvaluator> reduced_energy;
  if (options.goal == SynthesisGoal::kMinVibration) {
    reduced_energy.emplace(model, reduced.plant(), actuator, options.vibration,
                           options.nominal_length_rate);
  }
  EnergyEvaluator* reduced_j = reduced_energy ? &*reduced_energy : nullptr;
  const bool is_reduced = reduced.plant().num_states() < 2 * model.num_dofs();

  Eigen::VectorXd k0;
  std::optional<Eigen::VectorXd> anchor;  // min-vibration's continuity term (RunEnergy)
  if (warm_start != nullptr) {
    warm_start->Validate(N, "warm_start");
    k0 = FromPhysical(setup, *warm_start);
  } else {
    const double leak = std::clamp(2.0 * options.decay_min, options.leak_min, options.leak_max);
    const double g = detail::ScanDecentralized(setup, &reduced, reduced_j, leak).g;
    k0 = setup.layout.Pack(Decentralized(setup.layout, g), Eigen::VectorXd::Constant(N, leak));
  }
  {  // clamp into the bounds
    SynthesisProblem bounds(&reduced, setup.layout, [&] {
      ProblemSpec s = BaseSpec(setup);
      s.minimise_norm = true;
      return s;
    }());
    k0 = k0.cwiseMax(bounds.lower()).cwiseMin(bounds.upper());
  }
  if (warm_start != nullptr) anchor = k0;
  // Reduced-model evaluations are cheap (0.06 ms vs 3.5 ms at the paper case): 3x the budget.
  Setup reduced_setup = setup;
  if (is_reduced) reduced_setup.options.max_iterations *= 3;
  const Eigen::VectorXd* anchor_k = anchor ? &*anchor : nullptr;
  FloorMargins margins = is_reduced ? kReducedMargins : FloorMargins{};
  GoalRun run = RunGoal(reduced_setup, &reduced, reduced_j, k0, margins, anchor_k);
  SynthesisResult result = Finish(setup, run, reduced.decompositions(), is_reduced ? "reduced model" : "full model");
  // The full-model continuation cannot start where the full model is unstable (J undefined):
  // min-vibration then starts it from the last reduced solution the full model found stable,
  // else from k0.
  Eigen::VectorXd continuation_start = k0;
  if (result.figures.stable) continuation_start = run.k;
  if (is_reduced && options.goal == SynthesisGoal::kMinVibration) {
    // min-vibration drives the floors to be active at gains where the reduced model's ζ is up to
    // 0.05 above the full model's (docs/synthesis.md, "Cost of the min-vibration goal"): add the
    // full model's measured shortfall to the reduced margins and re-solve on the reduced model from
    // there, before resorting to the (~100x dearer per evaluation) full-model continuation.
    int iterations = run.iterations;
    for (int round = 0; round < kMarginRounds; ++round) {
      if (Violation(options, result.figures).empty() &&
          result.status == SynthesisStatus::kConverged) {
        break;
      }
      const ClosedLoopFigures& f = result.figures;
      FloorMargins next = margins;
      if (f.num_ee_modes > 0 && f.min_ee_damping < options.damping_target + kReducedMargins.damping) {
        next.damping += options.damping_target + kReducedMargins.damping - f.min_ee_damping;
      }
      if (f.num_ee_modes > 0 && f.min_ee_decay < options.decay_min + kReducedMargins.decay) {
        next.decay += options.decay_min + kReducedMargins.decay - f.min_ee_decay;
      }
      if (f.spectral_abscissa > -options.stability_margin) {
        next.stability += f.spectral_abscissa + kStabilityMarginStep;
      }
      const bool tighter = next.damping > margins.damping || next.decay > margins.decay ||
                           next.stability > margins.stability;
      if (!tighter && result.status == SynthesisStatus::kConverged) break;
      margins = next;
      GoalRun again = RunGoal(reduced_setup, &reduced, reduced_j, run.k, margins, anchor_k);
      iterations += again.iterations;
      again.iterations = iterations;
      run = again;
      result = Finish(setup, run, reduced.decompositions(), "reduced model, corrected margins");
      if (result.figures.stable) continuation_start = run.k;
    }
  }
  if (is_reduced && !options.full_model_continuation &&
      (!Violation(options, result.figures).empty() || result.status != SynthesisStatus::kConverged)) {
    result.status = SynthesisStatus::kFailed;
    result.message += " (the full-model continuation is off: not continued)";
    result.full_model_skipped = true;
    return result;
  }
  if (is_reduced && (!Violation(options, result.figures).empty() ||
                     result.status != SynthesisStatus::kConverged)) {
    // The truncated model missed something: continue on the full model from here.
    // min-vibration's J on the full model too: the reduced model's J does not see the modes it
    // lacks approach instability (measured: a continuation on it ended at abscissa −1e-6 1/s with
    // the full model's J 70x the chain's, docs/synthesis.md "Cost of the min-vibration goal").
    Spectrum full(model, detail::ModalPlant(model, {}, unit, options.sensors), actuator);
    std::optional<EnergyEvaluator> full_energy;
    if (options.goal == SynthesisGoal::kMinVibration) {
      full_energy.emplace(model, full.plant(), actuator, options.vibration,
                          options.nominal_length_rate);
    }
    const Eigen::VectorXd& from =
        options.goal == SynthesisGoal::kMinVibration ? continuation_start : run.k;
    GoalRun polish = RunGoal(setup, &full, full_energy ? &*full_energy : nullptr, from,
                             FloorMargins{}, anchor_k);
    polish.iterations += run.iterations;
    result = Finish(setup, polish, reduced.decompositions() + full.decompositions(),
                    "reduced, then full model");
    result.full_model_continued = true;
  }
  return KeepMostStable(setup, std::move(result), k0,
                        warm_start != nullptr ? "warm start" : "decentralised start");
}

SynthesisResult ScanDecentralizedGain(const LinearModel& model, const ActuatorModel& actuator,
                                      const SynthesisOptions& options, double leak) {
  Setup setup = MakeSetup(model, actuator, options);
  detail::RequireSynthesisOption(std::isfinite(leak) && leak >= 0.0, "leak", leak,
                                 "must be >= 0 [1/s]");
  setup.layout.structure = GainStructure::kDiagonal;
  setup.layout.leak_free = false;
  // The baseline feeds back the EE-end tensions alone, whatever the options' sensor set.
  setup.options.sensors = SensorSet{};
  setup.layout.anchor_tension = setup.layout.ee_velocity = false;
  setup.column_scale = Eigen::VectorXd::Constant(model.num_cables(), setup.d_ref);
  setup.layout.leak_fixed = actuator.kind == ActuatorKind::kRate ? leak : 0.0;
  Spectrum full(model, detail::ModalPlant(model, {}, 1.0 / setup.d_ref), actuator);
  std::optional<EnergyEvaluator> full_energy;
  if (options.goal == SynthesisGoal::kMinVibration) {
    full_energy.emplace(model, full.plant(), actuator, options.vibration,
                        options.nominal_length_rate);
  }
  const detail::ScanOutcome scan = detail::ScanDecentralized(setup, &full, full_energy ? &*full_energy : nullptr, leak);
  GoalRun run;
  run.k = Eigen::VectorXd::Constant(model.num_cables(), scan.g);
  run.iterations = scan.evaluations;
  run.outcome.code = scan.feasible ? NlpCode::kConverged : NlpCode::kInfeasible;
  char text[160];
  std::snprintf(text, sizeof(text), "decentralised scan: K_T = g·I with g = %.6g m/(s·N)%s, leak %.6g 1/s",
                scan.g / setup.d_ref, actuator.kind == ActuatorKind::kRate ? "" : " (m/N)",
                setup.layout.leak_fixed);
  run.outcome.message = text;
  return Finish(setup, run, scan.evaluations, "scan");
}

}  // namespace cdpm

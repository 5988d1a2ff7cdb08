#include "cdpm/design/schedule_synthesis.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <mutex>

#include "cdpm/design/fe_model.h"
#include "cdpm/design/linearization.h"
#include "cdpm/design/version.h"
#include "cdpm/runtime/demand.h"
#include "cdpm/runtime/input_error.h"
#include "cdpm/runtime/schedule_interpolator.h"
#include "json/json_field.h"
#include "synthesis_pipeline/mumps_serialization.h"
#include "synthesis_pipeline/parallel.h"

namespace cdpm {
namespace {

using Clock = std::chrono::steady_clock;
using detail::ShortestDouble;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// A relative figure is compared with a target the optimiser holds as an active constraint with
// its own tolerance (1e-8); stability is never given any tolerance.
constexpr double kTargetRelativeTolerance = 1e-6;

std::string Fixed(double value, int digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, value);
  return buffer;
}

std::string Sci(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.3g", value);
  return buffer;
}

template <typename T>
[[noreturn]] void FailOption(const char* field, T value, const std::string& rule) {
  std::string text;
  if constexpr (std::is_floating_point_v<T>) {
    text = ShortestDouble(value);
  } else {
    text = std::to_string(value);
  }
  throw InputError(std::string("design.") + field + " = " + text + ": " + rule);
}

// Serialises progress reports from the workers.
class Progress final {
 public:
  explicit Progress(const DesignProgressCallback& callback) : callback_(callback) {}
  void Start(const char* phase, int total) {
    std::lock_guard<std::mutex> lock(mutex_);
    phase_ = phase;
    total_ = total;
    done_ = 0;
    if (callback_) callback_({phase_, 0, total_});
  }
  void Tick() {
    std::lock_guard<std::mutex> lock(mutex_);
    ++done_;
    if (callback_) callback_({phase_, done_, total_});
  }

 private:
  const DesignProgressCallback& callback_;
  std::mutex mutex_;
  const char* phase_ = "";
  int done_ = 0, total_ = 0;
};

// The warm-start chains, fixed by K and periodicity alone (never by the thread count): one
// anchor sample solved from the synthesis' own start, then two chains leaving it in opposite
// directions, each sample warm-started from the previous one of its chain.
struct ChainPlan {
  int anchor = 0;
  std::vector<std::vector<int>> chains;
};

ChainPlan MakeChainPlan(int count, bool periodic) {
  ChainPlan plan;
  std::vector<int> forward, backward;
  if (periodic) {  // around the loop from sample 0, meeting opposite it
    plan.anchor = 0;
    const int half = count / 2;
    for (int k = 1; k <= half; ++k) forward.push_back(k);
    for (int k = count - 1; k > half; --k) backward.push_back(k);
  } else {  // from the middle towards both ends
    plan.anchor = (count - 1) / 2;
    for (int k = plan.anchor + 1; k < count; ++k) forward.push_back(k);
    for (int k = plan.anchor - 1; k >= 0; --k) backward.push_back(k);
  }
  for (auto* chain : {&forward, &backward}) {
    if (!chain->empty()) plan.chains.push_back(std::move(*chain));
  }
  return plan;
}

double ReferenceFeedthrough(const LinearModel& model) {
  return model.feedthrough.cwiseAbs().mean();
}

// The gains in the synthesis' normalised units, stacked: [vec(K_T)·d_ref; K_L].
Eigen::VectorXd NormalizedGains(const LinearModel& model, const Gains& gains) {
  const int n = gains.num_cables();
  Eigen::VectorXd v(n * n + n);
  v.head(n * n) = Eigen::Map<const Eigen::VectorXd>(gains.K_T.data(), n * n) *
                  ReferenceFeedthrough(model);
  v.tail(n) = gains.K_L.size() == n ? gains.K_L : Eigen::VectorXd::Zero(n);
  return v;
}

double RelativeDifference(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  const double scale = std::max(a.norm(), b.norm());
  return scale > 0.0 ? (a - b).norm() / scale : 0.0;
}

Gains Mean(const Gains& a, const Gains& b) {
  return Gains{0.5 * (a.K_T + b.K_T), 0.5 * (a.K_L + b.K_L)};
}

// The value the goal maximises, on independently recomputed figures.
double GoalValue(const SynthesisOptions& options, const ClosedLoopFigures& figures, double norm) {
  switch (options.goal) {
    case SynthesisGoal::kMaxDamping: return figures.min_ee_damping;
    case SynthesisGoal::kMaxDecay: return figures.min_ee_decay;
    case SynthesisGoal::kMinEffort: return -norm;
  }
  return 0.0;
}

// Empty when the figures meet the goal's constraints (and strict stability).
std::string ConstraintViolation(const SynthesisOptions& options, const ClosedLoopFigures& f) {
  if (!f.stable) {
    return "not strictly stable (spectral abscissa " + Sci(f.spectral_abscissa) + " 1/s)";
  }
  if (options.goal == SynthesisGoal::kMaxDamping) {
    if (f.min_ee_decay < options.decay_min * (1.0 - kTargetRelativeTolerance)) {
      return "min EE decay " + Sci(f.min_ee_decay) + " 1/s < decay_min " +
             Sci(options.decay_min) + " 1/s";
    }
  } else if (f.min_ee_damping < options.damping_target * (1.0 - kTargetRelativeTolerance)) {
    return "min EE damping " + Fixed(f.min_ee_damping, 4) + " < damping_target " +
           Fixed(options.damping_target, 4);
  }
  return {};
}

bool Usable(const SynthesisResult& r) {
  return r.status == SynthesisStatus::kConverged || r.status == SynthesisStatus::kMaxIterations;
}

// Of two results for one sample, the one to keep: usable and meeting the constraints first,
// then the better goal value.
bool Better(const SynthesisOptions& options, const LinearModel& model, const SynthesisResult& a,
            const SynthesisResult& b) {
  auto rank = [&](const SynthesisResult& r) {
    return (Usable(r) ? 2 : 0) + (ConstraintViolation(options, r.figures).empty() ? 1 : 0);
  };
  if (rank(a) != rank(b)) return rank(a) > rank(b);
  return GoalValue(options, a.figures, NormalizedGainNorm(model, a.gains)) >
         GoalValue(options, b.figures, NormalizedGainNorm(model, b.gains));
}

// Synthesis warm-started from `start`; if that run is not usable, also from the synthesis' own
// start, keeping the better (deterministic: both depend only on this sample and `start`).
SynthesisResult SolveSample(const LinearModel& model, const DesignOptions& options,
                            const Gains* start) {
  SynthesisResult result = SynthesizeGains(model, options.actuator, options.synthesis, start);
  if (start != nullptr && !Usable(result)) {
    SynthesisResult cold = SynthesizeGains(model, options.actuator, options.synthesis, nullptr);
    cold.iterations += result.iterations;
    if (Better(options.synthesis, model, cold, result)) return cold;
  }
  return result;
}

std::string IsoDateUtcNow() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return buffer;
}

std::string SampleLabel(int k, double s) {
  return "trajectory at t = " + ShortestDouble(s) + " s (sample " + std::to_string(k) + ")";
}

}  // namespace

void DesignOptions::Validate() const {
  if (samples < 2) FailOption("samples", samples, "must be >= 2");
  if (threads < 1) FailOption("threads", threads, "must be >= 1");
  if (structural_beta && !(std::isfinite(*structural_beta) && *structural_beta >= 0.0)) {
    FailOption("structural_beta", *structural_beta, "must be a finite number >= 0");
  }
  if (!(smoothing_threshold > 0.0)) FailOption("smoothing_threshold", smoothing_threshold, "must be > 0");
  if (!(smoothing_max_loss >= 0.0 && smoothing_max_loss < 1.0)) {
    FailOption("smoothing_max_loss", smoothing_max_loss, "must be in [0, 1)");
  }
  if (smoothing_passes < 0) FailOption("smoothing_passes", smoothing_passes, "must be >= 0");
  if (!(jump_threshold > 0.0)) FailOption("jump_threshold", jump_threshold, "must be > 0");
  if (baseline && actuator.kind == ActuatorKind::kRate &&
      !(std::isfinite(baseline_leak) && baseline_leak > 0.0)) {
    FailOption("baseline_leak", baseline_leak, "must be > 0 for the rate actuator");
  }
  actuator.Validate();
  synthesis.Validate();
}

std::vector<double> SampleTimes(const Trajectory& trajectory, int samples) {
  CDPM_DEMAND(samples >= 2);
  const double duration = trajectory.duration();
  std::vector<double> times(samples);
  const int intervals = trajectory.periodic() ? samples : samples - 1;
  for (int k = 0; k < samples; ++k) times[k] = duration * k / intervals;
  return times;
}

double NormalizedGainNorm(const LinearModel& model, const Gains& gains) {
  return NormalizedGains(model, gains).norm();
}

NominalPoint ComputeNominalPoint(const FeModel& model, const TrajectoryPoint& point, IkMethod ik,
                                 double structural_alpha, double structural_beta,
                                 const std::string& label) {
  NominalPoint nominal;
  try {
    nominal.equilibrium = SolveInverseKinematics(model, point.position, point.acceleration, ik);
  } catch (const InputError& e) {
    throw InputError(label + ": " + e.what());
  }
  const RobotDescription& robot = model.robot();
  const Equilibrium& eq = nominal.equilibrium;
  for (int i = 0; i < model.num_cables(); ++i) {
    for (const auto& [tension, end] : {std::pair{eq.tension_ee_end[i], "EE"},
                                       std::pair{eq.tension_anchor_end[i], "anchor"}}) {
      if (tension < robot.tension_min || tension > robot.tension_max) {
        throw InputError(label + ": cable " + std::to_string(i) + " needs an " + end +
                         "-end tension of " + Fixed(tension, 3) + " N, outside the limits [" +
                         ShortestDouble(robot.tension_min) + ", " +
                         ShortestDouble(robot.tension_max) + "] N");
      }
    }
  }
  nominal.linear = Linearize(model, eq);
  nominal.linear.damping = structural_alpha * nominal.linear.mass +
                           structural_beta * nominal.linear.stiffness;
  return nominal;
}

ScheduleDesign DesignSchedule(const RobotDescription& robot, const Trajectory& trajectory,
                              const DesignOptions& options,
                              const DesignProgressCallback& progress_callback) {
  options.Validate();
  // Concurrent Ipopt runs need MUMPS serialised (mumps_serialization.h).
  CDPM_DEMAND(detail::SerializeMumpsCalls());
  const Clock::time_point start = Clock::now();
  const FeModel model(robot);
  const int count = options.samples;
  const bool periodic = trajectory.periodic();
  const int num_midpoints = periodic ? count : count - 1;
  const int threads = options.threads;
  const SynthesisOptions& synthesis = options.synthesis;
  const ActuatorModel& actuator = options.actuator;
  Progress progress(progress_callback);

  ScheduleDesign design;
  design.threads = threads;
  design.structural_alpha = robot.rayleigh_alpha;
  design.structural_beta = robot.rayleigh_beta;
  std::string damping_source = "the robot's Rayleigh coefficients";
  if (options.structural_beta) {
    design.structural_beta = *options.structural_beta;
    damping_source = "given (--beta)";
  } else if (robot.rayleigh_alpha == 0.0 && robot.rayleigh_beta == 0.0 &&
             actuator.kind == ActuatorKind::kRate) {
    design.structural_beta = kAssumedStructuralBeta;
    design.structural_damping_assumed = true;
    damping_source = "assumed (the robot states none)";
    design.notes.push_back(
        "structural damping: the robot has none; assuming Rayleigh beta = " +
        ShortestDouble(kAssumedStructuralBeta) +
        " s (without it the axial FE modes cannot be strictly stable under rate feedback, "
        "shared/docs/model.md §6); recorded in the schedule's provenance");
  }

  // 1. Nominal configurations and linearisations: every sample and every midpoint, independent.
  const std::vector<double> times = SampleTimes(trajectory, count);
  std::vector<double> mid_times(num_midpoints);
  for (int k = 0; k < num_midpoints; ++k) {
    const double next = k + 1 < count ? times[k + 1] : trajectory.duration();
    mid_times[k] = 0.5 * (times[k] + next);
  }
  std::vector<NominalPoint> nominal(count), mid_nominal(num_midpoints);
  Clock::time_point phase = Clock::now();
  progress.Start("nominal", count + num_midpoints);
  detail::ParallelFor(count + num_midpoints, threads, [&](int task) {
    const bool mid = task >= count;
    const int k = mid ? task - count : task;
    const double t = mid ? mid_times[k] : times[k];
    const std::string label =
        mid ? "trajectory at t = " + ShortestDouble(t) + " s (between samples " +
                  std::to_string(k) + " and " + std::to_string((k + 1) % count) + ")"
            : SampleLabel(k, t);
    (mid ? mid_nominal[k] : nominal[k]) =
        ComputeNominalPoint(model, trajectory.Evaluate(t), options.ik,
                            design.structural_alpha, design.structural_beta, label);
    progress.Tick();
  });
  design.wall_time_s.nominal = SecondsSince(phase);

  // 2. Gains: the baseline at every sample independently, or the warm-start chains.
  std::vector<SynthesisResult> results(count);
  phase = Clock::now();
  progress.Start("synthesis", count);
  if (options.baseline) {
    detail::ParallelFor(count, threads, [&](int k) {
      results[k] = ScanDecentralizedGain(nominal[k].linear, actuator, synthesis,
                                         actuator.kind == ActuatorKind::kRate ? options.baseline_leak : 0.0);
      progress.Tick();
    });
  } else {
    const ChainPlan plan = MakeChainPlan(count, periodic);
    results[plan.anchor] = SolveSample(nominal[plan.anchor].linear, options, nullptr);
    progress.Tick();
    detail::ParallelFor(static_cast<int>(plan.chains.size()), threads, [&](int c) {
      int previous = plan.anchor;
      for (int k : plan.chains[c]) {
        results[k] = SolveSample(nominal[k].linear, options, &results[previous].gains);
        // A failed sample does not break the chain: the next starts from the last usable one.
        if (Usable(results[k])) previous = k;
        progress.Tick();
      }
    });
  }
  design.wall_time_s.synthesis = SecondsSince(phase);

  // 3. Smoothing: Jacobi passes (every re-solve depends only on the previous pass's gains).
  auto normalized = [&](int k) { return NormalizedGains(nominal[k].linear, results[k].gains); };
  std::vector<bool> smoothed(count, false);
  phase = Clock::now();
  for (int pass = 0; pass < options.smoothing_passes && !options.baseline && count >= 3; ++pass) {
    // Roughness: distance to the neighbours' mean (ends of an open trajectory: to the linear
    // extrapolation of the next two), relative to the sample's norm.
    std::vector<Eigen::VectorXd> g(count);
    for (int k = 0; k < count; ++k) g[k] = normalized(k);
    auto target_of = [&](int k) -> Eigen::VectorXd {
      if (periodic) return 0.5 * (g[(k + count - 1) % count] + g[(k + 1) % count]);
      if (k == 0) return 2.0 * g[1] - g[2];
      if (k == count - 1) return 2.0 * g[count - 2] - g[count - 3];
      return 0.5 * (g[k - 1] + g[k + 1]);
    };
    auto start_of = [&](int k) -> Gains {
      if (periodic) return Mean(results[(k + count - 1) % count].gains, results[(k + 1) % count].gains);
      if (k == 0) return results[1].gains;
      if (k == count - 1) return results[count - 2].gains;
      return Mean(results[k - 1].gains, results[k + 1].gains);
    };
    std::vector<int> rough;
    std::vector<double> roughness(count);
    for (int k = 0; k < count; ++k) {
      roughness[k] = RelativeDifference(g[k], target_of(k));
      if (roughness[k] > options.smoothing_threshold) rough.push_back(k);
    }
    if (rough.empty()) break;
    std::vector<SynthesisResult> candidates(rough.size());
    progress.Start("smoothing", static_cast<int>(rough.size()));
    detail::ParallelFor(static_cast<int>(rough.size()), threads, [&](int j) {
      const int k = rough[j];
      const Gains from = start_of(k);
      candidates[j] = SynthesizeGains(nominal[k].linear, actuator, synthesis, &from);
      progress.Tick();
    });
    for (std::size_t j = 0; j < rough.size(); ++j) {
      const int k = rough[j];
      const SynthesisResult& candidate = candidates[j];
      const LinearModel& linear = nominal[k].linear;
      if (!Usable(candidate) || !ConstraintViolation(synthesis, candidate.figures).empty()) continue;
      const double old_value =
          GoalValue(synthesis, results[k].figures, NormalizedGainNorm(linear, results[k].gains));
      const double new_value =
          GoalValue(synthesis, candidate.figures, NormalizedGainNorm(linear, candidate.gains));
      const bool old_valid =
          Usable(results[k]) && ConstraintViolation(synthesis, results[k].figures).empty();
      const double new_roughness =
          RelativeDifference(NormalizedGains(linear, candidate.gains), target_of(k));
      if (old_valid && (new_value < old_value - options.smoothing_max_loss * std::fabs(old_value) ||
                        !(new_roughness < roughness[k]))) {
        continue;
      }
      const int iterations = results[k].iterations + candidate.iterations;
      results[k] = candidate;
      results[k].iterations = iterations;
      smoothed[k] = true;
    }
  }
  design.wall_time_s.smoothing = SecondsSince(phase);

  // 4. The schedule, then every figure recomputed from scratch, at the samples and between them.
  ScheduleData& data = design.schedule;
  data.robot = robot;
  data.actuator = actuator.kind;
  data.winch_lag = actuator.winch_lag;
  data.variable = "time";
  data.s_min = 0.0;
  data.s_max = periodic ? trajectory.duration() : times.back();
  data.periodic = periodic;
  data.interpolation = options.interpolation;
  design.samples.resize(count);
  data.samples.resize(count);
  for (int k = 0; k < count; ++k) {
    const Equilibrium& eq = nominal[k].equilibrium;
    SampleDesign& out = design.samples[k];
    out.s = times[k];
    out.desired = trajectory.Evaluate(times[k]);
    out.ee_position = eq.ee_position();
    out.lengths = eq.L;
    out.tensions_ref = eq.tension_ee_end;
    out.gains = results[k].gains;
    if (actuator.kind == ActuatorKind::kLength) out.gains.K_L = Eigen::VectorXd::Zero(model.num_cables());
    out.gain_norm = NormalizedGainNorm(nominal[k].linear, out.gains);
    out.status = results[k].status;
    out.message = results[k].message;
    out.iterations = results[k].iterations;
    out.smoothed = smoothed[k];
    ScheduleSample& sample = data.samples[k];
    sample.s = out.s;
    sample.ee_position = out.ee_position;
    sample.lengths = out.lengths;
    sample.tensions_ref = out.tensions_ref;
    sample.K_T = out.gains.K_T;
    sample.K_L = out.gains.K_L;
  }
  const GainSchedule interpolated = GainSchedule::FromData(data);  // figures filled below
  design.midpoints.resize(num_midpoints);
  phase = Clock::now();
  progress.Start("validation", count + num_midpoints);
  detail::ParallelFor(count + num_midpoints, threads, [&](int task) {
    if (task < count) {
      design.samples[task].figures = AnalyzeClosedLoop(nominal[task].linear, actuator,
                                                       design.samples[task].gains,
                                                       synthesis.participation_min);
    } else {
      const int k = task - count;
      ScheduleWorkspace workspace(interpolated);
      ScheduleEvaluation evaluation(interpolated);
      Evaluate(interpolated, mid_times[k], &workspace, &evaluation);
      design.midpoints[k].s = mid_times[k];
      design.midpoints[k].figures =
          AnalyzeClosedLoop(mid_nominal[k].linear, actuator,
                            Gains{evaluation.K_T, evaluation.K_L}, synthesis.participation_min);
    }
    progress.Tick();
  });
  design.wall_time_s.validation = SecondsSince(phase);

  for (int k = 0; k < count; ++k) {
    SampleDesign& out = design.samples[k];
    data.samples[k].min_ee_damping = out.figures.min_ee_damping;
    data.samples[k].spectral_abscissa = out.figures.spectral_abscissa;
    const std::string where = "sample " + std::to_string(k) + " (t = " + ShortestDouble(out.s) + " s)";
    if (!Usable(results[k])) {
      design.failures.push_back(where + ": synthesis " + ToString(out.status) + ": " + out.message);
    } else if (const std::string v = ConstraintViolation(synthesis, out.figures); !v.empty()) {
      design.failures.push_back(where + ": " + v);
    } else if (out.status == SynthesisStatus::kMaxIterations) {
      design.notes.push_back(where + ": iteration limit reached (constraints met): " + out.message);
    }
    const int next = (k + 1) % count;
    if (next != 0 || periodic) {
      out.change_to_next = RelativeDifference(normalized(k), normalized(next));
      if (out.change_to_next > options.jump_threshold) {
        design.notes.push_back("gain jump between samples " + std::to_string(k) + " and " +
                               std::to_string(next) + ": " + Fixed(100 * out.change_to_next, 1) +
                               "% of the gain norm");
      }
    }
  }
  for (const MidpointCheck& mid : design.midpoints) {
    if (!mid.figures.stable) {
      design.failures.push_back("between samples at t = " + ShortestDouble(mid.s) +
                                " s: the interpolated gains are not strictly stable (spectral "
                                "abscissa " + Sci(mid.figures.spectral_abscissa) + " 1/s)");
    }
  }

  ScheduleProvenance& prov = data.provenance;
  prov.goal = options.baseline ? "baseline" : SynthesisGoalName(synthesis.goal);
  prov.solver = options.baseline ? "scan" : SolverBackendName(synthesis.solver);
  prov.tool_version = std::string("cdpm-design ") + ToolVersion();
  prov.date = options.date.empty() ? IsoDateUtcNow() : options.date;
  prov.structural_alpha = design.structural_alpha;
  prov.structural_beta = design.structural_beta;
  prov.elements_per_cable = model.elements_per_cable();
  auto& extras = prov.extras;
  extras["structural_damping"] = damping_source;
  extras["trajectory"] = trajectory.name();
  extras["trajectory_json"] = nlohmann::json::parse(trajectory.ToJson()).dump();
  extras["ik"] = IkMethodName(options.ik);
  extras["samples"] = std::to_string(count);
  extras["structure"] = GainStructureName(synthesis.structure);
  extras["participation_min"] = ShortestDouble(synthesis.participation_min);
  extras["decay_min"] = ShortestDouble(synthesis.decay_min);
  extras["damping_target"] = ShortestDouble(synthesis.damping_target);
  extras["gain_bound"] = ShortestDouble(synthesis.gain_bound);
  if (options.baseline) extras["baseline_leak"] = ShortestDouble(options.baseline_leak);
  double mid_min_damping = 1.0, mid_abscissa = -INFINITY;
  for (const MidpointCheck& mid : design.midpoints) {
    mid_min_damping = std::min(mid_min_damping, mid.figures.min_ee_damping);
    mid_abscissa = std::max(mid_abscissa, mid.figures.spectral_abscissa);
  }
  extras["between_samples_min_ee_damping"] = ShortestDouble(mid_min_damping);
  extras["between_samples_spectral_abscissa"] = ShortestDouble(mid_abscissa);
  design.wall_time_s.total = SecondsSince(start);
  return design;
}

const char* SynthesisGoalName(SynthesisGoal goal) {
  switch (goal) {
    case SynthesisGoal::kMaxDamping: return "max-damping";
    case SynthesisGoal::kMaxDecay: return "max-decay";
    case SynthesisGoal::kMinEffort: return "min-effort";
  }
  return "?";
}

const char* SolverBackendName(SolverBackend solver) {
  return solver == SolverBackend::kIpopt ? "ipopt" : "nlopt";
}

const char* GainStructureName(GainStructure structure) {
  return structure == GainStructure::kFull ? "full" : "diagonal";
}

}  // namespace cdpm

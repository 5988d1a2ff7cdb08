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
#include "cdpm/design/parallel_for.h"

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

// A time for a message: 6 significant digits ("3.33333"), not the 17 of a round trip.
std::string Time(double t) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", t);
  return buffer;
}

std::string SampleLabel(int k, double s) {
  return "trajectory at t = " + Time(s) + " s (sample " + std::to_string(k) + ")";
}


// The phases of DesignSchedule over shared state; every parallel loop writes one slot per task.
class ScheduleDesigner final {
 public:
  ScheduleDesigner(const RobotDescription& robot, const Trajectory& trajectory,
                   const DesignOptions& options, const DesignProgressCallback& progress)
      : model_(robot), trajectory_(trajectory), options_(options), progress_(progress),
        count_(options.samples), periodic_(trajectory.periodic()),
        times_(SampleTimes(trajectory, count_)) {
    const int num_midpoints = periodic_ ? count_ : count_ - 1;
    for (int k = 0; k < num_midpoints; ++k) {
      const double next = k + 1 < count_ ? times_[k + 1] : trajectory.duration();
      mid_times_.push_back(0.5 * (times_[k] + next));
    }
  }

  ScheduleDesign Run() {
    const Clock::time_point start = Clock::now();
    design_.threads = options_.threads;
    ChooseStructuralDamping();
    Timed(&design_.wall_time_s.nominal, [&] { ComputeNominals(); });
    Timed(&design_.wall_time_s.synthesis, [&] { options_.baseline ? RunBaseline() : RunChains(); });
    Timed(&design_.wall_time_s.smoothing, [&] {
      for (int pass = 0; pass < options_.smoothing_passes && !options_.baseline && count_ >= 3; ++pass) {
        if (!SmoothingPass()) break;
      }
    });
    Timed(&design_.wall_time_s.validation, [&] {
      FillSchedule();
      Check();
      for (int round = 0; round < options_.repair_rounds && !options_.baseline; ++round) {
        if (!RepairIntervals()) break;
        FillSchedule();
        Check();
      }
    });
    Judge();
    FillProvenance();
    design_.wall_time_s.total = SecondsSince(start);
    return std::move(design_);
  }

 private:
  template <typename F>
  static void Timed(double* seconds, const F& f) {
    const Clock::time_point start = Clock::now();
    f();
    *seconds = SecondsSince(start);
  }

  const LinearModel& Linear(int k) const { return nominal_[k].linear; }
  Eigen::VectorXd Normalized(int k) const { return NormalizedGains(Linear(k), results_[k].gains); }
  bool Valid(const SynthesisResult& r) const {
    return Usable(r) && ConstraintViolation(options_.synthesis, r.figures).empty();
  }
  double Goal(int k, const SynthesisResult& r) const {
    return GoalValue(options_.synthesis, r.figures, NormalizedGainNorm(Linear(k), r.gains));
  }

  void ChooseStructuralDamping() {
    const RobotDescription& robot = model_.robot();
    design_.structural_alpha = robot.rayleigh_alpha;
    design_.structural_beta = robot.rayleigh_beta;
    damping_source_ = "the robot's Rayleigh coefficients";
    if (options_.structural_beta) {
      design_.structural_beta = *options_.structural_beta;
      damping_source_ = "given (--beta)";
    } else if (robot.rayleigh_alpha == 0.0 && robot.rayleigh_beta == 0.0 &&
               options_.actuator.kind == ActuatorKind::kRate) {
      design_.structural_beta = kAssumedStructuralBeta;
      design_.structural_damping_assumed = true;
      damping_source_ = "assumed (the robot states none)";
      design_.notes.push_back(
          "structural damping: the robot has none; assuming Rayleigh beta = " +
          ShortestDouble(kAssumedStructuralBeta) +
          " s (without it the axial FE modes cannot be strictly stable under rate feedback, "
          "shared/docs/model.md §6); recorded in the schedule's provenance");
    } else if (design_.structural_alpha == 0.0 && design_.structural_beta == 0.0) {
      design_.notes.push_back(
          "structural damping: none (length actuator): the closed-loop eigenvalues then sum to "
          "zero whatever the gains (shared/docs/model.md §5), so strict stability is impossible; "
          "state the cables' damping with --beta or in the robot file");
    }
  }

  // 1. Nominal configurations and linearisations: every sample and every mid time, independent.
  void ComputeNominals() {
    const int num_midpoints = static_cast<int>(mid_times_.size());
    nominal_.resize(count_);
    mid_nominal_.resize(num_midpoints);
    progress_.Start("nominal", count_ + num_midpoints);
    detail::ParallelFor(count_ + num_midpoints, options_.threads, [&](int task) {
      const bool mid = task >= count_;
      const int k = mid ? task - count_ : task;
      const double t = mid ? mid_times_[k] : times_[k];
      const std::string label =
          mid ? "trajectory at t = " + Time(t) + " s (between samples " + std::to_string(k) +
                    " and " + std::to_string((k + 1) % count_) + ")"
              : SampleLabel(k, t);
      (mid ? mid_nominal_[k] : nominal_[k]) =
          ComputeNominalPoint(model_, trajectory_.Evaluate(t), options_.ik,
                              design_.structural_alpha, design_.structural_beta, label);
      progress_.Tick();
    });
  }

  // 2a. The baseline: every sample independently.
  void RunBaseline() {
    results_.assign(count_, SynthesisResult());
    progress_.Start("synthesis", count_);
    const double leak = options_.actuator.kind == ActuatorKind::kRate ? options_.baseline_leak : 0.0;
    detail::ParallelFor(count_, options_.threads, [&](int k) {
      results_[k] = ScanDecentralizedGain(Linear(k), options_.actuator, options_.synthesis, leak);
      progress_.Tick();
    });
  }

  // 2b. The synthesis along the chain plan: the anchor, then its chains in parallel.
  void RunChains() {
    results_.assign(count_, SynthesisResult());
    progress_.Start("synthesis", count_);
    const ChainPlan plan = MakeChainPlan(count_, periodic_);
    results_[plan.anchor] = SolveSample(Linear(plan.anchor), options_, nullptr);
    progress_.Tick();
    detail::ParallelFor(static_cast<int>(plan.chains.size()), options_.threads, [&](int c) {
      int previous = plan.anchor;
      for (int k : plan.chains[c]) {
        results_[k] = SolveSample(Linear(k), options_, &results_[previous].gains);
        // A failed sample does not break the chain: the next starts from the last usable one.
        if (Usable(results_[k])) previous = k;
        progress_.Tick();
      }
    });
  }

  // 3. Smoothing, in colours: the samples of one colour have no neighbour of that colour, so a
  // colour is re-solved in parallel against fixed neighbours (red-black ordering; a periodic
  // schedule with an odd K gives its last sample a third colour). Deterministic: the colours
  // depend on K alone. Returns false when no sample was rough.
  int Colour(int k) const { return periodic_ && count_ % 2 == 1 && k == count_ - 1 ? 2 : k % 2; }

  bool SmoothingPass() {
    bool any = false;
    for (int colour = 0; colour < 3; ++colour) any = SmoothColour(colour) || any;
    return any;
  }

  // The samples next to k: both (wrapping) on a periodic trajectory, one at an open end.
  std::vector<int> Neighbours(int k) const {
    if (periodic_) return {(k + count_ - 1) % count_, (k + 1) % count_};
    std::vector<int> n;
    if (k > 0) n.push_back(k - 1);
    if (k + 1 < count_) n.push_back(k + 1);
    return n;
  }

  // Re-solves the samples of one colour that are rough (warm start: the neighbours' mean) or
  // whose neighbour reaches a better goal value (warm start: that neighbour's gains, so a better
  // branch spreads), and keeps a new solution when it is valid and either better by more than
  // smoothing_max_loss, or no worse by more than that and smoother.
  bool SmoothColour(int colour) {
    std::vector<Eigen::VectorXd> g(count_);
    std::vector<double> goal(count_);
    for (int k = 0; k < count_; ++k) {
      g[k] = Normalized(k);
      goal[k] = Valid(results_[k]) ? Goal(k, results_[k]) : -INFINITY;
    }
    const double loss = options_.smoothing_max_loss;
    auto margin = [&](double value) { return loss * std::fabs(value); };
    // Where sample k "should" be: the neighbours' mean; at the ends of an open trajectory, the
    // linear extrapolation of the next two.
    auto target_of = [&](int k) -> Eigen::VectorXd {
      if (periodic_) return 0.5 * (g[(k + count_ - 1) % count_] + g[(k + 1) % count_]);
      if (k == 0) return 2.0 * g[1] - g[2];
      if (k == count_ - 1) return 2.0 * g[count_ - 2] - g[count_ - 3];
      return 0.5 * (g[k - 1] + g[k + 1]);
    };
    struct Task {
      int k;
      Gains start;
      SynthesisResult result;
    };
    std::vector<Task> tasks;
    std::vector<double> roughness(count_);
    for (int k = 0; k < count_; ++k) {
      if (Colour(k) != colour) continue;
      const std::vector<int> near = Neighbours(k);
      roughness[k] = RelativeDifference(g[k], target_of(k));
      if (roughness[k] > options_.smoothing_threshold) {
        tasks.push_back({k, near.size() == 2 ? Mean(results_[near[0]].gains, results_[near[1]].gains)
                                             : results_[near[0]].gains, {}});
      }
      int best = -1;
      for (int n : near) {
        if (goal[n] > goal[k] + margin(goal[k]) && (best < 0 || goal[n] > goal[best])) best = n;
      }
      if (best >= 0) tasks.push_back({k, results_[best].gains, {}});
    }
    if (tasks.empty()) return false;
    progress_.Start("smoothing", static_cast<int>(tasks.size()));
    detail::ParallelFor(static_cast<int>(tasks.size()), options_.threads, [&](int j) {
      tasks[j].result =
          SynthesizeGains(Linear(tasks[j].k), options_.actuator, options_.synthesis, &tasks[j].start);
      progress_.Tick();
    });
    for (Task& task : tasks) {  // in sample order, then mean before neighbour: deterministic
      const int k = task.k;
      const SynthesisResult& candidate = task.result;
      if (!Valid(candidate)) continue;
      const double value = Goal(k, candidate);
      const double rough = RelativeDifference(NormalizedGains(Linear(k), candidate.gains), target_of(k));
      const bool better = value > goal[k] + margin(goal[k]);
      const bool smoother = value >= goal[k] - margin(goal[k]) && rough < roughness[k];
      if (std::isfinite(goal[k]) && !better && !smoother) continue;
      const int iterations = results_[k].iterations + candidate.iterations;
      results_[k] = candidate;
      results_[k].iterations = iterations;
      goal[k] = value;
      roughness[k] = rough;
      smoothed_[k] = true;
    }
    return true;
  }

  // 4. The schedule data (figures are filled by Check).
  void FillSchedule() {
    design_.schedule = BuildScheduleData();
    design_.samples.resize(count_);
    for (int k = 0; k < count_; ++k) {
      const ScheduleSample& sample = design_.schedule.samples[k];
      SampleDesign& out = design_.samples[k];
      out.s = sample.s;
      out.desired = trajectory_.Evaluate(sample.s);
      out.ee_position = sample.ee_position;
      out.lengths = sample.lengths;
      out.tensions_ref = sample.tensions_ref;
      out.gains = Gains{sample.K_T, sample.K_L};
      out.gain_norm = NormalizedGainNorm(Linear(k), out.gains);
      out.status = results_[k].status;
      out.message = results_[k].message;
      out.iterations = results_[k].iterations;
      out.smoothed = smoothed_[k];
    }
  }

  // The schedule of the current gains (figures zero until Judge).
  ScheduleData BuildScheduleData() const {
    ScheduleData data;
    data.robot = model_.robot();
    data.actuator = options_.actuator.kind;
    data.winch_lag = options_.actuator.winch_lag;
    data.variable = "time";
    data.s_min = 0.0;
    data.s_max = periodic_ ? trajectory_.duration() : times_.back();
    data.periodic = periodic_;
    data.interpolation = options_.interpolation;
    data.nominal_interpolation = options_.nominal_interpolation;
    data.samples.resize(count_);
    for (int k = 0; k < count_; ++k) {
      const Equilibrium& eq = nominal_[k].equilibrium;
      ScheduleSample& sample = data.samples[k];
      sample.s = times_[k];
      sample.ee_position = eq.ee_position();
      sample.lengths = eq.L;
      sample.tensions_ref = eq.tension_ee_end;
      sample.K_T = results_[k].gains.K_T;
      sample.K_L = options_.actuator.kind == ActuatorKind::kLength
                       ? Eigen::VectorXd::Zero(model_.num_cables())
                       : results_[k].gains.K_L;
    }
    return data;
  }

  // 5. Every figure recomputed from scratch: at the samples, and between them with the gains
  // the runtime interpolates there.
  void Check() {
    const GainSchedule interpolated = GainSchedule::FromData(design_.schedule);
    const int num_midpoints = static_cast<int>(mid_times_.size());
    const double participation_min = options_.synthesis.participation_min;
    design_.midpoints.resize(num_midpoints);
    progress_.Start("validation", count_ + num_midpoints);
    detail::ParallelFor(count_ + num_midpoints, options_.threads, [&](int task) {
      if (task < count_) {
        SampleDesign& out = design_.samples[task];
        out.figures = AnalyzeClosedLoop(Linear(task), options_.actuator, out.gains, participation_min);
      } else {
        const int k = task - count_;
        design_.midpoints[k].s = mid_times_[k];
        design_.midpoints[k].figures = MidpointFigures(interpolated, k);
      }
      progress_.Tick();
    });
  }

  // The closed loop at mid time k with the gains `schedule` interpolates there.
  ClosedLoopFigures MidpointFigures(const GainSchedule& schedule, int k) const {
    ScheduleWorkspace workspace(schedule);
    ScheduleEvaluation evaluation(schedule);
    Evaluate(schedule, mid_times_[k], &workspace, &evaluation);
    return AnalyzeClosedLoop(mid_nominal_[k].linear, options_.actuator,
                             Gains{evaluation.K_T, evaluation.K_L},
                             options_.synthesis.participation_min);
  }

  // 5b. Repair: an interval whose interpolated gains are not strictly stable gets one of its two
  // samples re-solved from the other's gains (so the pair lies on one branch). A new solution is
  // kept if it is valid and every mid-time check it affects (PCHIP: the two intervals on each
  // side of the sample) is then strictly stable; of the two, the better goal value. Intervals
  // are visited in order, so the result does not depend on the thread count.
  bool RepairIntervals() {
    const int num_midpoints = static_cast<int>(mid_times_.size());
    struct Task {
      int interval, sample, from;
      SynthesisResult result;
    };
    std::vector<Task> tasks;
    for (int k = 0; k < num_midpoints; ++k) {
      if (design_.midpoints[k].figures.stable) continue;
      const int next = (k + 1) % count_;
      tasks.push_back({k, next, k, {}});
      tasks.push_back({k, k, next, {}});
    }
    if (tasks.empty()) return false;
    progress_.Start("repair", static_cast<int>(tasks.size()));
    detail::ParallelFor(static_cast<int>(tasks.size()), options_.threads, [&](int j) {
      tasks[j].result = SynthesizeGains(Linear(tasks[j].sample), options_.actuator,
                                        options_.synthesis, &results_[tasks[j].from].gains);
      progress_.Tick();
    });
    bool changed = false;
    for (std::size_t j = 0; j + 1 < tasks.size(); j += 2) {
      int chosen = -1;
      double chosen_value = -INFINITY;
      for (std::size_t c = j; c < j + 2; ++c) {
        const Task& task = tasks[c];
        if (!Valid(task.result)) continue;
        SynthesisResult saved = results_[task.sample];
        results_[task.sample] = task.result;
        const GainSchedule trial = GainSchedule::FromData(BuildScheduleData());
        results_[task.sample] = std::move(saved);
        bool stable = true;
        for (int d = -2; d <= 1 && stable; ++d) {
          const int m = periodic_ ? (task.sample + d + count_) % count_ : task.sample + d;
          if (m >= 0 && m < num_midpoints) stable = MidpointFigures(trial, m).stable;
        }
        const double value = Goal(task.sample, task.result);
        if (stable && value > chosen_value) {
          chosen = static_cast<int>(c);
          chosen_value = value;
        }
      }
      if (chosen < 0) continue;
      Task& task = tasks[chosen];
      task.result.iterations += results_[task.sample].iterations;
      results_[task.sample] = std::move(task.result);
      smoothed_[task.sample] = true;
      changed = true;
    }
    return changed;
  }

  // 6. Failures, notes, and the recomputed figures into the schedule.
  void Judge() {
    const SynthesisOptions& synthesis = options_.synthesis;
    for (int k = 0; k < count_; ++k) {
      SampleDesign& out = design_.samples[k];
      design_.schedule.samples[k].min_ee_damping = out.figures.min_ee_damping;
      design_.schedule.samples[k].spectral_abscissa = out.figures.spectral_abscissa;
      const std::string where = "sample " + std::to_string(k) + " (t = " + Time(out.s) + " s)";
      if (!Usable(results_[k])) {
        design_.failures.push_back(where + ": synthesis " + ToString(out.status) + ": " + out.message);
      } else if (const std::string v = ConstraintViolation(synthesis, out.figures); !v.empty()) {
        design_.failures.push_back(where + ": " + v);
      } else if (out.status == SynthesisStatus::kMaxIterations) {
        design_.notes.push_back(where + ": iteration limit reached (constraints met): " + out.message);
      }
      const int next = (k + 1) % count_;
      if (next == 0 && !periodic_) continue;
      out.change_to_next = RelativeDifference(Normalized(k), Normalized(next));
      if (out.change_to_next > options_.jump_threshold) {
        design_.notes.push_back("gain jump between samples " + std::to_string(k) + " and " +
                                std::to_string(next) + ": " + Fixed(100 * out.change_to_next, 1) +
                                "% of the gain norm");
      }
    }
    // Between samples: instability is a failure; a floor missed by the interpolated gains is a
    // note (the optimiser never saw these points; more samples bring them closer).
    for (const MidpointCheck& mid : design_.midpoints) {
      const std::string where = "between samples at t = " + Time(mid.s) + " s: ";
      if (!mid.figures.stable) {
        design_.failures.push_back(where + "the interpolated gains are not strictly stable "
                                   "(spectral abscissa " + Sci(mid.figures.spectral_abscissa) + " 1/s)");
      } else if (const std::string v = ConstraintViolation(synthesis, mid.figures); !v.empty()) {
        design_.notes.push_back(where + "with the interpolated gains, " + v);
      }
    }
  }

  void FillProvenance() {
    const SynthesisOptions& synthesis = options_.synthesis;
    ScheduleProvenance& prov = design_.schedule.provenance;
    prov.goal = options_.baseline ? "baseline" : SynthesisGoalName(synthesis.goal);
    prov.solver = options_.baseline ? "scan" : SolverBackendName(synthesis.solver);
    prov.tool_version = std::string("cdpm-design ") + ToolVersion();
    prov.date = options_.date.empty() ? IsoDateUtcNow() : options_.date;
    prov.structural_alpha = design_.structural_alpha;
    prov.structural_beta = design_.structural_beta;
    prov.elements_per_cable = model_.elements_per_cable();
    auto& extras = prov.extras;
    extras["structural_damping"] = damping_source_;
    extras["trajectory"] = trajectory_.name();
    extras["trajectory_json"] = nlohmann::json::parse(trajectory_.ToJson()).dump();
    extras["ik"] = IkMethodName(options_.ik);
    extras["samples"] = std::to_string(count_);
    extras["structure"] = GainStructureName(synthesis.structure);
    extras["participation_min"] = ShortestDouble(synthesis.participation_min);
    extras["decay_min"] = ShortestDouble(synthesis.decay_min);
    extras["damping_target"] = ShortestDouble(synthesis.damping_target);
    extras["gain_bound"] = ShortestDouble(synthesis.gain_bound);
    if (options_.baseline) extras["baseline_leak"] = ShortestDouble(options_.baseline_leak);
    double mid_min_damping = 1.0, mid_abscissa = -INFINITY;
    for (const MidpointCheck& mid : design_.midpoints) {
      mid_min_damping = std::min(mid_min_damping, mid.figures.min_ee_damping);
      mid_abscissa = std::max(mid_abscissa, mid.figures.spectral_abscissa);
    }
    extras["between_samples_min_ee_damping"] = ShortestDouble(mid_min_damping);
    extras["between_samples_spectral_abscissa"] = ShortestDouble(mid_abscissa);
  }

  const FeModel model_;
  const Trajectory& trajectory_;
  const DesignOptions& options_;
  Progress progress_;
  const int count_;
  const bool periodic_;
  const std::vector<double> times_;
  std::vector<double> mid_times_;
  std::vector<NominalPoint> nominal_, mid_nominal_;
  std::vector<SynthesisResult> results_;
  std::vector<bool> smoothed_ = std::vector<bool>(count_, false);  // replaced by smoothing
  std::string damping_source_;
  ScheduleDesign design_;
};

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
  if (repair_rounds < 0) FailOption("repair_rounds", repair_rounds, "must be >= 0");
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
                         "-end tension of " + ShortestDouble(tension) + " N, outside the limits [" +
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
                              const DesignProgressCallback& progress) {
  options.Validate();
  return ScheduleDesigner(robot, trajectory, options, progress).Run();
}

}  // namespace cdpm

#pragma once
// The state the phases of DesignSchedule share (design_phases.h): the inputs, the sample plan,
// the nominal points, the current result at every sample, and the design being filled. Every
// parallel loop over it writes one slot per task.
#include <algorithm>
#include <chrono>
#include <mutex>
#include <string>
#include <vector>

#include "cdpm/design/closed_loop_criteria.h"
#include "cdpm/design/nominal_model.h"
#include "cdpm/design/schedule_synthesis.h"
#include "between_figures_cache.h"
#include "design_criteria.h"
#include "sample_plan.h"

namespace cdpm::detail {

// Serialises progress reports from the workers.
class ProgressReporter final {
 public:
  explicit ProgressReporter(const DesignProgressCallback& callback) : callback_(callback) {}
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

struct DesignState {
  DesignState(const RobotDescription& robot, const Trajectory& trajectory,
              const DesignOptions& options, const DesignProgressCallback& progress)
      : model(robot), trajectory(trajectory), options(options), progress(progress),
        plan(MakeSamplePlan(trajectory, options.samples)),
        smoothed(options.samples, false), repair_margin(options.samples, 0.0) {}

  const NominalModel model;  // the point mass's FeModel or the platform's PlatformModel
  const Trajectory& trajectory;
  // A copy: ChooseTargets replaces the derived targets of options.synthesis.
  DesignOptions options;
  ProgressReporter progress;
  SamplePlan plan;  // replaced only by RefineSamples, before any gains
  std::vector<NominalPoint> nominal, between_nominal;  // at plan.times, plan.between_times
  // L̇_nom at every sample [m/s] (N each), from the nominal lengths next to it (min-vibration's
  // start direction, vibration_energy.h); filled with the nominal points.
  std::vector<Eigen::VectorXd> length_rates;
  // The current gains of every sample, with their figures (Check reuses them for the same gains).
  std::vector<SynthesisResult> results;
  std::vector<bool> smoothed;                      // replaced by smoothing or repair
  // min-vibration: the ζ margin above the floor a repair gave each sample (schedule_repair.cc),
  // kept for any later re-solve of that sample.
  std::vector<double> repair_margin;
  // Every re-solve of the smoothing so far (schedule_smoothing.cc): a later pass that asks the same
  // sample from the same start gets the same result without solving again.
  struct SmoothingTrial {
    int k;
    Gains start;
    SynthesisResult result;
  };
  std::vector<SmoothingTrial> smoothing_trials;
  // The figures at the points between samples for the gains met there so far (Check,
  // IntervalPasses); emptied with the nominal points (ComputeNominals).
  mutable BetweenFiguresCache between_figures;
  // Where the structural damping came from: "robot", "given", "assumed" or "none"
  // (ScheduleDesignRecord::structural_damping).
  std::string structural_damping;
  // The targets CapTargetsAtReach lowered (ScheduleDesignRecord::reach_caps).
  std::vector<ScheduleTargetCap> reach_caps;
  ScheduleDesign design;

  const LinearModel& Linear(int k) const { return nominal[k].linear; }
  // The synthesis options of sample k: the design's, with the sample's L̇_nom and the floor raised
  // by its repair margin (min-vibration).
  SynthesisOptions SynthesisAt(int k) const {
    SynthesisOptions synthesis = options.synthesis;
    if (synthesis.goal == SynthesisGoal::kMinVibration) {
      synthesis.nominal_length_rate = length_rates[k];
      // A repaired sample aims above the floor that the whole schedule must meet (Targets()).
      synthesis.damping_target = std::min(1.0, synthesis.damping_target + repair_margin[k]);
    }
    return synthesis;
  }
  // A re-solve of sample k from `start` (smoothing, repair), timed for ScheduleDesign::resolves.
  SynthesisResult Resolve(int k, const SynthesisOptions& synthesis, const Gains& start,
                          ScheduleDesign::ResolveRound::Solve* solve) const {
    const auto begin = std::chrono::steady_clock::now();
    SynthesisResult result = SynthesizeGains(Linear(k), options.actuator, synthesis, &start);
    solve->sample = k;
    solve->wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
    solve->evaluations = result.evaluations;
    solve->full_model = result.full_model_continued;
    solve->not_continued = result.full_model_skipped;
    return result;
  }
  Eigen::VectorXd Normalized(int k) const { return NormalizedGains(Linear(k), results[k].gains); }
  bool Valid(const SynthesisResult& r) const {
    return Usable(r) && ConstraintViolation(options.synthesis, r.figures).empty();
  }
  // What every point of the schedule must meet (closed_loop_criteria.h): the design's targets,
  // as the schedule's design record states them to the validation.
  ClosedLoopTargets Targets() const {
    return ClosedLoopTargets{options.synthesis.damping_target, options.synthesis.decay_min};
  }
  double Goal(int k, const SynthesisResult& r) const {
    return GoalValue(options.synthesis, r.figures, NormalizedGainNorm(Linear(k), r.gains),
                     r.vibration_energy);
  }
};

}  // namespace cdpm::detail

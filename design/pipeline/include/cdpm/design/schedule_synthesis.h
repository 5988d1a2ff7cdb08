#pragma once
// From a robot and a trajectory to a gain schedule (docs/model.md §3–7;
// docs/synthesize-command.md):
//   1. K samples of the trajectory; at each, the quasi-static nominal configuration from the
//      inverse kinematics with the EE's d'Alembert force −m·p̈, and the linearisation;
//   2. gains per sample (gain_synthesis.h), warm-started from the neighbour along a chain plan
//      fixed by K alone, so the schedule is one continuous branch of solutions;
//   3. smoothing passes re-solving the samples whose gains stand out from their neighbours, or
//      whose neighbour reaches a better goal value;
//   4. the figures recomputed from scratch (AnalyzeClosedLoop) at every sample, and between
//      samples with the gains the runtime interpolates there; an interval found unstable there
//      gets one of its samples re-solved from the other (repair rounds).
// Work is spread over threads, and the result is the same, bit for bit, for any thread count.
#include <ctime>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "cdpm/design/actuator_model.h"
#include "cdpm/design/closed_loop.h"
#include "cdpm/design/gain_synthesis.h"
#include "cdpm/design/gains.h"
#include "cdpm/design/inverse_kinematics.h"
#include "cdpm/design/nominal_point.h"
#include "cdpm/design/trajectory.h"
#include "cdpm/runtime/gain_schedule.h"

namespace cdpm {

// The structural damping assumed when the robot states none and the actuator is `rate`
// (model.md §6: without it, tension feedback through the distributed length actuation moves the
// undamped axial FE modes slightly into the right half plane) [s].
constexpr double kAssumedStructuralBeta = 1e-5;

// The sample refinement (DesignOptions::nominal_length_tolerance) stops at this many times the
// requested samples.
constexpr int kMaxSampleFactor = 4;

// The suggested fraction of the reached decay and damping the capped targets ask
// (DesignOptions::reach_margin, `--reach-margin`): half, to leave room for the two floors held together and for the gains interpolated between
// samples.
constexpr double kReachMargin = 0.5;

struct DesignOptions {
  int samples = 40;                       // K >= 2; a periodic trajectory is sampled at k·T/K
                                          // (the end is not repeated), others at k·T/(K−1)
  IkMethod ik = IkMethod::kSag;           // nominal configuration: sag-compensated or massless
  ActuatorModel actuator;                 // rate (default), τ = 0; or length (the seed's)
  SynthesisOptions synthesis;             // goal, structure, solver, targets, bounds
  // When true, synthesis.participation_min (π_min) and synthesis.decay_min (σ_min) are replaced
  // by the values derived from the robot's open-loop modes at the samples (design_targets.h;
  // the rule and its figures are stated in notes); false: used as set. `cdpm-design synthesize`
  // sets them unless --participation-min / --decay-min are given.
  bool derive_participation_min = false;
  bool derive_decay_min = false;
  // Targets capped at the winches' reach (docs/synthesis.md, "Targets the winches can reach"):
  // > 0: where a sample's synthesis misses σ_min or ζ_target, what tension feedback can give its
  // EE modes there is measured (a max-decay and a max-damping synthesis at the sample) and the
  // target is lowered to this fraction of the least reached value, then the samples are solved
  // again; stated in notes and in the design record. 0: never (the targets are used as set).
  // `cdpm-design synthesize --reach-margin M` sets it (default 0: a target is never lowered
  // without being asked; kReachMargin is the suggested value).
  double reach_margin = 0.0;
  // Rayleigh β of C_d = α M + β K [s]. Unset: the robot's α and β, except that when both are
  // zero and the actuator is rate, β = kAssumedStructuralBeta (stated in notes and provenance).
  std::optional<double> structural_beta;
  Interpolation interpolation = Interpolation::kPchip;  // how the runtime interpolates the gains
  // How it interpolates the nominal lengths, tensions and EE position: the C2 spline follows the
  // smooth nominal lengths to O(h⁴); PCHIP flattens their extrema (≈ 1 mm on the paper circle).
  Interpolation nominal_interpolation = Interpolation::kSpline;
  // On a trajectory along which the tension criterion's active set changes, samples are inserted
  // where that interpolation of the nominal lengths misses the IK by more than this at the points
  // between samples [m]: at the tension criterion's active-set changes
  // inside the interval (kinks of L(s)), else halfway; at most kMaxSampleFactor × samples in all.
  // 0: never. 1 mm: validate's limit (nominal.lengths_interpolated) at validate's own points, so a
  // designed schedule passes that check; the paper case's 40 samples stay at 6 µm (docs/synthesis.md,
  // "Samples where the active set changes").
  double nominal_length_tolerance = 1e-3;
  int threads = 2;                        // worker threads >= 1 (results do not depend on it)
  // Smoothing: a sample whose normalised gains differ from the mean of its neighbours by more
  // than this fraction of their norm is re-solved from that mean [-].
  double smoothing_threshold = 0.05;
  // A re-solved sample is accepted if its goal value is better by more than this fraction, or
  // no worse by more than it and smoother; a sample whose neighbour's goal value is better by
  // more than it is also re-solved from that neighbour's gains (a better branch spreads) [-].
  double smoothing_max_loss = 0.01;
  int smoothing_passes = 4;               // >= 0, each over the two (or three) colours
  // Rounds of repair of the intervals whose interpolated gains are not strictly stable: one of
  // the two samples is re-solved from the other's gains, kept if the checks it affects pass.
  int repair_rounds = 3;                  // >= 0
  // Neighbouring samples whose normalised gains differ by more than this fraction are reported
  // as a jump (a note; the interpolated gains between them are checked in any case) [-].
  double jump_threshold = 0.25;
  // Baseline instead of the synthesis: ScanDecentralizedGain at every sample, K_L = leak·1.
  bool baseline = false;
  double baseline_leak = 1.0;             // [1/s] (rate only)
  std::string date;                       // provenance date, ISO 8601 UTC; empty: now

  // Throws InputError "design.<field> = <value>: <rule>" for the first broken rule (and the
  // actuator's and the synthesis options' own Validate()).
  void Validate() const;
};

// Progress of a design run, reported after each task (from the calling thread or a worker,
// never concurrently).
struct DesignProgress {
  const char* phase;  // "nominal", "synthesis", "smoothing", "validation", "repair"
  int done = 0;
  int total = 0;
};
using DesignProgressCallback = std::function<void(const DesignProgress&)>;

// One sample of the schedule, with its independently recomputed figures.
struct SampleDesign {
  double s = 0.0;                 // time along the trajectory [s]
  TrajectoryPoint desired;        // p, ṗ, p̈ of the trajectory at s
  Eigen::Vector3d ee_position;    // EE position of the nominal equilibrium [m] (= p for kSag)
  Eigen::VectorXd lengths;        // nominal unstressed lengths L: N [m]
  Eigen::VectorXd tensions_ref;   // nominal EE-end tensions: N [N]
  Gains gains;                    // physical units (gains.h)
  double gain_norm = 0.0;         // ‖[K_T·d_ref, K_L]‖_F, d_ref = mean |D_ii| [1/s for rate]
  ClosedLoopFigures figures;      // AnalyzeClosedLoop of the final gains, from scratch
  SynthesisStatus status = SynthesisStatus::kFailed;
  std::string message;            // the synthesis' message
  int iterations = 0;             // optimiser iterations, all runs at this sample
  bool smoothed = false;          // replaced by the smoothing pass
  double change_to_next = 0.0;    // ‖K̂_{k+1} − K̂_k‖ / max(‖K̂_k‖, ‖K̂_{k+1}‖) (next wraps if periodic)
};

// One check between samples k and k+1 (wrapping when periodic), at one of the
// kPointsBetweenSamples points the validation scans there (closed_loop_criteria.h): the gains
// the runtime interpolates at s, on the linearisation at the trajectory's point there.
struct MidpointCheck {
  double s = 0.0;
  int interval = 0;  // k
  ClosedLoopFigures figures;
};

struct ScheduleDesign {
  ScheduleData schedule;                   // ready for GainSchedule::FromData, all fields set
  std::vector<SampleDesign> samples;
  std::vector<MidpointCheck> midpoints;    // every interval's points, in order of s
  double structural_alpha = 0.0;           // C_d used [1/s]
  double structural_beta = 0.0;            // [s]
  bool structural_damping_assumed = false;  // β = kAssumedStructuralBeta was assumed
  // Every sample that breaks the goal's constraints, and every sample or point between samples
  // that misses the criteria the validation checks (closed_loop_criteria.h), one line each naming
  // the sample or interval and s. A schedule with failures must not be used.
  std::vector<std::string> failures;
  std::vector<std::string> notes;          // assumptions and flagged gain jumps, one line each
  struct Timing {
    double nominal = 0, synthesis = 0, smoothing = 0, validation = 0, total = 0;  // wall [s]
  } wall_time_s;
  // What each smoothing colour and each repair round re-solved, and why (synthesize --verbose):
  // the cost of those phases is their re-solves.
  struct ResolveRound {
    const char* phase = "";      // "smoothing" or "repair"
    int pass = 0, colour = 0;    // smoothing: pass and colour; repair: round, colour 0
    std::vector<int> rough;      // smoothing: samples re-solved from the neighbours' mean
    std::vector<int> better;     // smoothing: from a neighbour with a better goal value
    std::vector<int> failing;    // repair: intervals failing between samples
    int reused = 0, solved = 0;  // re-solves taken from an earlier identical one, and solved
    std::vector<int> accepted;   // samples whose gains were replaced
    double wall_s = 0;
    struct Solve {
      int sample = 0;
      double wall_s = 0;      // of this re-solve, on its worker thread
      int evaluations = 0;    // SynthesisResult::evaluations
      bool full_model = false;  // the reduced model's solution failed: continued on the full one
      bool not_continued = false;  // it failed and was not continued (a smoothing re-solve)
    };
    std::vector<Solve> solves;  // in task order
  };
  std::vector<ResolveRound> resolves;
  int threads = 1;                         // threads used

  bool ok() const { return failures.empty(); }
};

// The sample times of the plan above: K values in [0, T) (periodic) or [0, T].
std::vector<double> SampleTimes(const Trajectory& trajectory, int samples);

// Runs the whole design. Throws InputError for invalid options and for a trajectory that is not
// reachable: "trajectory at t = 2.5 s (sample 10): <the inverse kinematics' message>", or an
// EE- or anchor-end tension outside the robot's limits, naming the cable. Solver outcomes that
// break the goal's constraints are listed in failures (the result is still returned).
ScheduleDesign DesignSchedule(const RobotDescription& robot, const Trajectory& trajectory,
                              const DesignOptions& options,
                              const DesignProgressCallback& progress = {});

// `t` in the provenance date's form, ISO 8601 UTC: "2026-12-12T09:52:59Z".
std::string IsoDateUtc(std::time_t t);

// ‖[K_T·d_ref, K_L]‖_F with d_ref = mean_i |D_ii| of `model` (gain_synthesis.h's normalisation).
double NormalizedGainNorm(const LinearModel& model, const Gains& gains);

}  // namespace cdpm

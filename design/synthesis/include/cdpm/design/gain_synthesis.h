#pragma once
// Synthesis of static output-feedback gains for one linearised configuration
// (docs/model.md §5–6). See docs/synthesis.md for the formulation, the handling of the
// non-smooth min-over-modes objectives, and the defaults.
#include <limits>
#include <string>

#include "cdpm/design/actuator_model.h"
#include "cdpm/design/closed_loop.h"
#include "cdpm/design/gains.h"
#include "cdpm/design/linear_model.h"
#include "cdpm/design/vibration_energy.h"

namespace cdpm {

enum class SynthesisGoal {
  kMaxDamping,  // max min ζ over EE modes s.t. stability, σ >= decay_min, bounds; then min ‖K‖
  kMaxDecay,    // max min σ over EE modes s.t. stability, ζ >= damping_target, bounds
  kMinEffort,   // min ‖K‖ s.t. stability, ζ >= damping_target, bounds
  // min J = tr(X₀ᵀ P X₀), the energy of z = [Δx_EE; w_u u; w_L ΔL] after the disturbance
  // directions X₀ (vibration_energy.h), s.t. stability, ζ >= damping_target, σ >= decay_min on
  // the EE modes, bounds
  kMinVibration,
};
enum class SolverBackend {
  kIpopt,  // Ipopt interior point on the epigraph form (limited-memory Hessian); runs are
           // serialised process-wide (its MUMPS is not thread-safe)
  kNlopt,  // NLopt SLSQP on the same epigraph form (optionally started by COBYLA); the
           // default: ~20x fewer evaluations than Ipopt on the paper case, thread-safe
};

// The floors of the min-vibration goal when none is given (the CLI's defaults for its
// damping_target and decay_min; docs/synthesis.md, "The min-vibration goal": chosen from the
// nonlinear runs of the paper case).
constexpr double kMinVibrationDampingFloor = 0.3;  // ζ_min [-]
constexpr double kMinVibrationDecayFloor = 0.5;    // σ_min [1/s]

// Gains are optimised in normalised units: k̂_T = K_T · d_ref with d_ref = mean_i |D_ii| [N/m]
// (so k̂_T is the loop rate [1/s] for rate, dimensionless for length), k̂_A = K_A · d_ref, and
// K_V [-] (rate; [s] for length) and K_L [1/s] as they are; gain_bound bounds all but K_L.
// ‖K‖ in the goals is ‖[k̂_T, K_L]‖_F over the free entries.
struct SynthesisOptions {
  SynthesisGoal goal = SynthesisGoal::kMaxDamping;
  GainStructure structure = GainStructure::kFull;  // of K_T; K_L is diagonal
  SolverBackend solver = SolverBackend::kNlopt;
  // The measured outputs fed back (gains.h; docs/synthesis.md, "Sensor sets"); the default, the
  // EE-end tensions (and the winch offsets), is the paper's. ee_tension must be set.
  SensorSet sensors;
  double participation_min = 0.2;   // π_min: a mode with π >= π_min is an EE mode
  double decay_min = 0.5;           // σ_min [1/s] on EE modes (kMaxDamping, kMinVibration)
  double damping_target = 0.7;      // ζ_target on EE modes (kMaxDecay, kMinEffort, kMinVibration)
  double stability_margin = 1e-6;   // optimiser's constraint Re λ <= −margin [1/s], every mode
  double gain_bound = 100.0;        // |k̂_T,ij| <= bound (normalised units, see above)
  // K_L,i in [leak_min, leak_max] [1/s] (rate); equal: fixed. leak_min = 7 1/s: the tension feedback
  // softens the EE less below the leak rate (docs/synthesis.md, "Nonlinear attenuation: choice of
  // the default").
  double leak_min = 7.0;
  double leak_max = 20.0;
  // kMaxDamping second phase: minimise ‖K‖ keeping min ζ >= ζ* − tie_tolerance (0: skip it).
  double tie_tolerance = 1e-4;
  int max_iterations = 300;         // per optimiser run (3x on the reduced model)
  double tolerance = 1e-8;          // optimiser's convergence tolerance
  // The optimiser iterates on a reduced modal model, then checks on, and if the check fails
  // continues with, the full model. Reduced: the modes below modal_cutoff_hz [Hz] (those above
  // enter quasi-statically) whose tension coupling is >= modal_coupling_min or whose EE
  // participation is >= 0.05 (docs/synthesis.md). modal_cutoff_hz = 0: the full model only.
  double modal_cutoff_hz = 40.0;
  double modal_coupling_min = 1e-2;
  // false: where the reduced model's solution fails the full-model check, the result is kFailed
  // instead of a continuation on the full model (≈ 30× the cost of the reduced solve on cogiro).
  // For optional re-solves of a sample that already has valid gains (the schedule's smoothing).
  bool full_model_continuation = true;
  bool nlopt_cobyla_start = false;  // kNlopt: run COBYLA (derivative-free) before SLSQP
  // kMinVibration: the weights of z and of the disturbance directions (vibration_energy.h), and
  // the sample's nominal length rates L̇_nom [m/s] (N; empty: no start direction), which the
  // schedule design sets per sample.
  VibrationWeights vibration;
  // kMinVibration with a warm start k_w: μ of the continuity term μ ½‖k − k_w‖² / ‖k_w‖² added
  // to J/J(k₀), which keeps neighbouring samples on one branch of the flat H2 optimum
  // (docs/synthesis.md, "Gain continuity of the min-vibration goal"); 0: none.
  double vibration_continuity = 0.1;
  Eigen::VectorXd nominal_length_rate;

  // Throws InputError "synthesis.<field> = <value>: <rule>" for the first broken rule.
  void Validate() const;
};

// "max-damping" | "max-decay" | "min-effort" | "min-vibration"
const char* SynthesisGoalName(SynthesisGoal goal);
const char* SolverBackendName(SolverBackend solver);      // "ipopt" | "nlopt"
const char* GainStructureName(GainStructure structure);   // "full" | "diagonal"
// The inverses of the names above; false (and *out untouched) for any other name.
bool SynthesisGoalFromName(const std::string& name, SynthesisGoal* out);
bool SolverBackendFromName(const std::string& name, SolverBackend* out);
bool GainStructureFromName(const std::string& name, GainStructure* out);

enum class SynthesisStatus {
  kConverged,      // the optimiser converged and the independent check meets the constraints
  kMaxIterations,  // iteration limit reached; gains are the best feasible point found (if any)
  kInfeasible,     // no point meets the constraints (bounds, ζ_target, stability) — see message
  kFailed,         // the optimiser failed (numerical error); see message and native_code
};
const char* ToString(SynthesisStatus status);

struct SynthesisResult {
  SynthesisStatus status = SynthesisStatus::kFailed;
  std::string message;     // one line: what happened, with the relevant figures
  int native_code = 0;     // Ipopt ApplicationReturnStatus or nlopt_result of the last run
  int iterations = 0;      // optimiser iterations (Ipopt) or evaluations (NLopt), all phases
  int evaluations = 0;     // closed-loop eigen-decompositions used by the optimiser
  Gains gains;             // physical units (gains.h)
  ClosedLoopFigures figures;  // from AnalyzeClosedLoop on the FULL model, not the optimiser's
  // kMinVibration: J at the gains on the FULL model (VibrationEnergy); NaN for the other goals.
  double vibration_energy = std::numeric_limits<double>::quiet_NaN();
  // The reduced model's solution missed: continued on the full model, or not continued
  // (SynthesisOptions::full_model_continuation off).
  bool full_model_continued = false;
  bool full_model_skipped = false;
};

// Synthesises gains for one configuration. warm_start (optional): physical gains to start from
// (e.g. the neighbouring sample's); without it the start is the best decentralised gain of
// ScanDecentralizedGain. Throws InputError for invalid options or a warm start of wrong size;
// every optimiser outcome is a result status.
SynthesisResult SynthesizeGains(const LinearModel& model, const ActuatorModel& actuator,
                                const SynthesisOptions& options, const Gains* warm_start = nullptr);

// Baseline: 1-D scan of one decentralised gain, K_T = g·I (g scanned over the sign that damps,
// |g·d_ref| <= gain_bound, log-spaced, then golden-section refined), K_L = leak·1 fixed [1/s]
// (ignored for length). Picks the g that is best for options.goal on the full model.
SynthesisResult ScanDecentralizedGain(const LinearModel& model, const ActuatorModel& actuator,
                                      const SynthesisOptions& options, double leak);

}  // namespace cdpm

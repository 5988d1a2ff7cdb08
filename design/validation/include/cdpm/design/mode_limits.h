#pragma once
// What winch control can reach, per mode (docs/model.md §11, docs/limits-command.md): for every
// undamped mode below a frequency cap, its frequency and EE participation, its open-loop damping,
// its damping with given static output-feedback gains (a schedule's), the best damping that
// full-state LQR of the same actuators reaches when aimed at that mode alone (effort swept), a
// controllability index of the winches and an observability index per sensor set.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "cdpm/design/actuator_model.h"
#include "cdpm/design/fe_model.h"
#include "cdpm/design/gains.h"
#include "cdpm/design/linear_model.h"
#include "cdpm/design/lqr_reference.h"
#include "cdpm/design/sensor_outputs.h"
#include "cdpm/design/static_equilibrium.h"

namespace cdpm {

struct ModeLimitsOptions {
  double max_frequency_hz = 10.0;  // modes with f < this [Hz] (the paper case's EE modes: 4.7–9.5 Hz)
  double participation_min = 0.2;  // π of an EE mode (model.md §6)
  // LQR effort weights swept: R = r·I with r = 10^k [(cost unit)·s²/m²], k from decade_min to
  // decade_max in steps of 1 / steps_per_decade.
  double decade_min = -12.0, decade_max = 4.0;
  int steps_per_decade = 2;
  // Weight of the winch offsets in the per-mode LQR, relative to the modal energy they cause
  // statically: q_L = winch_offset_weight · ‖φᵀB‖²/ω² (without it the winch integrators are
  // undetectable and there is no stabilising Riccati solution). Rate actuators only.
  double winch_offset_weight = 1e-2;
  // Effort figure: the peak winch rate (length: offset) max_t max_i |u_i(t)| that the LQR commands
  // after the mode is released from rest displaced by this much at its largest node [m], winches
  // at nominal (the mode's subsystem in time, 6 periods).
  double reference_amplitude = 0.01;
  // The sweep keeps only gains whose effort figure is at most this [m/s for rate, m for length]:
  // beyond it the "damping" is bought with winch speeds no real winch has.
  double max_effort = 1.0;
  // Weights of the vibration LQR reference (lqr_reference.h), whose closed loop gives a column.
  VibrationLqrOptions vibration;
  // The vibration LQR is solved only up to this many plant states (a complex Schur form of twice
  // the size, O(n³)); larger models (e.g. 50 elements per cable) skip it with a note.
  int max_vibration_lqr_states = 800;
  // The sensor sets of the observability columns, in order.
  std::vector<SensorSet> sensor_sets = {SensorSet{true, false, false}, SensorSet{true, true, false},
                                        SensorSet{true, true, true}};

  void Validate() const;  // throws InputError naming the field
};

// One undamped mode (K φ = ω² M φ) below the cap.
struct ModeLimit {
  int index = 0;                  // 1-based, ascending frequency (as `modes` prints it)
  double frequency_hz = 0.0;      // ω/2π [Hz]
  double ee_participation = 0.0;  // π of φ (model.md §6)
  bool is_ee_mode = false;        // π >= participation_min
  double open_loop_damping = 0.0; // φᵀ C_d φ / (2ω): exact for the Rayleigh damping of model.md §1
  // With the given gains (NaN without): ζ of the closed-loop eigenvalue whose eigenvector's
  // displacement part has the largest mass-weighted share of φ (one-to-one, greedy by share),
  // its frequency and that share in [0, 1] (near 1: the mode kept its shape).
  double scheduled_damping = NAN, scheduled_frequency_hz = NAN, scheduled_shape_share = NAN;
  // Full-state LQR aimed at this mode alone: the best ζ over the effort sweep, the weight r and the
  // effort figure (ModeLimitsOptions::max_effort) where it occurs; NaN when no weight of the
  // sweep was within max_effort.
  double lqr_best_damping = NAN, lqr_best_effort_weight = NAN, lqr_best_effort = NAN;
  double lqr_max_effort_damping = NAN;  // ζ at the smallest r of the sweep that solved, effort unbounded
  // ζ of the mode (matched as scheduled_damping) in the closed loop of the vibration LQR
  // reference (EE displacement and winch offsets weighted; NaN if it did not solve).
  double vibration_lqr_damping = NAN;
  // Controllability of the winches: κ = ‖φᵀ B‖² / (ω² · mean_i |D_ii|), the mode's static share of
  // the cables' axial stiffness seen from the winches (dimensionless; the EE modes of the paper case
  // have κ ~ 0.1–1). A mode with κ ≪ 1 needs winch motions ≫ its own amplitude to be damped.
  double controllability = 0.0;
  // Observability per sensor set (ModeLimitsOptions::sensor_sets): max over the set's blocks
  // (EE tensions, anchor tensions, EE velocity) of the block's response to the mode at unit modal
  // energy, ‖C_x φ‖/ω or ‖C_v φ‖, divided by the same for the most visible EE mode below the cap.
  // 1: the set sees this mode as well as an EE mode; winch offsets see no open-loop mode (0).
  std::vector<double> observability;
};

struct ModeLimitsReport {
  std::vector<ModeLimit> modes;  // ascending frequency
  std::vector<std::string> sensor_set_names;
  bool with_gains = false;       // the scheduled_* columns are filled
  int lqr_solves = 0, lqr_failures = 0;  // Riccati solves of the sweep, and those not solved
  VibrationLqrReference vibration;       // the vibration LQR reference at this point
  std::vector<std::string> notes;
};

// `linear`: the linearisation at `equilibrium` (with the structural damping assumed; all modes
// must be strictly damped for the per-mode LQR, else its columns are NaN with a note), `gains` the
// static output feedback to evaluate (nullptr: none). The per-mode LQR is solved on the mode's own
// subsystem [q, q̇, ΔL (, ν)] (q = φᵀ M Δx): with Rayleigh damping the other modes are driven by ΔL
// but feed nothing back into it nor into the cost, so the full-state LQR of the whole plant with
// the same weights has exactly this gain and this eigenvalue (tests/validation/mode_limits_test.cc
// checks it against the full plant). Throws InputError for invalid options or gains of the wrong size.
ModeLimitsReport AnalyzeModeLimits(const FeModel& model, const Equilibrium& equilibrium,
                                   const LinearModel& linear, const ActuatorModel& actuator,
                                   const Gains* gains, const ModeLimitsOptions& options = {});

// The same for a rigid platform's linearisation (LinearizePlatform, ee_num_dofs = 6): the EE-end
// tension rows are linear.output, the EE velocity is G's, and there are no anchor-end tension rows
// (that sensor block's observability is 0, with a note).
ModeLimitsReport AnalyzePlatformModeLimits(const LinearModel& linear, const ActuatorModel& actuator,
                                           const Gains* gains, const ModeLimitsOptions& options = {});

// The table of docs/limits-command.md (one line per mode) and its JSON form.
std::string ModeLimitsTable(const ModeLimitsReport& report);
std::string ModeLimitsJson(const ModeLimitsReport& report);  // {"modes": [...], "sensor_sets": [...], ...}

}  // namespace cdpm

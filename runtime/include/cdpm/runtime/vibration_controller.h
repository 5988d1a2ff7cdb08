#pragma once
// The vibration controller of docs/model.md §5 with gains scheduled along s (§7).
// With ΔT = T_measured − T_ref(s) (N EE-end tensions [N]) and the winch offsets ΔL = L − L(s) [m]:
//   rate:   u = ΔL̇ = −K_T(s) ΔT − diag(K_L(s)) ΔL     [m/s]
//   length: u = ΔL  = −K_T(s) ΔT                       [m]
// For length, ΔT is the tension measured with the offset currently applied: the sampled loop
// realises u = −G y of model.md §5 with y = C Δx + D u_previous (the algebraic loop that gives
// −(I + G D)⁻¹ G C Δx in continuous time is closed through the plant, one sample late).
// The winch lag τ of the schedule belongs to the actuator (the plant), not to this law.
// Then each entry of u is saturated to [command_min, command_max] when limits are set.
#include <Eigen/Core>
#include <limits>

#include "cdpm/runtime/gain_schedule.h"
#include "cdpm/runtime/schedule_interpolator.h"

namespace cdpm {

struct ControllerOptions {
  double command_min = -std::numeric_limits<double>::infinity();  // per-entry lower limit of u
  double command_max = std::numeric_limits<double>::infinity();   // per-entry upper limit of u
  // Throws InputError("controller.command_max = 1: must be greater than command_min = 2").
  void Validate() const;
};

struct ControllerStatus {
  ScheduleRange range = ScheduleRange::kInside;  // where s fell (see Evaluate)
  bool clamped = false;         // s outside the schedule's range (non-periodic) or not finite
  bool inputs_finite = true;    // false: s, a tension or an offset was NaN/inf; the command is 0
  int num_saturated = 0;        // entries of u cut to [command_min, command_max]
};

class VibrationController final {
 public:
  // Keeps its own copy of the schedule and preallocates everything Step needs.
  explicit VibrationController(GainSchedule schedule, ControllerOptions options = {});

  // measured_tensions: N EE-end tensions [N]; length_offsets: N winch offsets ΔL [m] (ignored,
  // and may be empty, for the length actuator); command: N, written (ΔL̇ [m/s] or ΔL [m]).
  // noexcept and allocation-free; wrong sizes are a broken invariant (CDPM_DEMAND).
  ControllerStatus Step(double s, const Eigen::Ref<const Eigen::VectorXd>& measured_tensions,
                        const Eigen::Ref<const Eigen::VectorXd>& length_offsets,
                        Eigen::Ref<Eigen::VectorXd> command) noexcept;

  const GainSchedule& schedule() const { return schedule_; }
  const ControllerOptions& options() const { return options_; }
  int num_cables() const { return schedule_.num_cables(); }
  // The schedule evaluated by the last Step (K_T(s), T_ref(s), ...). Step interpolates only what
  // the law needs (the gains and T_ref); the first call after a Step completes the rest (L(s), the
  // nominal EE position) with the same values Evaluate gives. noexcept and allocation-free.
  // Not thread-safe despite const: that first call writes the controller's evaluation, so call it
  // from the thread that calls Step (or synchronise both); the reference stays valid until the
  // next Step, which overwrites what it refers to.
  const ScheduleEvaluation& last_evaluation() const noexcept;

 private:
  GainSchedule schedule_;
  ControllerOptions options_;
  // Mutable: last_evaluation() completes the parts Step left out.
  mutable ScheduleWorkspace workspace_;
  mutable ScheduleEvaluation evaluation_;
  mutable bool evaluation_complete_ = true;
  double last_s_ = 0.0;  // the s of the last evaluation
  Eigen::VectorXd delta_tension_;  // N
};

}  // namespace cdpm

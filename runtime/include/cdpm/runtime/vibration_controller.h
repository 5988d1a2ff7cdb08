#pragma once
// The vibration controller of docs/model.md §5 with gains scheduled along s (§7).
// With ΔT = T_measured − T_ref(s) (N EE-end tensions [N]) and the winch offsets ΔL = L − L(s) [m]:
//   rate:   u = ΔL̇ = −K_T(s) ΔT − diag(K_L(s)) ΔL     [m/s]
//   length: u = ΔL  = −K_T(s) ΔT                       [m]
// and, for a schedule whose sensor set has them (ScheduleSensors), − K_A(s) ΔT_a − K_V(s) Δv on
// both, with ΔT_a = T_a,measured − T_a,ref(s) (N anchor-end tensions [N]) and Δv = v − v_ref(s)
// (the EE velocity [m/s]; docs/schedule-format.md, "Sensors").
// For length, ΔT is the tension measured with the offset currently applied: the sampled loop
// realises u = −G y of model.md §5 with y = C Δx + D u_previous (the algebraic loop that gives
// −(I + G D)⁻¹ G C Δx in continuous time is closed through the plant, one sample late).
// The winch lag τ of the schedule belongs to the actuator (the plant), not to this law.
// Then each entry of u is saturated to [command_min, command_max] when limits are set.
#include <Eigen/Core>
#include <limits>

#include "cdpm/runtime/gain_schedule.h"
#include "cdpm/runtime/schedule_interpolator.h"
#include "cdpm/runtime/workspace_schedule.h"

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
  // The schedule's sensor set needs a measurement this Step was not given (the tension-only Step
  // on a schedule with anchor-tension or ee-velocity, or an empty block): the command is 0.
  bool measurements_missing = false;
};

class VibrationController final {
 public:
  // Keeps its own copy of the schedule and preallocates everything Step needs.
  explicit VibrationController(GainSchedule schedule, ControllerOptions options = {});

  // measured_tensions: N EE-end tensions [N]; length_offsets: N winch offsets ΔL [m] (ignored,
  // and may be empty, for the length actuator); command: N, written (ΔL̇ [m/s] or ΔL [m]).
  // noexcept and allocation-free; wrong sizes are a broken invariant (CDPM_DEMAND).
  // A schedule whose sensor set needs more (schedule().sensors().extended()) gets a zero command
  // and status.measurements_missing: use the Step below.
  ControllerStatus Step(double s, const Eigen::Ref<const Eigen::VectorXd>& measured_tensions,
                        const Eigen::Ref<const Eigen::VectorXd>& length_offsets,
                        Eigen::Ref<Eigen::VectorXd> command) noexcept;

  // The step with every measurement of the extended sensor sets: anchor_tensions N anchor-end
  // tensions [N] and ee_velocity schedule().ee_velocity_size() entries (a point mass's x y z
  // [m/s]; a rigid platform's twist [v_G; ω], [m/s] then [rad/s], world frame); either may be
  // empty when the schedule does not measure it (and is ignored when given to a schedule that
  // does not), an empty one the schedule needs, or an EE velocity of another size, is
  // status.measurements_missing (command 0); CheckEeVelocitySize names the mismatch. Other sizes
  // are a broken invariant (CDPM_DEMAND). noexcept and allocation-free.
  ControllerStatus Step(double s, const Eigen::Ref<const Eigen::VectorXd>& measured_tensions,
                        const Eigen::Ref<const Eigen::VectorXd>& anchor_tensions,
                        const Eigen::Ref<const Eigen::VectorXd>& ee_velocity,
                        const Eigen::Ref<const Eigen::VectorXd>& length_offsets,
                        Eigen::Ref<Eigen::VectorXd> command) noexcept;

  // Throws InputError "<where>: the schedule's ee-velocity sensor measures 6 entries (...), got 3"
  // when a caller's EE velocity has a size the schedule's law does not read (nothing without
  // ee-velocity). For set-up, before the loop that calls Step.
  void CheckEeVelocitySize(int size, const std::string& where) const;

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
  // Both Steps: the gains and T_ref at s, the status's range and clamp.
  void EvaluateLaw(double s, ControllerStatus* status) noexcept;

  GainSchedule schedule_;
  ControllerOptions options_;
  // Mutable: last_evaluation() completes the parts Step left out.
  mutable ScheduleWorkspace workspace_;
  mutable ScheduleEvaluation evaluation_;
  mutable bool evaluation_complete_ = true;
  double last_s_ = 0.0;  // the s of the last evaluation
  Eigen::VectorXd delta_tension_;  // N
  Eigen::VectorXd delta_anchor_;   // N (anchor-tension), else empty
};

// The position-scheduled step (docs/model.md §10): the same law with the gains and the nominal
// configuration of a workspace schedule evaluated at the commanded EE position p_cmd and
// acceleration a_cmd: ΔT = T_measured − T_ref(p_cmd, a_cmd), ΔL = L − L_nom(p_cmd, a_cmd) (the
// caller's winch offsets), u as above with K_T(p_cmd), K_L(p_cmd). Defined in
// workspace_vibration_controller.cc.
struct WorkspaceControllerStatus {
  unsigned status = 0;         // WorkspaceStatusBit flags of the evaluation (clamping, infeasible cell)
  bool clamped = false;        // p_cmd outside the box (or not finite): evaluated at its boundary
  bool infeasible_cell = false;  // the cell touches an infeasible node (kWorkspaceInfeasibleCell)
  bool inputs_finite = true;   // false: p_cmd, a_cmd, a tension or an offset was NaN/inf; command 0
  int num_saturated = 0;       // entries of u cut to [command_min, command_max]
  // The schedule's sensor set needs a measurement this Step was not given (as
  // ControllerStatus::measurements_missing): the command is 0.
  bool measurements_missing = false;
};

class WorkspaceVibrationController final {
 public:
  // Keeps its own copy of the schedule and preallocates everything Step needs.
  explicit WorkspaceVibrationController(WorkspaceSchedule schedule, ControllerOptions options = {});

  // p_cmd [m], a_cmd [m/s²]: the commanded EE position and acceleration; measured_tensions: N
  // EE-end tensions [N]; length_offsets: N winch offsets ΔL = L − L_nom [m] (ignored, may be
  // empty, for the length actuator); command: N, written. With no feasible corner around p_cmd
  // the command is 0 (kWorkspaceNoFeasibleCorner in the status). noexcept and allocation-free;
  // wrong sizes are a broken invariant (CDPM_DEMAND). A schedule whose sensor set needs more
  // (schedule().sensors().extended()) gets a zero command and status.measurements_missing: use
  // the Step below.
  WorkspaceControllerStatus Step(const Eigen::Vector3d& p_cmd, const Eigen::Vector3d& a_cmd,
                                 const Eigen::Ref<const Eigen::VectorXd>& measured_tensions,
                                 const Eigen::Ref<const Eigen::VectorXd>& length_offsets,
                                 Eigen::Ref<Eigen::VectorXd> command) noexcept;

  // The step with the anchor-end tensions (N [N]) too: u gains − K_A(p) (T_a − T_a,ref(p, a)).
  // anchor_tensions may be empty when the schedule does not measure them (and is ignored when
  // given to one that does not); empty for one that does is status.measurements_missing
  // (command 0). Other sizes are a broken invariant. noexcept and allocation-free.
  WorkspaceControllerStatus Step(const Eigen::Vector3d& p_cmd, const Eigen::Vector3d& a_cmd,
                                 const Eigen::Ref<const Eigen::VectorXd>& measured_tensions,
                                 const Eigen::Ref<const Eigen::VectorXd>& anchor_tensions,
                                 const Eigen::Ref<const Eigen::VectorXd>& length_offsets,
                                 Eigen::Ref<Eigen::VectorXd> command) noexcept;

  const WorkspaceSchedule& schedule() const { return schedule_; }
  const ControllerOptions& options() const { return options_; }
  int num_cables() const { return schedule_.num_cables(); }
  // The schedule evaluated by the last Step; the first call after a Step completes L_nom (the
  // winch command is L_nom + ΔL). noexcept and allocation-free; not thread-safe against Step.
  const WorkspaceEvaluation& last_evaluation() const noexcept;

 private:
  // Both Steps: the gains and T_ref (T_a,ref) at (p_cmd, a_cmd), the status's flags; false when
  // no corner of the cell is feasible (the command is then 0).
  bool EvaluateLaw(const Eigen::Vector3d& p_cmd, const Eigen::Vector3d& a_cmd,
                   WorkspaceControllerStatus* status) noexcept;

  WorkspaceSchedule schedule_;
  ControllerOptions options_;
  mutable WorkspaceEvaluation evaluation_;
  mutable bool evaluation_complete_ = true;
  Eigen::Vector3d last_p_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d last_a_ = Eigen::Vector3d::Zero();
  Eigen::VectorXd delta_tension_;  // N
  Eigen::VectorXd delta_anchor_;   // N (anchor-tension), else empty
};

}  // namespace cdpm

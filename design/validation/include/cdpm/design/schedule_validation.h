#pragma once
// Validation of a gain schedule (docs/validate-command.md): does the schedule, as the
// runtime interpolates it, do what it claims on the robot it will run on?
//  (a) the fingerprint recorded in the file is its embedded robot's and the reference robot's;
//  (b) at every sample and at `points_between_samples` points between neighbours: the nominal
//      configuration recomputed (IK at the trajectory's point + Linearize), the runtime's
//      interpolated gains, the closed loop recomputed from scratch: strict stability, min EE ζ and
//      σ against the schedule's own targets, and the recorded figures reproduced at the samples;
//  (c) robustness: EE mass ±20 %, winch lag 10 and 20 ms, twice the elements per cable;
//  (d) a nonlinear simulation of the trajectory with the schedule against the same run without
//      control: completed, no slack element, smaller EE error (max and mean, every axis).
//      For a rigid platform, (b) and (c) use the platform's IK and linearisation (nominal_model.h)
//      and (d) its Newton–Euler simulation, with the orientation errors as notes.
#include <optional>
#include <string>
#include <vector>

#include "cdpm/design/closed_loop_criteria.h"
#include "cdpm/design/inverse_kinematics.h"
#include "cdpm/design/simulation.h"
#include "cdpm/design/trajectory.h"
#include "cdpm/runtime/gain_schedule.h"
#include "cdpm/runtime/robot_description.h"

namespace cdpm {

// How a check's value must compare with its limit.
enum class CheckRelation { kLess, kLessEqual, kGreaterEqual, kGreater, kEqual };

// The symbol the table and the JSON show: "<", "<=", ">=", ">", "==".
const char* CheckRelationSymbol(CheckRelation relation);
// value <relation> limit; false when either is NaN.
bool RelationHolds(CheckRelation relation, double value, double limit);

// One row of the validation table. `passed` = value <relation> limit.
struct ValidationCheck {
  std::string name;      // e.g. "closed_loop.min_ee_damping"
  bool passed = false;
  double value = 0.0;    // the measured figure (unit in `unit`)
  double limit = 0.0;    // the bound it is held to
  CheckRelation relation = CheckRelation::kEqual;  // value relation limit must hold
  std::string unit;      // e.g. "1/s", "mm", "" (dimensionless)
  std::string detail;    // where the worst case is, or why the check was skipped
};

struct ValidationOptions {
  int points_between_samples = kPointsBetweenSamples;  // >= 1 points strictly between neighbours (the design's)
  double ee_mass_variation = 0.2;   // robustness: EE mass × (1 ± this)
  std::vector<double> winch_lags = {0.01, 0.02};  // robustness: τ [s] (rate actuator only)
  int element_factor = 2;           // robustness: elements per cable × this
  // Robustness variants must stay strictly stable and keep at least this fraction of the
  // nominal damping limit on the EE modes (they are model errors the design did not see).
  double robust_damping_fraction = 0.5;
  // The winch-lag variants are held to this absolute floor instead: a lag inside the loop's
  // bandwidth caps what any static gain can do. On the paper circle, gains designed FOR τ = 20 ms
  // reach at best min EE ζ ≈ 0.22 (`synthesize --winch-lag 0.02`), and for τ = 10 ms ≈ 0.41, so
  // half of a 0.7 target is unattainable there whatever the design; 0.1 still means 30–100 times
  // the structure's own damping.
  double lag_damping_floor = 0.1;
  bool robustness = true;           // run (c)
  bool simulate = true;             // run (d)
  // [s]; 0: the schedule's range (one period), or twice it for a non-periodic trajectory that
  // ends at rest: the motion, then as long at rest (simulation_check.h, DefaultSimulationDuration).
  double simulation_duration = 0.0;
  // (d) compares the residual vibration, RMS of the EE error over the last part of the run, from
  // this fraction of the duration on, with and without control. The start (from rest onto a
  // trajectory that starts moving) is a velocity step that no feedback removes; the max and mean
  // errors over the whole run are reported as notes.
  double residual_from_fraction = 0.5;
  int threads = 0;                  // 0: std::thread::hardware_concurrency()
  // Given context (the validate command's --trajectory, --ik): replaces what ReadScheduleContext
  // read or assumed, with a note. The caller refuses a trajectory that contradicts the record.
  std::optional<Trajectory> trajectory;
  std::optional<IkMethod> ik;

  void Validate() const;  // throws InputError naming the field
};

// Where the schedule's claims come from (recorded in the file, or derived; stated in the table).
struct ScheduleTargets {
  double min_ee_damping = 0.0;   // ζ limit [-]
  double min_ee_decay = 0.0;     // σ limit [1/s]
  double participation_min = 0.2;
  std::string damping_source, decay_source;  // e.g. "provenance.extras.damping_target"
};

// The design context read back from a schedule: the trajectory, the IK method, the damping the
// design assumed and its targets. From the schedule's design record when it has one
// (ScheduleData::design); otherwise from the provenance extras the synthesize command wrote before
// the record existed ("trajectory_json", "ik", "participation_min", "damping_target",
// "decay_min"). Anything still missing is reconstructed and a note saying "not recorded" states
// exactly what is assumed. Throws InputError naming the field for a malformed recorded value.
struct ScheduleContext {
  Trajectory trajectory = PaperCircle();
  IkMethod ik = IkMethod::kSag;
  double structural_alpha = 0.0, structural_beta = 0.0;  // used in the linear checks
  ScheduleTargets targets;
  std::vector<std::string> notes;
};
ScheduleContext ReadScheduleContext(const GainSchedule& schedule);

// The closed loop along s (b), for plots: one entry per evaluation point.
struct ScheduleScan {
  std::vector<double> s;                    // [s]
  std::vector<bool> at_sample;              // s is a sample of the schedule
  std::vector<double> min_ee_damping;       // ζ [-]
  std::vector<double> min_ee_decay;         // σ [1/s]
  std::vector<double> spectral_abscissa;    // [1/s]
  std::vector<double> length_error;         // max_i |L_i(s) interpolated − L_i IK| [m]
};

struct ValidationReport {
  std::vector<ValidationCheck> checks;
  ScheduleContext context;
  ScheduleScan scan;
  // (d) runs (empty series when not simulated): without control and with the schedule.
  SimulationResult uncontrolled, scheduled;
  double wall_time_s = 0.0;
  double scan_time_s = 0.0, robustness_time_s = 0.0, simulation_time_s = 0.0;  // wall, per part

  bool passed() const;
};

// (a) alone, on the file's text (before it is loaded, so that a tampered file still gets a table
// row). Reference: `reference_robot` when given; otherwise the embedded paper robot if the
// schedule's robot is named like it (PaperRobot().name), else the schedule's own robot (then only
// the integrity of the file is checked, and `detail` says so). Throws InputError when the text is
// not JSON or lacks robot / robot_fingerprint, and CheckSameKindOfRobot's error when the
// reference robot is not of the schedule's kind.
ValidationCheck CheckScheduleFingerprint(const std::string& schedule_json,
                                         const RobotDescription* reference_robot);

// Throws InputError "<where>: the schedule was designed for a rigid platform (robot version 2),
// the given robot "R" has a point-mass EE (robot version 1); ..." (or the other way round) when
// one robot has a platform and the other has not: no gain of one kind means anything on the other.
void CheckSameKindOfRobot(const RobotDescription& schedule_robot, const RobotDescription& given,
                          const std::string& where);

// The text of a schedule file; InputError naming the path when it cannot be read.
std::string ReadScheduleFile(const std::string& path);

// (b)–(d) on a loaded schedule (its robot must be the reference one: run (a) first).
ValidationReport ValidateSchedule(const GainSchedule& schedule, const ValidationOptions& options = {});

// The table: one line per check (name, value, relation, limit, PASS/FAIL, detail).
std::string ValidationTable(const std::vector<ValidationCheck>& checks);
// {"passed": bool, "checks": [{name, passed, value, limit, relation, unit, detail}],
//  "notes": [...], "wall_time_s": t}. Non-finite values are written as strings ("inf").
std::string ValidationJson(const std::vector<ValidationCheck>& checks,
                           const std::vector<std::string>& notes, double wall_time_s);

}  // namespace cdpm

#pragma once
// The gain-schedule file, version 1 (docs/schedule-format.md; docs/model.md §7): the robot
// it was designed for, the actuator, the scheduling variable s and, at samples s_k, the nominal
// configuration, the gains and the closed-loop figures achieved. The design side builds a
// ScheduleData and writes it through GainScheduleToJson; controllers load it with LoadGainSchedule.
#include <Eigen/Core>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "cdpm/runtime/robot_description.h"

namespace cdpm {

// model.md §5. kRate: u = ΔL̇ [m/s]; kLength: u = ΔL [m] (the seed's).
enum class ActuatorKind { kRate, kLength };
// PCHIP: Fritsch–Carlson, shape preserving (no overshoot; C1). Spline: the C2 cubic spline through
// the samples (periodic for a periodic schedule, natural end conditions otherwise); O(h⁴) accurate on
// smooth data, which the nominal lengths are (PCHIP flattens them at every extremum).
enum class Interpolation { kLinear, kPchip, kSpline };

const char* ActuatorKindName(ActuatorKind kind);           // "rate" | "length"
const char* InterpolationName(Interpolation interpolation);  // "linear" | "pchip" | "spline"
// The inverses of ActuatorKindName and InterpolationName; false (and *out untouched) for any other
// name.
bool ActuatorKindFromName(const std::string& name, ActuatorKind* out);
bool InterpolationFromName(const std::string& name, Interpolation* out);

// The measurements a schedule's law feeds back (docs/schedule-format.md, "Sensors"): always the N
// EE-end tensions and the N winch offsets (the leak); optionally the N anchor-end tensions (a load
// cell at the winch) and the EE velocity x y z. In a file, the optional root key "sensors" lists
// them (["ee-tension", "anchor-tension", "ee-velocity"]); absent: the EE-end tensions alone.
struct ScheduleSensors {
  bool anchor_tension = false;  // per sample K_A (N × N) and anchor_tensions_ref (N)
  bool ee_velocity = false;     // per sample K_V (N × e) and ee_velocity_ref (e), e = EeVelocitySize

  // More than the EE-end tensions: the controller needs the extended Step.
  bool extended() const { return anchor_tension || ee_velocity; }
  // "ee-tension", "ee-tension,anchor-tension", "ee-tension,anchor-tension,ee-velocity", ...
  std::string ListName() const;
  bool operator==(const ScheduleSensors& o) const {
    return anchor_tension == o.anchor_tension && ee_velocity == o.ee_velocity;
  }
  bool operator!=(const ScheduleSensors& o) const { return !(*this == o); }
};

struct ScheduleSample {
  double s = 0.0;                  // the scheduling variable (time [s] for variable "time")
  Eigen::Vector3d ee_position = Eigen::Vector3d::Zero();  // nominal EE position [m], world frame
  Eigen::VectorXd lengths;         // L: N nominal unstressed cable lengths [m], > 0
  Eigen::VectorXd tensions_ref;    // T_ref: N nominal EE-end tensions [N], >= 0
  // A rigid platform's schedule (robot version 2) only, else empty: 3, the nominal orientation
  // at s, the rotation vector of R (body → world) [rad], |φ| <= π. A record of the design's pose
  // (with ee_position, the centre of mass G); the runtime does not interpolate it.
  Eigen::VectorXd ee_orientation;
  Eigen::MatrixXd K_T;             // N × N; row i: cable i's command per newton of ΔT_j
                                   // ([m/s]/N for rate, m/N for length)
  Eigen::VectorXd K_L;             // N, the diagonal leak [1/s], >= 0 (rate); zeros (or empty) for length
  // Sensor set with anchor-tension (else empty): N × N, row i: cable i's command per newton of
  // the anchor-end tension variation ΔT_a,j = T_a,j − T_a,ref,j (units as K_T).
  Eigen::MatrixXd K_A;
  Eigen::VectorXd anchor_tensions_ref;  // T_a,ref: N nominal anchor-end tensions [N], >= 0
  // Sensor set with ee-velocity (else empty): N × 3, row i: cable i's command per m/s of the EE
  // velocity variation Δv = v − v_ref ([m/s]/[m/s] for rate, s for length). A rigid platform's:
  // N × 6 on its twist [v_G; ω] (the centre of mass's velocity [m/s], then the angular velocity in
  // the world frame [rad/s], model.md §9; docs/schedule-format.md, "Sensors").
  Eigen::MatrixXd K_V;
  // v_ref: 3 (a platform's 6: [v_G; ω]), the nominal EE velocity at s [m/s, rad/s], world frame
  // (the time derivative of the nominal EE pose along the trajectory; 0 where the EE is held).
  Eigen::VectorXd ee_velocity_ref;
  double min_ee_damping = 0.0;     // min ζ over the EE modes, recomputed independently [-]
  double spectral_abscissa = 0.0;  // max Re λ over all closed-loop eigenvalues [1/s]
};

struct ScheduleProvenance {
  std::string goal;          // e.g. "max-damping"
  std::string solver;        // e.g. "ipopt"
  std::string tool_version;  // e.g. "cdpm-design 0.1.0"
  std::string date;          // ISO 8601, UTC
  double structural_alpha = 0.0;  // Rayleigh α assumed by the design [1/s], >= 0
  double structural_beta = 0.0;   // Rayleigh β assumed by the design [s], >= 0
  int elements_per_cable = 0;     // FE elements per cable used by the design (0: not stated)
  std::map<std::string, std::string> extras;  // free-form key/value pairs, kept verbatim
};

// What the schedule was designed for and how (docs/schedule-format.md, "design"): written by
// `cdpm-design synthesize`, read back by validate, simulate and report so that none of them has to
// guess. Absent in files written before the record existed (ScheduleData::design is then empty).
// The weights of the min-vibration goal (design.vibration in the file; docs/schedule-format.md).
struct ScheduleVibrationWeights {
  double rate_weight = 0.0;    // w_u [s] of the commanded winch rate in z, >= 0
  double offset_weight = 0.0;  // w_L [-] of the winch offsets in z, >= 0
  double impulse_weights[3] = {0.0, 0.0, 0.0};  // of the EE impulses along x, y, z, >= 0
  double start_weight = 0.0;   // of the trajectory's quasi-static start direction, >= 0
  // The keys below are absent in files written before they existed (read as 0 / not recorded).
  double tension_weight = 0.0;  // w_T [m/N] of the EE-end tension variations in z, >= 0
  // μ of the continuity term toward each sample's warm start, >= 0 (older files: in
  // provenance.extras.vibration_continuity, kept there verbatim).
  std::optional<double> continuity;
  // The largest ζ margin above damping_target that a repair gave a sample, in [0, 1].
  std::optional<double> repair_damping_margin_max;
};

// A design target lowered to what tension feedback reached (docs/schedule-format.md, "reach";
// docs/synthesis.md, "Targets the winches can reach"): the record's value is margin × reached.
struct ScheduleTargetCap {
  std::string target;             // "decay_min" | "damping_target"
  double requested = 0.0;         // the target before the cap (1/s for decay_min)
  double reached = 0.0;           // the least value reached over the samples that missed it
  double margin = 0.0;            // in (0, 1]
  double s = 0.0;                 // the sample where that least value was reached [s]
  double mode_frequency_hz = 0.0; // its weakest EE mode there [Hz]
  double mode_participation = 0.0;  // that mode's EE participation [-]
  int samples_missed = 0;         // samples whose synthesis missed the requested target, >= 1
};

struct ScheduleDesignRecord {
  // The trajectory the samples lie on, as the trajectory file's JSON object (docs/trajectory-
  // format.md) in compact text; the runtime keeps it verbatim and the design tools parse it.
  std::string trajectory_json;
  std::string ik;         // the nominal configuration's inverse kinematics: "massless" | "sag"
  std::string goal;       // the synthesis goal, e.g. "max-damping", "baseline", "constant-gain"
  std::string structure;  // K_T's structure: "full" | "diagonal"
  int samples = 0;        // design samples along the trajectory, >= 2
  double damping_target = 0.0;     // ζ target (or floor) of the EE modes [-], in [0, 1]
  double decay_min = 0.0;          // σ floor of the EE modes [1/s], >= 0
  double participation_min = 0.0;  // π_min: a mode is an EE mode when π >= π_min [-], in [0, 1]
  double gain_bound = 0.0;         // bound on every normalised gain entry [-], > 0
  // Where the provenance's structural_alpha/beta came from: "robot" (its Rayleigh coefficients),
  // "given" (--beta), "assumed" (the robot states none; β assumed), "none".
  std::string structural_damping;
  // The min-vibration goal's weights; absent for the other goals (and in older files).
  std::optional<ScheduleVibrationWeights> vibration;
  // The targets capped at the winches' reach; empty when none was (and in older files).
  std::vector<ScheduleTargetCap> reach_caps;
};

struct ScheduleData {
  RobotDescription robot;  // embedded in full; its fingerprint is derived on write, checked on load
  ActuatorKind actuator = ActuatorKind::kRate;
  double winch_lag = 0.0;  // τ [s], >= 0; must be 0 for kLength
  std::string variable = "time";  // the only scheduling variable of version 1
  double s_min = 0.0;      // range of s; non-periodic: s_min = samples.front().s, s_max = back().s
  double s_max = 0.0;      // periodic: period = s_max − s_min (see docs/schedule-format.md)
  bool periodic = false;
  Interpolation interpolation = Interpolation::kPchip;  // of the gains K_T, K_L (K_A, K_V)
  ScheduleSensors sensors;  // what the law measures; default: the EE-end tensions (and offsets)
  // Of the nominal configuration (lengths, tensions_ref, ee_position; anchor_tensions_ref and
  // ee_velocity_ref). In a file, when absent,
  // the same as `interpolation` (files written before the field existed read unchanged).
  Interpolation nominal_interpolation = Interpolation::kPchip;
  ScheduleProvenance provenance;
  std::optional<ScheduleDesignRecord> design;  // absent in files written before it existed
  std::vector<ScheduleSample> samples;  // >= 2, s strictly increasing
};

// The tables the interpolator reads, built once by GainSchedule::FromData.
// One column per knot; a column packs, in this order: K_T (N × N, column-major), K_L (N),
// lengths (N), tensions_ref (N), ee_position (3) — PackedSize(N) = N² + 3N + 3 rows — then,
// for an extended sensor set, K_A (N², column-major, if anchor-tension), K_V (eN, column-major,
// if ee-velocity; e = EeVelocitySize), anchor_tensions_ref (N, if anchor-tension), ee_velocity_ref
// (e, if ee-velocity): ExtraGainRows + ExtraNominalRows more rows.
// Periodic schedules whose last sample is not a repeat of the first get one extra knot at s_max
// carrying the first sample's values, so every schedule interpolates over [knots.front(), knots.back()].
struct ScheduleTables {
  std::vector<double> knots;  // strictly increasing
  Eigen::MatrixXd values;     // packed size × knots.size()
  Eigen::MatrixXd slopes;     // d values / ds at the knots for cubic rows; empty when all linear
};

inline int PackedSize(int num_cables) { return num_cables * num_cables + 3 * num_cables + 3; }
// The leading rows of a packed column that hold the gains (K_T, K_L); the nominal rows follow.
inline int GainRows(int num_cables) { return num_cables * num_cables + num_cables; }
// The width e of the EE velocity a sensor set with ee-velocity measures: 3 for a point mass
// (x y z), 6 for a rigid platform's twist [v_G; ω].
inline int EeVelocitySize(bool platform) { return platform ? 6 : 3; }
// The extra rows after PackedSize(N): the gains K_A, K_V, then the references T_a,ref, v_ref
// (velocity_size: EeVelocitySize).
inline int ExtraGainRows(int num_cables, const ScheduleSensors& sensors, int velocity_size = 3) {
  return (sensors.anchor_tension ? num_cables * num_cables : 0) +
         (sensors.ee_velocity ? velocity_size * num_cables : 0);
}
inline int ExtraNominalRows(int num_cables, const ScheduleSensors& sensors, int velocity_size = 3) {
  return (sensors.anchor_tension ? num_cables : 0) + (sensors.ee_velocity ? velocity_size : 0);
}

// An immutable, validated schedule.
class GainSchedule final {
 public:
  // Validates everything (dimensions consistent with N = robot.num_cables(), finite numbers,
  // s strictly increasing, >= 2 samples, the range, periodic closure, actuator rules) and builds
  // the interpolation tables. Throws InputError with a message naming the path in the file's
  // terms, e.g. "schedule.samples[3].K_T: expected 4 × 4, got 3 × 4".
  static GainSchedule FromData(ScheduleData data);

  const ScheduleData& data() const { return data_; }
  const std::string& fingerprint() const { return fingerprint_; }  // RobotFingerprint(robot)
  int num_cables() const { return data_.robot.num_cables(); }
  int num_samples() const { return static_cast<int>(data_.samples.size()); }
  ActuatorKind actuator() const { return data_.actuator; }
  Interpolation interpolation() const { return data_.interpolation; }
  const ScheduleSensors& sensors() const { return data_.sensors; }
  // The EE velocity entries the law reads: 0 (no ee-velocity), 3 (point mass), 6 (platform twist).
  int ee_velocity_size() const {
    return data_.sensors.ee_velocity ? EeVelocitySize(data_.robot.platform.has_value()) : 0;
  }
  Interpolation nominal_interpolation() const { return data_.nominal_interpolation; }
  bool periodic() const { return data_.periodic; }
  double s_min() const { return data_.s_min; }
  double s_max() const { return data_.s_max; }
  const ScheduleTables& tables() const { return tables_; }

 private:
  GainSchedule() = default;
  ScheduleData data_;
  std::string fingerprint_;
  ScheduleTables tables_;
};

// Parses and validates a schedule file's text. Every message is one line starting with the JSON
// path under `where`: "schedule.samples[7].K_T[2][1]: expected a finite number, got \"abc\"".
// The embedded robot is parsed with where = "<where>.robot". Unknown keys are errors
// at every level but provenance.extras (docs/schedule-format.md); a version other than 1 is rejected.
GainSchedule ParseGainSchedule(const std::string& json_text, const std::string& where = "schedule");
// Reads a file; messages are "<path>: <message of ParseGainSchedule>".
GainSchedule LoadGainSchedule(const std::string& path);

// The file format (docs/schedule-format.md). Numbers are written with the shortest text that reads
// back to the same bits, so ParseGainSchedule(GainScheduleToJson(g)) has data equal to g's, bit
// for bit, and writing it again gives the same text.
std::string GainScheduleToJson(const GainSchedule& schedule);
// Writes GainScheduleToJson atomically (a temporary file renamed into place).
void SaveGainSchedule(const GainSchedule& schedule, const std::string& path);

}  // namespace cdpm

/* The runtime library's C API: load a gain schedule (docs/schedule-format.md), evaluate it, run
 * the vibration controller of docs/model.md §5. For C controllers and other languages.
 *
 * Conventions: N = number of cables. Matrices are row-major: K_T[i * N + j] is row i (cable i's
 * command), column j (per newton of ΔT_j). Functions that create something return NULL on
 * failure and write a one-line message (NUL-terminated, truncated to error_size) to `error`
 * when it is not NULL. Evaluate and step are allocation-free and never fail on finite input;
 * a handle must not be used by two threads at once (each holds its own workspace). */
#ifndef CDPM_RUNTIME_CDPM_RUNTIME_H_
#define CDPM_RUNTIME_CDPM_RUNTIME_H_

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct cdpm_schedule cdpm_schedule;
typedef struct cdpm_controller cdpm_controller;

enum cdpm_actuator { CDPM_ACTUATOR_RATE = 0, CDPM_ACTUATOR_LENGTH = 1 };

/* Where s fell (ScheduleRange): evaluated at s, at s_min (below, not finite) or at s_max (above). */
enum cdpm_range {
  CDPM_RANGE_INSIDE = 0,
  CDPM_RANGE_CLAMPED_BELOW = 1,
  CDPM_RANGE_CLAMPED_ABOVE = 2,
  CDPM_RANGE_NOT_FINITE = 3
};

typedef struct cdpm_step_status {
  int range;          /* enum cdpm_range */
  int clamped;        /* 1 when range != CDPM_RANGE_INSIDE */
  int inputs_finite;  /* 0: s, a tension or an offset was NaN/inf and the command is 0 */
  int num_saturated;  /* command entries cut to [command_min, command_max] */
} cdpm_step_status;

const char* cdpm_runtime_version(void); /* the project version, e.g. "0.1.0" */

/* Loads and validates a schedule file; messages "<path>: schedule.samples[7].K_T[2][1]: ...". */
cdpm_schedule* cdpm_schedule_load(const char* path, char* error, size_t error_size);
/* Parses `length` bytes of JSON text (no terminator needed); messages "schedule....: ...". */
cdpm_schedule* cdpm_schedule_parse(const char* text, size_t length, char* error, size_t error_size);
void cdpm_schedule_destroy(cdpm_schedule* schedule); /* NULL: nothing */

int cdpm_schedule_num_cables(const cdpm_schedule* schedule);
int cdpm_schedule_num_samples(const cdpm_schedule* schedule);
int cdpm_schedule_actuator(const cdpm_schedule* schedule); /* enum cdpm_actuator */
int cdpm_schedule_periodic(const cdpm_schedule* schedule); /* 1 or 0 */
double cdpm_schedule_s_min(const cdpm_schedule* schedule);
double cdpm_schedule_s_max(const cdpm_schedule* schedule);
double cdpm_schedule_winch_lag(const cdpm_schedule* schedule); /* τ [s] */
const char* cdpm_schedule_fingerprint(const cdpm_schedule* schedule); /* "fnv1a64:..." */

/* The measurements a schedule's law needs besides the EE-end tensions and the winch offsets
 * (docs/schedule-format.md, "Sensors"): bit flags; 0 for a tension-only schedule (or NULL). */
enum cdpm_sensor_bit { CDPM_SENSOR_ANCHOR_TENSION = 1, CDPM_SENSOR_EE_VELOCITY = 2 };
int cdpm_schedule_sensors(const cdpm_schedule* schedule);
/* The entries of the EE velocity cdpm_controller_step_sensors reads: 0 (no ee-velocity, or NULL),
 * 3 (a point mass: x y z), 6 (a rigid platform's twist: v_G x y z, then ω x y z). */
int cdpm_schedule_ee_velocity_size(const cdpm_schedule* schedule);

/* The schedule at s. Outputs (any may be NULL): K_T N × N row-major, K_L N [1/s], lengths N [m],
 * tensions_ref N [N]. Returns an enum cdpm_range, or -1 when schedule is NULL. */
int cdpm_schedule_evaluate(cdpm_schedule* schedule, double s, double* K_T, double* K_L,
                           double* lengths, double* tensions_ref);

/* A controller on its own copy of the schedule; the schedule may be destroyed afterwards.
 * Saturation: each command entry is cut to [command_min, command_max] (-INFINITY, INFINITY: none). */
cdpm_controller* cdpm_controller_create(const cdpm_schedule* schedule, double command_min,
                                        double command_max, char* error, size_t error_size);
void cdpm_controller_destroy(cdpm_controller* controller); /* NULL: nothing */

/* One step of the law (model.md §5): measured_tensions N EE-end tensions [N]; length_offsets N
 * winch offsets ΔL [m] (may be NULL for the length actuator); command N, written (ΔL̇ [m/s] for
 * rate, ΔL [m] for length). status may be NULL. Returns 0, -1 when a required pointer is NULL,
 * or -2 (command set to 0) when the schedule needs more measurements (cdpm_schedule_sensors != 0):
 * use cdpm_controller_step_sensors. */
int cdpm_controller_step(cdpm_controller* controller, double s, const double* measured_tensions,
                         const double* length_offsets, double* command, cdpm_step_status* status);
/* The same with the extra measurements: anchor_tensions N anchor-end tensions [N], ee_velocity
 * cdpm_schedule_ee_velocity_size entries: a point mass's EE velocity x y z [m/s], a rigid
 * platform's twist v_G x y z [m/s], ω x y z [rad/s] (world frame); each may be NULL when the schedule does not measure it (ignored when
 * it does not). Returns 0, -1 when a required pointer is NULL, -2 (command 0) when a measurement
 * the schedule needs is NULL. Allocation-free. */
int cdpm_controller_step_sensors(cdpm_controller* controller, double s, const double* measured_tensions,
                                 const double* anchor_tensions, const double* ee_velocity,
                                 const double* length_offsets, double* command,
                                 cdpm_step_status* status);

/* ---- Workspace schedules (docs/model.md §10; docs/schedule-format.md, "Workspace schedules"):
 * scheduled by the commanded EE position p_cmd [m] and acceleration a_cmd [m/s²]. */
typedef struct cdpm_workspace_schedule cdpm_workspace_schedule;
typedef struct cdpm_workspace_controller cdpm_workspace_controller;

/* Bits of a workspace evaluation's status (WorkspaceStatusBit). */
enum cdpm_workspace_status_bit {
  CDPM_WORKSPACE_CLAMPED_X = 1,         /* p_cmd.x outside the box: evaluated at its boundary */
  CDPM_WORKSPACE_CLAMPED_Y = 2,
  CDPM_WORKSPACE_CLAMPED_Z = 4,
  CDPM_WORKSPACE_NOT_FINITE = 8,        /* p_cmd or a_cmd NaN/inf: box centre, a = 0 */
  CDPM_WORKSPACE_INFEASIBLE_CELL = 16,  /* the cell touches an infeasible node */
  CDPM_WORKSPACE_NO_FEASIBLE_CORNER = 32 /* no feasible corner: outputs (and the command) are 0 */
};

typedef struct cdpm_workspace_step_status {
  unsigned status;     /* enum cdpm_workspace_status_bit flags */
  int clamped;         /* 1 when p_cmd was outside the box or not finite */
  int infeasible_cell; /* 1 when the cell touches an infeasible node */
  int inputs_finite;   /* 0: an input was NaN/inf and the command is 0 */
  int num_saturated;   /* command entries cut to [command_min, command_max] */
} cdpm_workspace_step_status;

/* Load / parse as cdpm_schedule_load / _parse; messages "<path>: workspace_schedule....: ...". */
cdpm_workspace_schedule* cdpm_workspace_schedule_load(const char* path, char* error, size_t error_size);
cdpm_workspace_schedule* cdpm_workspace_schedule_parse(const char* text, size_t length, char* error,
                                                       size_t error_size);
void cdpm_workspace_schedule_destroy(cdpm_workspace_schedule* schedule); /* NULL: nothing */
int cdpm_workspace_schedule_num_cables(const cdpm_workspace_schedule* schedule);
int cdpm_workspace_schedule_num_nodes(const cdpm_workspace_schedule* schedule);
int cdpm_workspace_schedule_actuator(const cdpm_workspace_schedule* schedule); /* enum cdpm_actuator */
/* enum cdpm_sensor_bit flags, as cdpm_schedule_sensors (a workspace schedule has at most
 * CDPM_SENSOR_ANCHOR_TENSION); 0 for a tension-only schedule (or NULL). */
int cdpm_workspace_schedule_sensors(const cdpm_workspace_schedule* schedule);
/* The box [m]: box_min[3], box_max[3] written. Returns 0, or -1 on a NULL pointer. */
int cdpm_workspace_schedule_box(const cdpm_workspace_schedule* schedule, double* box_min, double* box_max);
/* The schedule at p_cmd[3], a_cmd[3] (a_cmd NULL: zero). Outputs (any may be NULL): K_T N × N
 * row-major, K_L N, lengths N (L_nom), tensions_ref N (T_ref). Returns the status bits, or -1
 * when schedule or p_cmd is NULL. Allocation-free. */
int cdpm_workspace_schedule_evaluate(cdpm_workspace_schedule* schedule, const double* p_cmd,
                                     const double* a_cmd, double* K_T, double* K_L, double* lengths,
                                     double* tensions_ref);

cdpm_workspace_controller* cdpm_workspace_controller_create(const cdpm_workspace_schedule* schedule,
                                                            double command_min, double command_max,
                                                            char* error, size_t error_size);
void cdpm_workspace_controller_destroy(cdpm_workspace_controller* controller); /* NULL: nothing */
/* One position-scheduled step: p_cmd[3], a_cmd[3] (NULL: zero), measured_tensions N, length_offsets
 * N winch offsets L − L_nom (may be NULL for the length actuator), command N written; nominal_lengths
 * (may be NULL) receives L_nom(p_cmd, a_cmd). status may be NULL. Returns 0, -1 when a required
 * pointer is NULL, or -2 (command set to 0) when the schedule needs more measurements
 * (cdpm_workspace_schedule_sensors != 0): use cdpm_workspace_controller_step_sensors.
 * Allocation-free. */
int cdpm_workspace_controller_step(cdpm_workspace_controller* controller, const double* p_cmd,
                                   const double* a_cmd, const double* measured_tensions,
                                   const double* length_offsets, double* command,
                                   double* nominal_lengths, cdpm_workspace_step_status* status);
/* The same with anchor_tensions, N anchor-end tensions [N] (may be NULL when the schedule does not
 * measure them; ignored then). Returns 0, -1 when a required pointer is NULL, -2 (command 0) when
 * the schedule measures them and anchor_tensions is NULL. Allocation-free. */
int cdpm_workspace_controller_step_sensors(cdpm_workspace_controller* controller, const double* p_cmd,
                                           const double* a_cmd, const double* measured_tensions,
                                           const double* anchor_tensions, const double* length_offsets,
                                           double* command, double* nominal_lengths,
                                           cdpm_workspace_step_status* status);

#ifdef __cplusplus
}
#endif

#endif /* CDPM_RUNTIME_CDPM_RUNTIME_H_ */

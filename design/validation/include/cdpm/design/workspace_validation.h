#pragma once
// Validation of a workspace gain schedule (docs/validate-command.md, "Workspace schedules";
// docs/model.md §10): does the schedule, as the runtime interpolates it, do what it claims
// anywhere in its region?
//  (a) the fingerprint (CheckScheduleFingerprint on the file's text, as for a time schedule);
//  (b) at the feasible nodes, the cell centres, the face centres and `random_points` random
//      points (fixed seed): the static configuration recomputed from scratch (sag IK at the point,
//      a = 0, linearisation with the design's structural damping), the runtime's interpolated
//      gains, the closed loop: strict stability, min EE ζ and σ against the recorded targets, the
//      interpolated nominal lengths against the fresh IK (0.1 mm), and at the nodes the recorded
//      lengths and figures reproduced;
//  (c) nonlinear simulations of trajectories the design never saw — the paper circle (when it
//      lies inside the region; started smoothly, circle_ramp_time), a diagonal line across the region with the quintic time law, a
//      random smooth waypoint spline through the region (fixed seed) — each with the schedule
//      (evaluated at p(t), p̈(t)) against the same run without control — the same schedule
//      with every gain zero, so that both share the nominal lengths and their interpolation
//      error: completed, no slack element, smaller residual EE vibration on every axis.
// The rows are ValidationChecks, so the validate command prints them as for a time schedule.
#include <cstdint>
#include <string>
#include <vector>

#include "cdpm/design/job_distribution.h"
#include "cdpm/design/schedule_validation.h"
#include "cdpm/design/simulation.h"
#include "cdpm/design/trajectory.h"
#include "cdpm/runtime/workspace_schedule.h"

namespace cdpm {

struct WorkspaceValidationOptions {
  int random_points = 200;          // >= 0 uniform random points in the box
  std::uint32_t seed = 20261215;    // of the random points and of the random spline
  bool simulate = true;             // run (c)
  int spline_waypoints = 6;         // >= 2 waypoints of the random spline
  double speed = 0.5;               // [m/s] mean speed of the line and of the spline (their durations)
  // [s] the paper circle's smooth start (Trajectory::RampedCircle: the angular rate ramps C² from 0
  // to ω over this time, then one revolution), as the line starts with its quintic law. 2 s: two
  // periods of the 1.0–1.13 Hz cable swing that no tension feedback damps (closed-loop ζ ≤ 0.009),
  // which the seed's start from rest at 0.63 m/s excites and which then fills the residual window
  // whatever the gains (docs/validate-command.md, "The circle's start"). 0: the seed's circle.
  double circle_ramp_time = 2.0;
  // Residual vibration: RMS of the EE error from this fraction of each run's duration on (as
  // ValidationOptions::residual_from_fraction).
  double residual_from_fraction = 0.5;
  int threads = 0;                  // 0: std::thread::hardware_concurrency(); unused with a distribution

  void Validate() const;  // throws InputError naming the field
};

// What (c) keeps of one simulated run: the figures of its checks and notes (the same on every
// process of a distributed validation; the time series stay on the process that ran it).
struct WorkspaceRunFigures {
  SimulationStatus status = SimulationStatus::kCompleted;
  std::string message;        // the failure (empty: completed)
  double time_reached = 0.0;  // [s]
  double duration_s = 0.0;    // [s] the run's planned duration
  int slack_events = 0;
  double min_tension_n = 0.0;  // [N]
  Eigen::Vector3d ee_error_max_mm = Eigen::Vector3d::Zero();  // max |x_EE − p(t)| per axis [mm]
  // RMS of the EE error minus its 1 s centred moving average from residual_from_fraction of the
  // run on, per axis [mm] (NaN for a run without samples there).
  Eigen::Vector3d residual_vibration_rms_mm = Eigen::Vector3d::Zero();
};

// One simulated trajectory of (c): with the schedule and without control.
struct WorkspaceSimulationRun {
  std::string name;  // "paper-circle", "diagonal-line", "random-spline"
  Trajectory trajectory = PaperCircle();
  WorkspaceRunFigures scheduled, uncontrolled;  // uncontrolled: the schedule with zero gains
};

struct WorkspaceValidationReport {
  std::vector<ValidationCheck> checks;
  std::vector<std::string> notes;
  std::vector<WorkspaceSimulationRun> runs;
  int points = 0;  // evaluated in (b)
  double wall_time_s = 0.0, scan_time_s = 0.0, simulation_time_s = 0.0;

  bool passed() const;
};

// (b) and (c) on a loaded schedule (run (a) on its text first). The evaluation points (in groups)
// and the simulations are the jobs of `distribution` (job_distribution.h; nullptr: the
// options.threads threads of this process); every process of a distributed run must call this with
// the same schedule and options, and every one returns the same report but for the wall times. A
// point that fails is named, and with several processes also the rank that evaluated it.
WorkspaceValidationReport ValidateWorkspaceSchedule(const WorkspaceSchedule& schedule,
                                                    const WorkspaceValidationOptions& options = {},
                                                    JobDistribution* distribution = nullptr);

// The paper circle of (c): PaperCircle() when ramp_time is 0, else the same circle ramped up over
// ramp_time [s] (Trajectory::RampedCircle), named "paper-circle" either way.
Trajectory WorkspaceCircle(double ramp_time);
// The diagonal line of (c): from 10 % inside the box's minimum corner to 10 % inside its
// maximum corner, quintic time law, duration max(4 s, length / speed).
Trajectory WorkspaceDiagonalLine(const WorkspaceSchedule& schedule, double speed);
// The random spline of (c): `waypoints` uniform points in the box shrunk by 20 % per side,
// clamped ends, times proportional to the chord lengths at `speed`; pulled towards the centre
// (×0.8, up to 8 times) until it stays inside the box.
Trajectory WorkspaceRandomSpline(const WorkspaceSchedule& schedule, int waypoints, double speed,
                                 std::uint32_t seed);

}  // namespace cdpm

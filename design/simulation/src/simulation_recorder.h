#pragma once
// What a simulation run records (simulation.h): the time series at the output interval and the
// running statistics of the summary (per-axis EE errors, cable-1 midpoint, tensions and slack
// events, winch effort). Preallocated at construction; Record and TrackTensions do not allocate.
#include <Eigen/Core>

#include "cdpm/design/simulation.h"
#include "cdpm/design/trajectory.h"
#include "fe_dynamics.h"
#include "simulated_dynamics.h"

namespace cdpm::detail {

// Running statistics of one 3-vector signal.
struct AxisStats {
  Eigen::Vector3d max_abs = Eigen::Vector3d::Zero(), sum_abs = Eigen::Vector3d::Zero(),
                  sum_sq = Eigen::Vector3d::Zero();
  Eigen::Vector3d min = Eigen::Vector3d::Constant(INFINITY), max = Eigen::Vector3d::Constant(-INFINITY);
  long count = 0;
  void Add(const Eigen::Vector3d& e);
  Eigen::Vector3d mean_abs() const;
  Eigen::Vector3d rms() const;
};

class SimulationRecorder final {
 public:
  // The state at a control instant, for Record: x, v ndof; the rest N [N, m, m/s, command unit].
  struct Instant {
    const Eigen::VectorXd& x;
    const Eigen::VectorXd& v;
    const Eigen::VectorXd& tension_ee_end;
    const Eigen::MatrixXd& element_tensions;  // N × n, FeDynamics::element_tensions()
    const Eigen::VectorXd& offset;
    const Eigen::VectorXd& rate;
    const Eigen::VectorXd& command;
  };

  // Fills result->summary's run sizes and sizes result->series for num_periods control periods.
  // robot, dynamics (the EE read from a state), trajectory, nominal and result: not owned,
  // outlive the recorder. A robot with a platform also records its orientation error.
  SimulationRecorder(const RobotDescription& robot, const SimulatedDynamics& dynamics,
                     const Trajectory& trajectory, LengthProgram* nominal,
                     const SimulationOptions& options, long num_periods, SimulationResult* result);

  // Element tensions (N × n) after a step: min/max per cable and taut → slack transitions (none
  // counted when `first`). Returns false when a tension exceeds the divergence bound.
  bool TrackTensions(const Eigen::MatrixXd& element_tensions, bool first);
  // The statistics at control instant t, and a series sample when t is on the output interval.
  void Record(double t, const Instant& now);
  // Trims the series to the recorded samples and writes the summary metrics and status.
  void Finish();

  double diverged_tension() const { return diverged_tension_; }  // [N]

 private:
  const RobotDescription& robot_;
  const SimulatedDynamics& dynamics_;
  const bool platform_;
  const Trajectory& trajectory_;
  LengthProgram* nominal_;
  const SimulationOptions& options_;
  SimulationResult* result_;
  int stride_ = 1;
  long num_samples_ = 0, sample_ = 0;
  double diverged_tension_ = 0.0;
  Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic> slack_;
  Eigen::VectorXd nominal_now_;
  AxisStats ee_error_, ee_velocity_error_, midpoint_, orientation_error_;
};

}  // namespace cdpm::detail

#include "simulation_recorder.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "cdpm/design/platform_model.h"

namespace cdpm::detail {

void AxisStats::Add(const Eigen::Vector3d& e) {
  max_abs = max_abs.cwiseMax(e.cwiseAbs());
  sum_abs += e.cwiseAbs();
  sum_sq += e.cwiseAbs2();
  min = min.cwiseMin(e);
  max = max.cwiseMax(e);
  ++count;
}
Eigen::Vector3d AxisStats::mean_abs() const {
  return count ? Eigen::Vector3d(sum_abs / count) : Eigen::Vector3d::Zero();
}
Eigen::Vector3d AxisStats::rms() const {
  return count ? Eigen::Vector3d((sum_sq / count).cwiseSqrt()) : Eigen::Vector3d::Zero();
}

namespace {

// Every matrix of the series to `samples` columns (3 or N rows); `keep`: the leading samples kept.
void ResizeSeries(Eigen::Index num_cables, Eigen::Index samples, bool keep, bool platform, SimulationSeries* series) {
  for (Eigen::Matrix3Xd* m : {&series->ee_position, &series->ee_desired, &series->ee_velocity,
                              &series->ee_velocity_desired, &series->cable1_midpoint}) {
    if (keep) m->conservativeResize(3, samples);
    else m->resize(3, samples);
  }
  for (Eigen::Matrix3Xd* m : {&series->ee_rotation_vector, &series->ee_orientation_error}) {
    const Eigen::Index columns = platform ? samples : 0;
    if (keep) m->conservativeResize(3, columns);
    else m->resize(3, columns);
  }
  for (Eigen::MatrixXd* m : {&series->tension_ee_end, &series->tension_min, &series->length_nominal,
                             &series->delta_length, &series->winch_rate, &series->command}) {
    if (keep) m->conservativeResize(num_cables, samples);
    else m->resize(num_cables, samples);
  }
}

}  // namespace

SimulationRecorder::SimulationRecorder(const RobotDescription& robot, const SimulatedDynamics& dynamics,
                                       const Trajectory& trajectory, LengthProgram* nominal,
                                       const SimulationOptions& options, long num_periods, SimulationResult* result)
    : robot_(robot), dynamics_(dynamics), platform_(robot.platform.has_value()), trajectory_(trajectory),
      nominal_(nominal), options_(options), result_(result),
      diverged_tension_(kDivergedTensionFactor * robot.tension_max),
      slack_(robot.num_cables(), robot.elements_per_cable), nominal_now_(robot.num_cables()) {
  const int num_cables = robot.num_cables();
  SimulationSummary& summary = result->summary;
  summary.platform = platform_;
  summary.tension_min_n = Eigen::VectorXd::Constant(num_cables, INFINITY);
  summary.tension_max_n = Eigen::VectorXd::Constant(num_cables, -INFINITY);
  summary.slack_events_per_cable.assign(num_cables, 0);

  stride_ = options.output_interval > 0
                ? std::max(1, static_cast<int>(std::lround(options.output_interval * options.control_rate)))
                : 1;
  num_samples_ = options.record_series ? num_periods / stride_ + 1 : 0;
  if (!options.record_series) return;
  SimulationSeries& series = result->series;
  series.time.reserve(num_samples_);
  ResizeSeries(num_cables, num_samples_, /*keep=*/false, platform_, &series);
}

bool SimulationRecorder::TrackTensions(const Eigen::MatrixXd& te, bool first) {
  if (!(te.maxCoeff() <= diverged_tension_)) return false;
  SimulationSummary& summary = result_->summary;
  for (int i = 0; i < te.rows(); ++i) {
    summary.tension_min_n[i] = std::min(summary.tension_min_n[i], te.row(i).minCoeff());
    summary.tension_max_n[i] = std::max(summary.tension_max_n[i], te.row(i).maxCoeff());
    for (int k = 0; k < te.cols(); ++k) {
      const bool now = te(i, k) <= 0.0;
      if (now && !first && !slack_(i, k)) {
        ++summary.slack_events;
        ++summary.slack_events_per_cable[i];
      }
      slack_(i, k) = now;
    }
  }
  return true;
}

void SimulationRecorder::Record(double t, const Instant& now) {
  SimulationSummary& summary = result_->summary;
  const TrajectoryPoint desired = trajectory_.Evaluate(t);
  const Eigen::Vector3d position = dynamics_.EePosition(now.x), velocity = dynamics_.EeVelocity(now.v);
  const Eigen::Vector3d e = position - desired.position, ev = velocity - desired.velocity;
  const Eigen::Vector3d mid = dynamics_.Cable1Midpoint(now.x);
  ee_error_.Add(e);
  ee_velocity_error_.Add(ev);
  midpoint_.Add(mid);
  // A platform's orientation error: the rotation vector of R_desᵀ R (docs/model.md §9).
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d orientation_error = Eigen::Vector3d::Zero();
  if (platform_) {
    rotation = dynamics_.EeRotation(now.x);
    const Eigen::Matrix3d desired_rotation = trajectory_.EvaluateOrientation(t, robot_.platform->orientation).rotation;
    orientation_error = RotationVector(desired_rotation.transpose() * rotation);
    orientation_error_.Add(orientation_error);
  }
  for (int i = 0; i < now.command.size(); ++i) {
    summary.winch_command_peak = std::max(summary.winch_command_peak, std::abs(now.command[i]));
    summary.winch_offset_peak_m = std::max(summary.winch_offset_peak_m, std::abs(now.offset[i]));
    summary.winch_rate_peak_m_s = std::max(summary.winch_rate_peak_m_s, std::abs(now.rate[i]));
  }
  if (!options_.record_series || (t > 0 && (std::lround(t * options_.control_rate) % stride_) != 0)) return;
  if (sample_ >= num_samples_) return;
  SimulationSeries& series = result_->series;
  series.time.push_back(t);
  series.ee_position.col(sample_) = position;
  series.ee_desired.col(sample_) = desired.position;
  series.ee_velocity.col(sample_) = velocity;
  if (platform_) {
    series.ee_rotation_vector.col(sample_) = RotationVector(rotation);
    series.ee_orientation_error.col(sample_) = orientation_error;
  }
  series.ee_velocity_desired.col(sample_) = desired.velocity;
  series.cable1_midpoint.col(sample_) = mid;
  series.tension_ee_end.col(sample_) = now.tension_ee_end;
  series.tension_min.col(sample_) = now.element_tensions.rowwise().minCoeff();
  nominal_->Lengths(t, &nominal_now_);
  series.length_nominal.col(sample_) = nominal_now_;
  series.delta_length.col(sample_) = now.offset;
  series.winch_rate.col(sample_) = now.rate;
  series.command.col(sample_) = now.command;
  ++sample_;
}

void SimulationRecorder::Finish() {
  SimulationSummary& summary = result_->summary;
  if (options_.record_series) {
    SimulationSeries& series = result_->series;
    ResizeSeries(series.tension_ee_end.rows(), sample_, /*keep=*/true, platform_, &series);
  }
  constexpr double kMm = 1e3;
  summary.ee_error_max_mm = kMm * ee_error_.max_abs;
  summary.ee_error_mean_mm = kMm * ee_error_.mean_abs();
  summary.ee_error_rms_mm = kMm * ee_error_.rms();
  summary.ee_velocity_error_max_mm_s = kMm * ee_velocity_error_.max_abs;
  summary.ee_velocity_error_mean_mm_s = kMm * ee_velocity_error_.mean_abs();
  summary.ee_velocity_error_rms_mm_s = kMm * ee_velocity_error_.rms();
  summary.ee_orientation_error_max_mrad = kMm * orientation_error_.max_abs;
  summary.ee_orientation_error_mean_mrad = kMm * orientation_error_.mean_abs();
  summary.ee_orientation_error_rms_mrad = kMm * orientation_error_.rms();
  summary.cable1_midpoint_max_mm = kMm * midpoint_.max_abs;
  summary.cable1_midpoint_range_mm = kMm * (midpoint_.max - midpoint_.min);
  summary.min_tension_n = summary.tension_min_n.minCoeff();
  for (int i = 0; i < summary.tension_min_n.size(); ++i) {
    if (summary.tension_min_n[i] <= 0.0) summary.slack_cables.push_back(i);
  }
  summary.status = result_->status;
  summary.message = result_->message;
  summary.real_time_factor = summary.wall_time_s > 0 ? result_->time_reached / summary.wall_time_s : 0.0;
}

}  // namespace cdpm::detail

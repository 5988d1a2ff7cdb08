#include "nominal_lengths.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "cdpm/runtime/input_error.h"
#include "cdpm/runtime/schedule_interpolator.h"
#include "json/json_field.h"

namespace cdpm::detail {
namespace {

class ScheduleLengths final : public LengthProgram {
 public:
  explicit ScheduleLengths(const GainSchedule& schedule)
      : schedule_(schedule), workspace_(schedule), evaluation_(schedule) {}
  void Lengths(double t, Eigen::VectorXd* L) override {
    Evaluate(schedule_, t, &workspace_, &evaluation_, kScheduleLengths);
    *L = evaluation_.lengths;
  }

 private:
  const GainSchedule& schedule_;
  ScheduleWorkspace workspace_;
  ScheduleEvaluation evaluation_;
};

class IkLengths final : public LengthProgram {
 public:
  IkLengths(Eigen::MatrixXd values, double step, double duration)
      : values_(std::move(values)), step_(step), duration_(duration) {}
  void Lengths(double t, Eigen::VectorXd* L) override {
    // values_ column j + 1 holds time j·Δ (column 0: −Δ).
    const double s = std::clamp(t, 0.0, duration_) / step_;
    const int last = static_cast<int>(values_.cols()) - 4;  // the interval [(J−1)Δ, JΔ]
    const int j = std::clamp(static_cast<int>(std::floor(s)), 0, last);
    const double u = s - j, u2 = u * u, u3 = u2 * u;
    const double h00 = 2 * u3 - 3 * u2 + 1, h10 = u3 - 2 * u2 + u, h01 = -2 * u3 + 3 * u2,
                 h11 = u3 - u2;
    // Catmull–Rom slopes (per unit u): (p_{j+1} − p_{j−1})/2.
    const auto p0 = values_.col(j + 1), p1 = values_.col(j + 2);
    const auto pm = values_.col(j), p2 = values_.col(j + 3);
    *L = h00 * p0 + h01 * p1 + (0.5 * h10) * (p1 - pm) + (0.5 * h11) * (p2 - p0);
  }

 private:
  Eigen::MatrixXd values_;  // N × (J + 3)
  double step_, duration_;
};

}  // namespace

std::unique_ptr<LengthProgram> MakeScheduleLengths(const GainSchedule& schedule) {
  return std::make_unique<ScheduleLengths>(schedule);
}

std::unique_ptr<LengthProgram> MakeSampledLengths(int num_cables, double duration, double interval,
                                                  const std::function<Eigen::VectorXd(double, bool)>& solve) {
  const int intervals = std::max(1, static_cast<int>(std::ceil(duration / interval - 1e-9)));
  const double step = duration / intervals;
  Eigen::MatrixXd values(num_cables, intervals + 3);
  for (int j = -1; j <= intervals + 1; ++j) {
    const double t = j * step;
    try {
      values.col(j + 1) = solve(t, j == -1);
    } catch (const InputError& e) {
      throw InputError("inverse kinematics along the trajectory at t = " + ShortestDouble(t) +
                       " s: " + e.what());
    }
  }
  return std::make_unique<IkLengths>(std::move(values), step, duration);
}

std::unique_ptr<LengthProgram> MakeIkLengths(const FeModel& model, const Trajectory& trajectory,
                                             IkMethod method, double duration, double interval) {
  Equilibrium previous;
  return MakeSampledLengths(model.num_cables(), duration, interval, [&](double t, bool first) {
    const TrajectoryPoint point = trajectory.Evaluate(t);
    previous = SolveInverseKinematics(model, point.position, point.acceleration, method,
                                      first ? nullptr : &previous);
    return previous.L;
  });
}

}  // namespace cdpm::detail

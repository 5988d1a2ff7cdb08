#pragma once
// The disturbances of a run (disturbance.h) as the FE dynamics use them: the external EE force
// F_d(t) (impulses, gusts, the payloads' weight change) and the EE mass change dm(t)
// (docs/model.md §11). Everything is precomputed at construction (the gust series on its fixed
// grid); Force and MassChange do not allocate.
#include <Eigen/Core>
#include <vector>

#include "cdpm/design/disturbance.h"

namespace cdpm::detail {

class EeDisturbance final {
 public:
  // gravity: g [m/s²] along −z; duration: the span the gust series covers [s] (beyond it the
  // last value is held). Throws InputError when a payload makes the EE mass non-positive.
  EeDisturbance(const std::vector<Disturbance>& disturbances, double ee_mass, double gravity,
                double duration);

  // F_d(t) [N], world frame.
  Eigen::Vector3d Force(double t) const;
  // The summed dm of the payload steps in effect at t (t >= t₀) [kg].
  double MassChange(double t) const;
  // The earliest t₀ (0 for a gust) [s].
  double first_start() const { return first_start_; }
  bool empty() const { return disturbances_.empty(); }

  // The gust's force on its grid (3 × samples, column k at t = k·kGustGridStep), for tests.
  const Eigen::Matrix3Xd& gust_series() const { return gust_; }

 private:
  std::vector<Disturbance> disturbances_;
  double gravity_;
  double first_start_ = 0.0;
  Eigen::Matrix3Xd gust_;  // summed over the gusts
};

}  // namespace cdpm::detail

#include "ee_disturbance.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "cdpm/runtime/input_error.h"
#include "json/json_field.h"

namespace cdpm::detail {
namespace {

// Standard normals by Box–Muller from the 64-bit Mersenne twister, whose sequence the C++
// standard fixes (std::normal_distribution's is implementation-defined).
class NormalSource {
 public:
  explicit NormalSource(std::uint64_t seed) : engine_(seed) {}
  double Next() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    // u1 in (0, 1], u2 in [0, 1) from 53 random bits each.
    const double u1 = (static_cast<double>(engine_() >> 11) + 1.0) * 0x1.0p-53;
    const double u2 = static_cast<double>(engine_() >> 11) * 0x1.0p-53;
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2.0 * M_PI * u2);
    has_spare_ = true;
    return r * std::cos(2.0 * M_PI * u2);
  }

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace

EeDisturbance::EeDisturbance(const std::vector<Disturbance>& disturbances, double ee_mass,
                             double gravity, double duration)
    : disturbances_(disturbances), gravity_(gravity) {
  double total_mass_change = 0.0;
  first_start_ = INFINITY;
  bool has_gust = false;
  for (const Disturbance& d : disturbances_) {
    const double start = d.kind == DisturbanceKind::kGust ? 0.0 : d.start;
    first_start_ = std::min(first_start_, start);
    if (d.kind == DisturbanceKind::kPayload) total_mass_change += std::min(d.mass_change, 0.0);
    has_gust = has_gust || d.kind == DisturbanceKind::kGust;
  }
  if (disturbances_.empty()) first_start_ = 0.0;
  if (!(ee_mass + total_mass_change > 0.0)) {
    throw InputError("disturbance payload: the EE mass " + ShortestDouble(ee_mass) + " kg would become " +
                     ShortestDouble(ee_mass + total_mass_change) + " kg: must stay > 0");
  }
  if (!has_gust) return;
  const long samples = static_cast<long>(std::ceil(duration / kGustGridStep)) + 2;
  gust_.setZero(3, samples);
  for (const Disturbance& d : disturbances_) {
    if (d.kind != DisturbanceKind::kGust) continue;
    // Ornstein–Uhlenbeck y' = −ω_c y + noise, exact over one grid step: y_{k+1} = a y_k +
    // sqrt(1 − a²) σ w_k, a = exp(−ω_c Δ), stationary from y_0 ~ N(0, σ²): Var y_k = σ² for all k.
    const double a = std::exp(-2.0 * M_PI * d.corner_hz * kGustGridStep);
    const double b = std::sqrt(1.0 - a * a) * d.rms;
    NormalSource normal(d.seed);
    Eigen::Vector3d y;
    for (int axis = 0; axis < 3; ++axis) y[axis] = d.rms * normal.Next();
    for (long k = 0; k < samples; ++k) {
      gust_.col(k) += y;
      for (int axis = 0; axis < 3; ++axis) y[axis] = a * y[axis] + b * normal.Next();
    }
  }
}

Eigen::Vector3d EeDisturbance::Force(double t) const {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
  for (const Disturbance& d : disturbances_) {
    switch (d.kind) {
      case DisturbanceKind::kImpulse: {
        const double u = (t - d.start) / d.pulse_duration;
        if (u > 0.0 && u < 1.0) {
          force[d.axis] += M_PI * d.impulse / (2.0 * d.pulse_duration) * std::sin(M_PI * u);
        }
        break;
      }
      case DisturbanceKind::kPayload:
        if (t >= d.start) force.z() -= d.mass_change * gravity_;
        break;
      case DisturbanceKind::kGust:
        break;  // summed in gust_
    }
  }
  if (gust_.cols() > 0 && t > 0.0) {
    const double position = t / kGustGridStep;
    const long last = gust_.cols() - 1;
    const long k = std::min(static_cast<long>(position), last - 1);
    const double w = std::min(position - k, 1.0);
    force += (1.0 - w) * gust_.col(k) + w * gust_.col(k + 1);
  } else if (gust_.cols() > 0) {
    force += gust_.col(0);
  }
  return force;
}

double EeDisturbance::MassChange(double t) const {
  double dm = 0.0;
  for (const Disturbance& d : disturbances_) {
    if (d.kind == DisturbanceKind::kPayload && t >= d.start) dm += d.mass_change;
  }
  return dm;
}

}  // namespace cdpm::detail

#pragma once
// Disturbances on the end effector for the simulation (docs/model.md §11,
// docs/simulate-command.md "Disturbances"): a half-sine force impulse, a payload step and a gust.
// They enter the FE dynamics as an external force on the EE's three dofs (and, for the payload, a
// change of the EE's mass); the schedule and the controller do not know about them.
#include <cstdint>
#include <string>

namespace cdpm {

enum class DisturbanceKind { kImpulse, kPayload, kGust };

struct Disturbance {
  DisturbanceKind kind = DisturbanceKind::kImpulse;
  double start = 0.0;  // t₀ [s] (impulse, payload; a gust acts from t = 0)
  // impulse: F(t) = (π J / (2 d)) sin(π (t − t₀)/d) along `axis` on t ∈ [t₀, t₀ + d], ∫F dt = J.
  double impulse = 0.0;      // J [N·s]
  int axis = 0;              // 0, 1, 2: x, y, z (world frame)
  double pulse_duration = 0.01;  // d [s]
  // payload: the EE mass and its weight change by dm from t₀ on (m → m + dm, force −dm g ẑ).
  double mass_change = 0.0;  // dm [kg]
  // gust: on each of x, y and z independently, white noise through a first-order low-pass of
  // corner fc, stationary with RMS `rms` per axis: the exact discretisation of that
  // Ornstein–Uhlenbeck process on its own grid of kGustGridStep (independent of the integrator's
  // step), linearly interpolated in between; standard normals by Box–Muller from mt19937_64(seed).
  double rms = 0.0;        // [N] per axis
  double corner_hz = 0.0;  // fc [Hz]
  std::uint64_t seed = 0;
  std::string spec;  // the text it was parsed from (for the summary), e.g. "impulse:2,x,1"
};

// The gust's time grid [s].
constexpr double kGustGridStep = 1e-3;

// Ranges of the fields of a disturbance spec; ParseDisturbance refuses values outside.
struct DisturbanceLimits {
  double max_impulse = 1e4;        // |J| [N·s]
  double min_pulse_duration = 1e-4, max_pulse_duration = 10.0;  // d [s]
  double max_start = 3600.0;       // t₀ [s], >= 0
  double max_mass_change = 1e4;    // |dm| [kg] (and m + dm > 0, checked by the simulation)
  double max_rms = 1e4;            // [N]
  double min_corner_hz = 0.01, max_corner_hz = 50.0;  // fc [Hz] (the grid resolves 20 points/period)
  double max_seed = 4294967295.0;  // seeds are integers in [0, 2³² − 1]
  int max_disturbances = 16;       // per run
};
inline constexpr DisturbanceLimits kDisturbanceLimits{};

// Parses "impulse:J,axis,t0[,duration]", "payload:dm,t0" or "gust:rms,fc,seed" (axis x|y|z,
// duration default 10 ms). Throws InputError "<field> <value>: <rule>" naming the field, e.g.
// "axis 'w': must be x, y or z" or "J 1e9: expected a number in [-10000, 10000] N*s".
Disturbance ParseDisturbance(const std::string& spec);

}  // namespace cdpm

#pragma once
// The law of docs/model.md §5 on the interpolated gains, shared by the time-scheduled and the
// position-scheduled controllers: u = −K_T ΔT (− diag(K_L) ΔL), each entry saturated, and the
// extended sensor sets' law with − K_A ΔT_a − K_V Δv.
// Allocation-free, noexcept.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>

namespace cdpm::detail {

struct LawInputs {
  const double* k_t;        // N × N, column-major
  const double* k_l;        // N
  const double* reference;  // T_ref(s), N
  const double* measured;   // N
  const double* offsets;    // N, or nullptr for the length actuator
  double command_min, command_max;
};

// Entry i of the command from its feedback sum (sum_j K_T(i, j) ΔT_j and any further terms):
// u = −sum (− K_L(i) ΔL_i), cut to [command_min, command_max] into *command; 1 when cut.
inline int SaturatedEntry(const LawInputs& in, int i, double sum, double* command) {
  double u = -sum;
  if (in.offsets) u -= in.k_l[i] * in.offsets[i];
  const double limited = std::clamp(u, in.command_min, in.command_max);
  *command = limited;
  return limited != u;
}

// u = −K_T ΔT (− diag(K_L) ΔL), saturated, into command; returns the entries cut. Plain loops
// (N is small: Eigen's general product costs more than the sum).
inline int ApplyLaw(const LawInputs& in, int n, double* delta, double* command) {
  for (int j = 0; j < n; ++j) delta[j] = in.measured[j] - in.reference[j];
  int saturated = 0;
  for (int i = 0; i < n; ++i) {
    double sum = 0.0;
    for (int j = 0; j < n; ++j) sum += in.k_t[j * n + i] * delta[j];
    saturated += SaturatedEntry(in, i, sum, command + i);
  }
  return saturated;
}

// The same law for N = kN fixed at compile time: Eigen's fixed-size packets, the sum over K_T's
// columns vectorised across the rows. Per entry the same operations in the same order as
// ApplyLaw (sum from 0.0 over j = 0, 1, ..., then −sum − K_L(i) ΔL_i), so the same bits.
template <int kN>
inline int ApplyFixedSizeLaw(const LawInputs& in, double* delta, double* command) {
  using Vector = Eigen::Array<double, kN, 1>;
  using Map = Eigen::Map<const Vector>;
  Eigen::Map<Vector> delta_map(delta);
  delta_map = Map(in.measured) - Map(in.reference);
  Vector sum = Vector::Zero();
  for (int j = 0; j < kN; ++j) sum += Map(in.k_t + j * kN) * delta[j];
  Vector u = -sum;
  if (in.offsets) u -= Map(in.k_l) * Map(in.offsets);
  int saturated = 0;
  for (int i = 0; i < kN; ++i) {
    const double limited = std::clamp(u[i], in.command_min, in.command_max);
    saturated += limited != u[i];
    command[i] = limited;
  }
  return saturated;
}

// The law for any N, into command (N); returns the entries cut. The common cable counts take
// the fixed-size law (the same bits as the runtime-N one).
inline int ApplySaturatedLaw(const LawInputs& in, int n, double* delta, double* command) {
  switch (n) {
    case 3: return ApplyFixedSizeLaw<3>(in, delta, command);
    case 4: return ApplyFixedSizeLaw<4>(in, delta, command);
    case 6: return ApplyFixedSizeLaw<6>(in, delta, command);
    case 8: return ApplyFixedSizeLaw<8>(in, delta, command);
    default: return ApplyLaw(in, n, delta, command);
  }
}

// The extended sensor sets' law (runtime N; both controllers):
// u = −K_T ΔT − K_A ΔT_a − K_V Δv (− diag(K_L) ΔL), saturated; anchor (K_A, T_a,ref, measured) and velocity (K_V, v_ref, measured) may be null.
struct ExtraInputs {
  const double* k_a;               // N × N, column-major, or nullptr
  const double* anchor_reference;  // N
  const double* anchor_measured;   // N
  const double* k_v;               // N × velocity_size, column-major, or nullptr
  const double* velocity_reference;  // velocity_size
  const double* velocity_measured;   // velocity_size
  int velocity_size = 3;             // 3: a point mass's velocity; 6: a platform's twist [v; ω]
};

inline int ApplyExtendedLaw(const LawInputs& in, const ExtraInputs& extra, int n, double* delta,
                            double* delta_anchor, double* command) {
  for (int j = 0; j < n; ++j) delta[j] = in.measured[j] - in.reference[j];
  if (extra.k_a) {
    for (int j = 0; j < n; ++j) delta_anchor[j] = extra.anchor_measured[j] - extra.anchor_reference[j];
  }
  double delta_v[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  const int velocity_size = extra.velocity_size == 6 ? 6 : 3;
  if (extra.k_v) {
    for (int a = 0; a < velocity_size; ++a) {
      delta_v[a] = extra.velocity_measured[a] - extra.velocity_reference[a];
    }
  }
  int saturated = 0;
  for (int i = 0; i < n; ++i) {
    double sum = 0.0;
    for (int j = 0; j < n; ++j) sum += in.k_t[j * n + i] * delta[j];
    if (extra.k_a) {
      for (int j = 0; j < n; ++j) sum += extra.k_a[j * n + i] * delta_anchor[j];
    }
    if (extra.k_v) {
      for (int a = 0; a < velocity_size; ++a) sum += extra.k_v[a * n + i] * delta_v[a];
    }
    saturated += SaturatedEntry(in, i, sum, command + i);
  }
  return saturated;
}

// Every entry finite (an empty vector is).
inline bool AllFinite(const Eigen::Ref<const Eigen::VectorXd>& v) {
  bool finite = true;
  for (Eigen::Index i = 0; i < v.size(); ++i) finite &= std::isfinite(v[i]);
  return finite;
}

}  // namespace cdpm::detail

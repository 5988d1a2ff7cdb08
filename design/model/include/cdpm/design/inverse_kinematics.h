#pragma once
// Inverse kinematics (shared/docs/model.md §3): unstressed lengths for a desired EE position.
#include <Eigen/Core>

#include "cdpm/design/fe_model.h"
#include "cdpm/design/static_equilibrium.h"

namespace cdpm {

enum class IkMethod {
  kMassless,  // the seed's: straight massless elastic cables, L_i = |A_i − p|/(1 + T_i/EA);
              // with cable mass the FE equilibrium under these lengths is NOT at p
  kSag,       // sag-compensated: the FE equilibrium is at p (to 1e-9 m)
};

// p: desired EE position [m]; acceleration: EE acceleration [m/s²], entering as the d'Alembert
// force −m·a on the EE (m = the EE mass). Tensions: min Σ T_i² with T_min <= T_i <= T_max
// (tension_distribution.h) on W·T = m·(a − g⃗); W = straight-chord directions (massless) or the
// directions of the cables' last elements at the EE (sag; solved as a fixed point: T is the
// minimum-norm distribution for the directions it produces, applied to the EE-end tensions, with
// the EE node's share of the cable weight included in the load; a cable whose weight does not allow
// an EE-end tension as low as asked gets its lower bound raised to 1.0001 × its least one at p;
// continuation in the cable weight when the direct iteration fails; docs/modes-command.md).
// Returns the FE equilibrium under the lengths found, with ee_force = −m·a. Throws InputError
// naming p and the cable for an unreachable point (no tensions within limits, or a cable that
// cannot reach p with the required EE-end tension).
Equilibrium SolveInverseKinematics(const FeModel& model, const Eigen::Vector3d& p,
                                   const Eigen::Vector3d& acceleration, IkMethod method,
                                   const Equilibrium* warm_start = nullptr);

const char* IkMethodName(IkMethod method);  // "massless" | "sag"
// The inverse of IkMethodName; false (and *out untouched) for any other name.
bool IkMethodFromName(const std::string& name, IkMethod* out);

}  // namespace cdpm

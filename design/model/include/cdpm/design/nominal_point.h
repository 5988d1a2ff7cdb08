#pragma once
// The nominal configuration at one point of a path and its linearisation (docs/model.md §3–4):
// the one function that synthesis, validation and the seed's controller use to go from a desired
// EE position and acceleration to (Equilibrium, LinearModel) with the tension limits checked and
// the structural damping assumed by the design.
#include <Eigen/Core>
#include <string>

#include "cdpm/design/fe_model.h"
#include "cdpm/design/inverse_kinematics.h"
#include "cdpm/design/linear_model.h"
#include "cdpm/design/static_equilibrium.h"

namespace cdpm {

// Rayleigh structural damping C_d = α M + β K (docs/model.md §1).
struct StructuralDamping {
  double alpha = 0.0;  // [1/s], >= 0
  double beta = 0.0;   // [s], >= 0
};

// The robot's own Rayleigh coefficients.
StructuralDamping RobotDamping(const RobotDescription& robot);

// Sets linear->damping = α M + β K from linear->mass and linear->stiffness: the one place where
// the damping matrix is formed.
void ApplyStructuralDamping(const StructuralDamping& damping, LinearModel* linear);

// Throws InputError("<label>: cable i needs an EE-end tension of ... N, outside the limits
// [T_min, T_max] N") when an EE-end or anchor-end tension of `equilibrium` is outside the robot's
// limits.
void CheckTensionLimits(const FeModel& model, const Equilibrium& equilibrium, const std::string& label);

struct NominalPoint {
  Equilibrium equilibrium;  // the IK's FE equilibrium, ee_force = −m·acceleration
  LinearModel linear;       // Linearize at it, damping = `damping`
  // The tension criterion's active set there (IkCertificate::active: −1 at the lower bound, +1 at
  // T_max, 0 free), + 3 where the lower bound was raised (raised_lower_bounds). Where it changes
  // along a path, the nominal lengths have a kink.
  Eigen::VectorXi tension_bounds;
};

// The same key from an IK certificate.
Eigen::VectorXi TensionBoundsKey(const IkCertificate& certificate);

// IK at `position` [m] with the d'Alembert force of `acceleration` [m/s²], the tension-limit check,
// Linearize, and the assumed structural damping. Throws InputError whose message starts with
// `label` (e.g. "trajectory at t = 2.5 s (sample 10)") for an unreachable point or a tension
// outside the limits. `warm_start` (optional) is a neighbouring point's equilibrium.
NominalPoint ComputeNominalPoint(const FeModel& model, const Eigen::Vector3d& position,
                                 const Eigen::Vector3d& acceleration, IkMethod ik,
                                 const StructuralDamping& damping, const std::string& label,
                                 const Equilibrium* warm_start = nullptr);

}  // namespace cdpm

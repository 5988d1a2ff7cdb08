#pragma once
// The nominal configuration at one point of a path and its linearisation (docs/model.md §3–4):
// the one function that synthesis, validation and the seed's controller use to go from a desired
// EE position and acceleration to (Equilibrium, LinearModel) with the tension limits checked and
// the structural damping assumed by the design.
#include <Eigen/Core>
#include <optional>
#include <string>

#include "cdpm/design/fe_model.h"
#include "cdpm/design/inverse_kinematics.h"
#include "cdpm/design/linear_model.h"
#include "cdpm/design/platform_statics.h"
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
// The same for any robot's EE-end and anchor-end tensions (N each).
void CheckTensionLimits(const RobotDescription& robot, const Eigen::VectorXd& tension_ee_end,
                        const Eigen::VectorXd& tension_anchor_end, const std::string& label);

struct NominalPoint {
  // The IK's FE equilibrium, ee_force = −m·acceleration. For a rigid platform (nominal_model.h):
  // L, the tensions, ee_force, iterations and residual of `platform`, and x = [interior nodes; p].
  Equilibrium equilibrium;
  LinearModel linear;       // Linearize (LinearizePlatform) at it, damping = `damping`
  std::optional<PlatformEquilibrium> platform;  // a rigid platform's equilibrium (its pose)

  Eigen::Vector3d ee_position() const { return equilibrium.ee_position(); }  // [m]
  // The platform's orientation, the rotation vector of R [rad]; zero for a point mass.
  Eigen::Vector3d ee_rotation_vector() const {
    return platform ? RotationVector(platform->state.rotation) : Eigen::Vector3d::Zero();
  }
  // The tension criterion's active set there (IkCertificate::active: −1 at the lower bound, +1 at
  // T_max, 0 free), + 3 where the lower bound was raised (raised_lower_bounds). Where it changes
  // along a path, the nominal lengths have a kink. Empty for a rigid platform.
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

#include "cdpm/design/nominal_model.h"

#include <utility>

#include "cdpm/design/linearization.h"
#include "cdpm/design/platform_linearization.h"
#include "cdpm/design/platform_sag_ik.h"
#include "cdpm/runtime/input_error.h"

namespace cdpm {
namespace {

PlatformMotion MotionOf(const NominalTarget& target) {
  return PlatformMotion{target.acceleration, target.angular_velocity, target.angular_acceleration};
}

// The NominalPoint of a platform equilibrium: the shared fields in `equilibrium` (nominal_point.h).
NominalPoint PlatformPoint(const PlatformModel& model, PlatformEquilibrium platform,
                           const StructuralDamping& damping) {
  NominalPoint point;
  Equilibrium& eq = point.equilibrium;
  eq.L = platform.L;
  eq.tension_ee_end = platform.tension_ee_end;
  eq.tension_anchor_end = platform.tension_anchor_end;
  eq.ee_force = platform.external.force;
  eq.iterations = platform.iterations;
  eq.residual = platform.residual;
  eq.x.resize(platform.state.nodes.size() + 3);
  eq.x << platform.state.nodes, platform.state.position;
  point.linear = LinearizePlatform(model, platform);
  ApplyStructuralDamping(damping, &point.linear);
  point.platform = std::move(platform);
  return point;
}

}  // namespace

NominalModel::NominalModel(const RobotDescription& robot) {
  if (robot.platform) {
    platform_.emplace(robot);
  } else {
    fe_.emplace(robot);
  }
}

NominalPoint NominalModel::Compute(const NominalTarget& target, IkMethod ik, const StructuralDamping& damping,
                                   const std::string& label, const NominalPoint* warm_start) const {
  if (!is_platform()) {
    return ComputeNominalPoint(*fe_, target.position, target.acceleration, ik, damping, label,
                               warm_start ? &warm_start->equilibrium : nullptr);
  }
  const PlatformEquilibrium* warm = warm_start && warm_start->platform ? &*warm_start->platform : nullptr;
  PlatformIkResult result;
  try {
    result = ik == IkMethod::kSag
                 ? SolvePlatformSagIk(*platform_, target.position, target.rotation, MotionOf(target), warm)
                 : SolvePlatformMasslessIk(*platform_, target.position, target.rotation, MotionOf(target));
  } catch (const InputError& e) {
    throw InputError(label + ": " + e.what());
  }
  const PlatformEquilibrium& eq = result.equilibrium;
  CheckTensionLimits(robot(), eq.tension_ee_end, eq.tension_anchor_end, label);
  return PlatformPoint(*platform_, std::move(result.equilibrium), damping);
}

NominalPoint NominalModel::AtLengths(const Eigen::VectorXd& L, const NominalTarget& target,
                                     const StructuralDamping& damping, const NominalPoint* warm_start) const {
  if (!is_platform()) {
    EquilibriumOptions options;
    options.ee_force = -robot().ee_mass * target.acceleration;
    NominalPoint point;
    point.equilibrium = SolveEquilibrium(*fe_, L, options, warm_start ? &warm_start->equilibrium.x : nullptr);
    point.linear = Linearize(*fe_, point.equilibrium);
    ApplyStructuralDamping(damping, &point.linear);
    return point;
  }
  PlatformEquilibriumOptions options;
  options.external = PlatformInertialWrench(*platform_, target.rotation, MotionOf(target));
  const PlatformState initial = platform_->StraightState(target.position, target.rotation);
  return PlatformPoint(*platform_, SolvePlatformEquilibrium(*platform_, L, initial, options), damping);
}

}  // namespace cdpm

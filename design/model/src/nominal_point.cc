#include "cdpm/design/nominal_point.h"

#include <utility>

#include "cdpm/design/linearization.h"
#include "cdpm/design/number_format.h"
#include "cdpm/design/tension_distribution.h"
#include "cdpm/runtime/input_error.h"

namespace cdpm {

StructuralDamping RobotDamping(const RobotDescription& robot) {
  return StructuralDamping{robot.rayleigh_alpha, robot.rayleigh_beta};
}

void ApplyStructuralDamping(const StructuralDamping& damping, LinearModel* linear) {
  linear->damping = damping.alpha * linear->mass + damping.beta * linear->stiffness;
}

void CheckTensionLimits(const FeModel& model, const Equilibrium& eq, const std::string& label) {
  CheckTensionLimits(model.robot(), eq.tension_ee_end, eq.tension_anchor_end, label);
}

void CheckTensionLimits(const RobotDescription& robot, const Eigen::VectorXd& tension_ee_end,
                        const Eigen::VectorXd& tension_anchor_end, const std::string& label) {
  for (int i = 0; i < robot.num_cables(); ++i) {
    for (const auto& [tension, end] : {std::pair{tension_ee_end[i], "EE"},
                                       std::pair{tension_anchor_end[i], "anchor"}}) {
      if (!TensionWithinLimits(tension, robot.tension_min, robot.tension_max)) {
        throw InputError(label + ": cable " + std::to_string(i) + " needs an " + end +
                         "-end tension of " + FormatShortest(tension) + " N, outside the limits [" +
                         FormatShortest(robot.tension_min) + ", " +
                         FormatShortest(robot.tension_max) + "] N");
      }
    }
  }
}

Eigen::VectorXi TensionBoundsKey(const IkCertificate& certificate) {
  Eigen::VectorXi key = certificate.active;
  for (int i : certificate.raised_lower_bounds) key[i] += 3;
  return key;
}

NominalPoint ComputeNominalPoint(const FeModel& model, const Eigen::Vector3d& position,
                                 const Eigen::Vector3d& acceleration, IkMethod ik,
                                 const StructuralDamping& damping, const std::string& label,
                                 const Equilibrium* warm_start) {
  NominalPoint nominal;
  try {
    IkResult result = SolveInverseKinematicsCertified(model, position, acceleration, ik, warm_start);
    nominal.equilibrium = std::move(result.equilibrium);
    nominal.tension_bounds = TensionBoundsKey(result.certificate);
  } catch (const InputError& e) {
    throw InputError(label + ": " + e.what());
  }
  CheckTensionLimits(model, nominal.equilibrium, label);
  nominal.linear = Linearize(model, nominal.equilibrium);
  ApplyStructuralDamping(damping, &nominal.linear);
  return nominal;
}

}  // namespace cdpm

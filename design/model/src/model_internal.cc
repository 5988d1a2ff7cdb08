#include "model_internal.h"

#include "cdpm/design/number_format.h"

#include "cdpm/runtime/demand.h"
#include "cdpm/runtime/input_error.h"

namespace cdpm::detail {

CableSpec CableSpecOf(const FeModel& model, int cable) {
  return CableSpec{model.axial_stiffness(cable), model.mass_per_length(cable),
                   model.elements_per_cable(), model.gravity()};
}

Eigen::VectorXd StateFromChains(const FeModel& model, const std::vector<CableChain>& chains) {
  CDPM_DEMAND(static_cast<int>(chains.size()) == model.num_cables());
  const int n = model.elements_per_cable();
  Eigen::VectorXd x(model.num_dofs());
  for (int i = 0; i < model.num_cables(); ++i) {
    for (int k = 1; k < n; ++k) x.segment<3>(model.NodeDof(i, k)) = chains[i].nodes.col(k);
  }
  x.tail<3>() = chains.front().nodes.col(n);
  return x;
}

double EeNodeWeight(const FeModel& model, const Eigen::VectorXd& L) {
  double mass = model.robot().ee_mass;
  for (int i = 0; i < model.num_cables(); ++i) {
    mass += 0.5 * model.mass_per_length(i) * model.ElementLength(L, i);
  }
  return mass * model.gravity();
}

void Unreachable(const Eigen::Vector3d& p, const std::string& why) {
  throw InputError("inverse kinematics: p = " + FormatVector(p) + " m is unreachable: " + why);
}

std::string CableName(int i) { return "cable " + std::to_string(i); }

std::string FormatNumber(double v) { return FormatSignificant(v, 6); }

std::string FormatVector(const Eigen::Vector3d& v) { return FormatVector3(v, 6); }

}  // namespace cdpm::detail

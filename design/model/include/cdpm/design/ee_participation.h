#pragma once
// EE participation of a mode (docs/model.md §6):
//   π = Σ_{EE dofs} m_j |v_j|² / Σ_{all dofs} m_j |v_j|²
// over the displacement part v (ndof entries) of a real or complex mode shape.
#include <Eigen/Core>

#include "cdpm/design/linear_model.h"

namespace cdpm {

template <typename Derived>
double EeParticipation(const LinearModel& model, const Eigen::MatrixBase<Derived>& displacement) {
  const Eigen::VectorXd energy =
      model.participation_weight.cwiseProduct(displacement.cwiseAbs2().template cast<double>());
  const double total = energy.sum();
  return total > 0.0 ? energy.template segment<3>(model.ee_dof).sum() / total : 0.0;
}

}  // namespace cdpm

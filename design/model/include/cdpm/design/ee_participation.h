#pragma once
// EE participation of a mode (docs/model.md §6):
//   π = Σ_{EE dofs} m_j |v_j|² / Σ_{all dofs} m_j |v_j|²
// over the displacement part v (ndof entries) of a real or complex mode shape. For a rigid
// platform (model.ee_num_dofs = 6, model.md §9) the platform's term is its kinetic energy
// v_pᴴ ee_weight v_p (the end masses included), over the same total.
#include <Eigen/Core>
#include <complex>

#include "cdpm/design/linear_model.h"

namespace cdpm {

template <typename Derived>
double EeParticipation(const LinearModel& model, const Eigen::MatrixBase<Derived>& displacement) {
  const Eigen::VectorXd energy =
      model.participation_weight.cwiseProduct(displacement.cwiseAbs2().template cast<double>());
  if (model.ee_num_dofs == 3) {
    const double total = energy.sum();
    return total > 0.0 ? energy.template segment<3>(model.ee_dof).sum() / total : 0.0;
  }
  const auto v = displacement.template segment<6>(model.ee_dof);
  const double platform =
      std::real((v.adjoint() * model.ee_weight.template cast<typename Derived::Scalar>() * v)(0, 0));
  const double total = energy.sum() + platform;
  return total > 0.0 ? platform / total : 0.0;
}

// The rigid platform's rotational share (0 for a point mass): Δθᴴ (R I_G Rᵀ) Δθ over the same
// total kinetic energy as EeParticipation.
template <typename Derived>
double EeRotationalParticipation(const LinearModel& model, const Eigen::MatrixBase<Derived>& displacement) {
  if (model.ee_num_dofs != 6) return 0.0;
  using Scalar = typename Derived::Scalar;
  const auto v = displacement.template segment<6>(model.ee_dof);
  const auto w = displacement.template segment<3>(model.ee_dof + 3);
  const double platform = std::real((v.adjoint() * model.ee_weight.template cast<Scalar>() * v)(0, 0));
  const double rotation =
      std::real((w.adjoint() * model.ee_rotational_weight.template cast<Scalar>() * w)(0, 0));
  const double total =
      model.participation_weight.cwiseProduct(displacement.cwiseAbs2().template cast<double>()).sum() +
      platform;
  return total > 0.0 ? rotation / total : 0.0;
}

}  // namespace cdpm

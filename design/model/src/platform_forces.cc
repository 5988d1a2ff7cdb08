#include "cdpm/design/platform_forces.h"

#include "cdpm/design/cable_element.h"
#include "cdpm/runtime/demand.h"

namespace cdpm {
namespace {

// ∂a_i/∂[Δp; Δθ] = [I₃, −[r_i]×] (docs/model.md §9), 3 × 6.
Eigen::Matrix<double, 3, 6> AttachmentJacobian(const Eigen::Vector3d& lever) {
  Eigen::Matrix<double, 3, 6> J;
  J << Eigen::Matrix3d::Identity(), -CrossMatrix(lever);
  return J;
}

Eigen::VectorXd ElementTensions(const PlatformModel& model, const PlatformState& q,
                                const Eigen::VectorXd& L, int element) {
  model.CheckLengths(L);
  Eigen::VectorXd t(model.num_cables());
  for (int i = 0; i < model.num_cables(); ++i) {
    t[i] = EvaluateCableElementForce(model.NodePosition(q, i, element - 1),
                                     model.NodePosition(q, i, element), model.ElementLength(L, i),
                                     model.axial_stiffness(i))
               .tension;
  }
  return t;
}

}  // namespace

void ComputePlatformForces(const PlatformModel& model, const PlatformState& q,
                           const Eigen::VectorXd& L, Eigen::VectorXd* force,
                           Eigen::MatrixXd* stiffness, const PlatformWrench& external) {
  model.CheckLengths(L);
  CDPM_DEMAND(q.nodes.size() == model.num_node_dofs());
  const int N = model.num_cables(), n = model.elements_per_cable(), ndof = model.num_dofs();
  const int P = model.platform_dof(), T = P + 3;  // Δp and Δθ
  const double g = model.gravity();
  Eigen::VectorXd F = Eigen::VectorXd::Zero(ndof);
  Eigen::MatrixXd* K = stiffness;
  if (K) K->setZero(ndof, ndof);

  F.segment<3>(P) += external.force;
  F.segment<3>(T) += external.moment;
  F[P + 2] -= model.platform_mass() * g;  // the platform's weight acts at G
  for (int i = 0; i < N; ++i) {
    const double l = model.ElementLength(L, i), ea = model.axial_stiffness(i);
    const double rho = model.mass_per_length(i);
    const Eigen::Vector3d r = model.Lever(q, i);
    const Eigen::Matrix<double, 3, 6> J = AttachmentJacobian(r);
    // Interior nodes weigh ρ l g (half of each neighbouring element); the end node's share ρ l/2
    // sits at the attachment (model.md §9): force, moment r × w, lever arm −[w]×[r]×.
    for (int k = 1; k < n; ++k) F[model.NodeDof(i, k) + 2] -= rho * l * g;
    const Eigen::Vector3d end_weight(0.0, 0.0, -0.5 * rho * l * g);
    F.segment<3>(P) += end_weight;
    F.segment<3>(T) += r.cross(end_weight);
    if (K) K->block<3, 3>(T, T) -= CrossMatrix(end_weight) * CrossMatrix(r);

    for (int k = 1; k <= n; ++k) {
      const int a = model.NodeDof(i, k - 1);
      const CableElementState s =
          EvaluateCableElement(model.NodePosition(q, i, k - 1), model.NodePosition(q, i, k), l, ea);
      const Eigen::Vector3d f = s.tension * s.direction;  // +f on node a, −f on node b
      if (a >= 0) F.segment<3>(a) += f;
      if (k < n) {
        const int b = model.NodeDof(i, k);
        F.segment<3>(b) -= f;
        if (K && !s.slack) {
          K->block<3, 3>(b, b) += s.stiffness;
          if (a >= 0) {
            K->block<3, 3>(a, a) += s.stiffness;
            K->block<3, 3>(a, b) -= s.stiffness;
            K->block<3, 3>(b, a) -= s.stiffness;
          }
        }
        continue;
      }
      // The attachment: generalised force Jᵀ(−f) = [−f; r × (−f)].
      F.segment<3>(P) -= f;
      F.segment<3>(T) -= r.cross(f);
      if (K) {
        if (!s.slack) {
          const Eigen::Matrix<double, 3, 6> KJ = s.stiffness * J;
          K->block<6, 6>(P, P) += J.transpose() * KJ;
          if (a >= 0) {
            K->block<3, 3>(a, a) += s.stiffness;
            K->block<3, 6>(a, P) -= KJ;
            K->block<6, 3>(P, a) -= KJ.transpose();
          }
        }
        K->block<3, 3>(T, T) -= CrossMatrix(-f) * CrossMatrix(r);  // the rotating lever arm
      }
    }
  }
  if (force) *force = std::move(F);
}

Eigen::VectorXd EndNodeMasses(const PlatformModel& model, const Eigen::VectorXd& L) {
  model.CheckLengths(L);
  Eigen::VectorXd mu(model.num_cables());
  for (int i = 0; i < model.num_cables(); ++i) {
    mu[i] = 0.5 * model.mass_per_length(i) * model.ElementLength(L, i);
  }
  return mu;
}

Eigen::Matrix<double, 6, 6> PlatformLumpedMass(const PlatformModel& model, const PlatformState& q,
                                               const Eigen::VectorXd& L) {
  const Eigen::VectorXd mu = EndNodeMasses(model, L);
  Eigen::Matrix<double, 6, 6> M = Eigen::Matrix<double, 6, 6>::Zero();
  M.topLeftCorner<3, 3>() = model.platform_mass() * Eigen::Matrix3d::Identity();
  M.bottomRightCorner<3, 3>() = model.WorldInertia(q.rotation);
  for (int i = 0; i < model.num_cables(); ++i) {
    const Eigen::Matrix<double, 3, 6> J = AttachmentJacobian(model.Lever(q, i));
    M += mu[i] * J.transpose() * J;
  }
  return M;
}

Eigen::MatrixXd PlatformMassMatrix(const PlatformModel& model, const PlatformState& q,
                                   const Eigen::VectorXd& L) {
  model.CheckLengths(L);
  const int N = model.num_cables(), n = model.elements_per_cable(), P = model.platform_dof();
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(model.num_dofs(), model.num_dofs());
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  if (model.robot().mass_model == MassModel::kLumped) {
    for (int i = 0; i < N; ++i) {
      const double node_mass = model.mass_per_length(i) * model.ElementLength(L, i);
      for (int k = 1; k < n; ++k) M.block<3, 3>(model.NodeDof(i, k), model.NodeDof(i, k)) = node_mass * I;
    }
    M.block<6, 6>(P, P) = PlatformLumpedMass(model, q, L);
    return M;
  }
  for (int i = 0; i < N; ++i) {
    const double sixth = model.mass_per_length(i) * model.ElementLength(L, i) / 6.0;
    const Eigen::Matrix<double, 3, 6> J = AttachmentJacobian(model.Lever(q, i));
    for (int k = 1; k <= n; ++k) {
      const int a = model.NodeDof(i, k - 1);
      if (a >= 0) M.block<3, 3>(a, a) += 2 * sixth * I;
      if (k < n) {
        const int b = model.NodeDof(i, k);
        M.block<3, 3>(b, b) += 2 * sixth * I;
        if (a >= 0) {
          M.block<3, 3>(a, b) += sixth * I;
          M.block<3, 3>(b, a) += sixth * I;
        }
      } else {
        M.block<6, 6>(P, P) += 2 * sixth * J.transpose() * J;
        if (a >= 0) {
          M.block<3, 6>(a, P) += sixth * J;
          M.block<6, 3>(P, a) += sixth * J.transpose();
        }
      }
    }
  }
  M.block<3, 3>(P, P) += model.platform_mass() * I;
  M.block<3, 3>(P + 3, P + 3) += model.WorldInertia(q.rotation);
  return M;
}

Eigen::VectorXd PlatformEeEndTensions(const PlatformModel& model, const PlatformState& q,
                                      const Eigen::VectorXd& L) {
  return ElementTensions(model, q, L, model.elements_per_cable());
}

Eigen::VectorXd PlatformAnchorEndTensions(const PlatformModel& model, const PlatformState& q,
                                          const Eigen::VectorXd& L) {
  return ElementTensions(model, q, L, 1);
}

}  // namespace cdpm

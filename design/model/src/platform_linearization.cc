#include "cdpm/design/platform_linearization.h"

#include "cdpm/design/cable_element.h"
#include "cdpm/design/nominal_point.h"
#include "cdpm/design/platform_forces.h"
#include "cdpm/runtime/demand.h"

namespace cdpm {

LinearModel LinearizePlatform(const PlatformModel& model, const PlatformEquilibrium& equilibrium) {
  const PlatformState& q = equilibrium.state;
  const Eigen::VectorXd& L = equilibrium.L;
  model.CheckLengths(L);
  const int N = model.num_cables(), n = model.elements_per_cable(), ndof = model.num_dofs();
  const int P = model.platform_dof(), T = P + 3;

  LinearModel lm;
  ComputePlatformForces(model, q, L, nullptr, &lm.stiffness, equilibrium.external);
  lm.mass = PlatformMassMatrix(model, q, L);
  ApplyStructuralDamping(RobotDamping(model.robot()), &lm);
  lm.participation_weight = Eigen::VectorXd::Zero(ndof);
  lm.ee_dof = P;
  lm.ee_num_dofs = 6;
  lm.ee_weight = PlatformLumpedMass(model, q, L);
  lm.ee_rotational_weight = model.WorldInertia(q.rotation);
  lm.input.setZero(ndof, N);
  lm.output.setZero(N, ndof);
  lm.feedthrough.setZero(N);

  for (int i = 0; i < N; ++i) {
    const double l = model.ElementLength(L, i), ea = model.axial_stiffness(i);
    const double rho = model.mass_per_length(i), g = model.gravity();
    const Eigen::Vector3d r = model.Lever(q, i);
    for (int k = 1; k < n; ++k) lm.participation_weight.segment<3>(model.NodeDof(i, k)).setConstant(rho * l);
    auto column = lm.input.col(i);
    // Weights: ∂(ρ l g)/∂l = ρ g on every interior node, ∂(ρ l g/2)/∂l = ρ g/2 at the attachment.
    for (int k = 1; k < n; ++k) column[model.NodeDof(i, k) + 2] -= rho * g;
    const Eigen::Vector3d dweight_end(0.0, 0.0, -0.5 * rho * g);
    column.segment<3>(P) += dweight_end;
    column.segment<3>(T) += r.cross(dweight_end);
    for (int k = 1; k <= n; ++k) {
      const int a = model.NodeDof(i, k - 1);
      const CableElementState s =
          EvaluateCableElement(model.NodePosition(q, i, k - 1), model.NodePosition(q, i, k), l, ea);
      const Eigen::Vector3d df = s.dtension_dlength * s.direction;  // ∂(T e)/∂l
      if (a >= 0) column.segment<3>(a) += df;
      if (k < n) {
        column.segment<3>(model.NodeDof(i, k)) -= df;
        continue;
      }
      column.segment<3>(P) -= df;
      column.segment<3>(T) -= r.cross(df);
      if (!s.slack) {
        // T = EA (Lc − l)/l: ∂T/∂x_b = (EA/l) eᵀ = −∂T/∂x_a, x_b = a_i moving as [I₃, −[r]×].
        const Eigen::RowVector3d dT = (ea / l) * s.direction.transpose();
        lm.output.block<1, 3>(i, P) += dT;
        lm.output.block<1, 3>(i, T) -= dT * CrossMatrix(r);
        if (a >= 0) lm.output.block<1, 3>(i, a) -= dT;
        lm.feedthrough[i] = s.dtension_dlength / n;  // −EA·Lc/(l²·n)
      }
    }
    column /= n;  // l_i = L_i/n
  }
  return lm;
}

}  // namespace cdpm

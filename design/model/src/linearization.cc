#include "cdpm/design/linearization.h"

#include "cdpm/design/cable_element.h"
#include "cdpm/design/fe_forces.h"
#include "cdpm/design/nominal_point.h"
#include "cdpm/design/sensor_outputs.h"
#include "cdpm/runtime/demand.h"

namespace cdpm {

LinearModel Linearize(const FeModel& model, const Equilibrium& equilibrium) {
  const Eigen::VectorXd& x = equilibrium.x;
  const Eigen::VectorXd& L = equilibrium.L;
  CDPM_DEMAND(x.size() == model.num_dofs());
  model.CheckLengths(L);
  const int N = model.num_cables(), n = model.elements_per_cable(), ndof = model.num_dofs();

  LinearModel lm;
  ComputeForces(model, x, L, nullptr, &lm.stiffness);
  lm.mass = MassMatrix(model, L);
  ApplyStructuralDamping(RobotDamping(model.robot()), &lm);
  lm.participation_weight = MassMatrixDiagonal(model, L);
  lm.ee_dof = model.ee_dof();
  lm.input.setZero(ndof, N);
  lm.output.setZero(N, ndof);
  lm.feedthrough.setZero(N);

  for (int i = 0; i < N; ++i) {
    const double l = model.ElementLength(L, i), ea = model.axial_stiffness(i);
    // ∂(weight of an element end)/∂l = −(ρ/2)·g on z.
    const double dweight = -0.5 * model.mass_per_length(i) * model.gravity();
    auto column = lm.input.col(i);
    for (int k = 1; k <= n; ++k) {
      const int a = model.NodeDof(i, k - 1), b = model.NodeDof(i, k);
      const CableElementState s =
          EvaluateCableElement(model.NodePosition(x, i, k - 1), model.NodePosition(x, i, k), l, ea);
      // Nodal forces +T·e on a, −T·e on b; ∂/∂l through T.
      const Eigen::Vector3d df = s.dtension_dlength * s.direction;
      if (a >= 0) {
        column.segment<3>(a) += df;
        column[a + 2] += dweight;
      }
      column.segment<3>(b) -= df;
      column[b + 2] += dweight;
      if (k == n && !s.slack) {
        // T = EA·(Lc − l)/l of the EE-end element: ∂T/∂x_b = (EA/l)·eᵀ = −∂T/∂x_a.
        lm.output.block<1, 3>(i, b) += (ea / l) * s.direction.transpose();
        if (a >= 0) lm.output.block<1, 3>(i, a) -= (ea / l) * s.direction.transpose();
        lm.feedthrough[i] = s.dtension_dlength / n;  // −EA·Lc/(l²·n)
      }
    }
    column /= n;  // l_i = L_i/n
  }
  const SensorOutputs anchor = ComputeSensorOutputs(model, equilibrium, SensorSet{false, true, false});
  lm.anchor_output = anchor.position.topRows(N);
  lm.anchor_feedthrough = anchor.length.topRows(N).diagonal();
  return lm;
}

}  // namespace cdpm

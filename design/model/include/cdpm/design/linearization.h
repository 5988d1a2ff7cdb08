#pragma once
// The linearisation of docs/model.md §4 about an equilibrium.
#include "cdpm/design/fe_model.h"
#include "cdpm/design/linear_model.h"
#include "cdpm/design/static_equilibrium.h"

namespace cdpm {

// Fills M (the robot's mass model), C_d = α·M + β·K, K = −∂F/∂x, B = ∂F/∂L (through l_i = L_i/n,
// including the nodes' weight change), C = ∂T_ee/∂x, D = ∂T_ee/∂L (diagonal), the lumped nodal
// masses as participation weights, and ee_dof, at `equilibrium` (x*, L*).
LinearModel Linearize(const FeModel& model, const Equilibrium& equilibrium);

}  // namespace cdpm

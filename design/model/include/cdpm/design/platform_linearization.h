#pragma once
// The linearisation of a platform robot about an equilibrium (docs/model.md §4, §9), into the same
// LinearModel as the point mass's, with ee_num_dofs = 6 and the platform's kinetic-energy weights.
#include "cdpm/design/linear_model.h"
#include "cdpm/design/platform_model.h"
#include "cdpm/design/platform_statics.h"

namespace cdpm {

// At `equilibrium` (q*, L*), coordinates δ of q* ⊕ δ (platform_model.h): M (the robot's mass
// model, platform_forces.h), C_d = α M + β K, K = −∂F/∂δ, B = ∂F/∂L (through l_i = L_i/n, with the
// weight change of the interior nodes and of the end masses carried by the platform),
// C = ∂T_ee/∂δ (T_ee: the element at the attachment), D = ∂T_ee/∂L (diagonal); participation
// weights: ρ l on every interior coordinate, 0 on the platform's, whose weight is ee_weight (the
// lumped platform block) and ee_rotational_weight (R I_G Rᵀ); ee_dof = platform_dof(), ee_num_dofs = 6.
LinearModel LinearizePlatform(const PlatformModel& model, const PlatformEquilibrium& equilibrium);

}  // namespace cdpm

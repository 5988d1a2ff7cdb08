#pragma once
// Private helpers shared by the statics, the IK and the linearisation.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "cdpm/design/cable_chain.h"
#include "cdpm/design/fe_model.h"

namespace cdpm::detail {

CableSpec CableSpecOf(const FeModel& model, int cable);

// The free coordinates (ndof) of the FE model with every cable i shaped as chains[i] (whose end
// node is the EE).
Eigen::VectorXd StateFromChains(const FeModel& model, const std::vector<CableChain>& chains);

// Weight of the EE node [N, > 0 downwards]: (m + Σ ρ_i·l_i/2)·g.
double EeNodeWeight(const FeModel& model, const Eigen::VectorXd& L);

// Throws InputError "inverse kinematics: p = (x, y, z) m is unreachable: <why>".
[[noreturn]] void Unreachable(const Eigen::Vector3d& p, const std::string& why);
std::string CableName(int i);  // "cable i"

std::string FormatVector(const Eigen::Vector3d& v);  // "(x, y, z)" with 6 significant digits
std::string FormatNumber(double v);                   // 6 significant digits

}  // namespace cdpm::detail

#pragma once
// The sag-compensated IK's frozen-direction fixed point (the first release's method, docs/model.md
// §3), private to inverse_kinematics.cc, which tries it before the KKT Newton (sag_kkt_solver.h).
#include <Eigen/Core>
#include <optional>

#include "cdpm/design/fe_model.h"
#include "cdpm/design/inverse_kinematics.h"
#include "cdpm/design/static_equilibrium.h"

namespace cdpm::detail {

// The frozen-direction fixed point from the massless solution (T0, L0) or the warm start's lengths,
// with the first release's continuation in the cable weight (1/8 .. 8/8) when the direct iteration
// fails. Its result is returned only when certified (taut branch, KKT residual <= kKktTolerance,
// EE error <= kEeTolerance); otherwise nothing.
std::optional<IkResult> SagByFixedPoint(const FeModel& model, const Eigen::Vector3d& p,
                                        const Eigen::Vector3d& load, const Eigen::VectorXd& lo,
                                        const Eigen::VectorXd& hi, const Eigen::VectorXd& T0,
                                        const Eigen::VectorXd& L0, const Equilibrium* warm_start,
                                        const EquilibriumOptions& options);

}  // namespace cdpm::detail

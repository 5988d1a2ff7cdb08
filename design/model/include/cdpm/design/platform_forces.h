#pragma once
// The nonlinear FE model of a platform robot (docs/model.md §2, §9): generalised forces, the
// tangent stiffness with the lever-arm term, the mass matrices. q: a PlatformState;
// L: N unstressed lengths [m], every element of cable i has l_i = L_i/n.
#include <Eigen/Core>

#include "cdpm/design/platform_model.h"

namespace cdpm {

// An external wrench on the platform (e.g. the d'Alembert terms of a moving platform).
struct PlatformWrench {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();   // at G, world frame [N]
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();  // about G, world frame [N m]
};

// force: F(q, L), ndof: elastic + gravity forces on the interior nodes [N], then on the platform
// the net force [N] and the net moment about G [N m] (world frame) of the cables, the platform's
// weight (at G), the cables' end-node weights (at the attachments, model.md §9) and `external`.
// Equilibrium: F = 0.
// stiffness (optional): K = −∂F/∂δ for q ⊕ δ (PlatformModel::Retract), ndof × ndof, dense
// [N/m, N, N m]; the cable terms mapped through ∂a_i/∂[Δp; Δθ] = [I₃, −[r_i]×] plus the rotating
// lever arms −[f_i]×[r_i]× (cable forces and end weights). K_θθ − K_θθᵀ = [net moment]×: K is
// symmetric only at an equilibrium.
void ComputePlatformForces(const PlatformModel& model, const PlatformState& q,
                           const Eigen::VectorXd& L, Eigen::VectorXd* force,
                           Eigen::MatrixXd* stiffness = nullptr, const PlatformWrench& external = {});

// Mass per cable end node μ_i = ρ_i l_i / 2 [kg], N: the share carried by the platform.
Eigen::VectorXd EndNodeMasses(const PlatformModel& model, const Eigen::VectorXd& L);
// The lumped 6 × 6 mass matrix of the platform in [Δp; Δθ] with the end masses as point masses at
// the attachments (model.md §9): [[M_t I₃, −Σ μ_i [r_i]×], [Σ μ_i [r_i]×, R I_G Rᵀ + Σ μ_i [r_i]×ᵀ[r_i]×]],
// M_t = m + Σ μ_i [kg, kg m, kg m²].
Eigen::Matrix<double, 6, 6> PlatformLumpedMass(const PlatformModel& model, const PlatformState& q,
                                               const Eigen::VectorXd& L);
// M, ndof × ndof: lumped (ρ l per interior node, the block above on the platform) or consistent
// ((ρ l/6)[[2I, I], [I, 2I]] per element, the attachment end mapped through [I₃, −[r_i]×], plus the
// rigid body's m I₃ and R I_G Rᵀ), as the robot's mass_model says. Symmetric positive definite.
Eigen::MatrixXd PlatformMassMatrix(const PlatformModel& model, const PlatformState& q,
                                   const Eigen::VectorXd& L);

// Tension of the last element (at the attachment) / first element (at the anchor) of every
// cable, N [N].
Eigen::VectorXd PlatformEeEndTensions(const PlatformModel& model, const PlatformState& q,
                                      const Eigen::VectorXd& L);
Eigen::VectorXd PlatformAnchorEndTensions(const PlatformModel& model, const PlatformState& q,
                                          const Eigen::VectorXd& L);

}  // namespace cdpm

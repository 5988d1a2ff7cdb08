#pragma once
// The nonlinear FE model (docs/model.md §2). x: free coordinates (ndof) [m];
// L: N unstressed cable lengths [m], every element of cable i has l_i = L_i/n.
#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "cdpm/design/fe_model.h"

namespace cdpm {

// force: F(x, L) = elastic + gravity forces on the free dofs, ndof [N] (equilibrium: F = 0).
// stiffness (optional, nullptr = not computed): dense K = −∂F/∂x, ndof × ndof [N/m], symmetric.
void ComputeForces(const FeModel& model, const Eigen::VectorXd& x, const Eigen::VectorXd& L,
                   Eigen::VectorXd* force, Eigen::MatrixXd* stiffness = nullptr);
// Same, with a sparse K (both triangles stored) whose pattern depends only on the model (slack
// elements store explicit zeros), so a solver can analyse it once. force may be nullptr.
void ComputeForcesSparse(const FeModel& model, const Eigen::VectorXd& x, const Eigen::VectorXd& L,
                         Eigen::VectorXd* force, Eigen::SparseMatrix<double>* stiffness);

// Lumped nodal mass of every coordinate, ndof [kg]: ρ·l/2 per element end, plus m on the EE.
Eigen::VectorXd MassMatrixDiagonal(const FeModel& model, const Eigen::VectorXd& L);
// M, ndof × ndof [kg]: lumped (diagonal) or consistent ((ρ·l/6)·[[2I, I], [I, 2I]] per element,
// m added on the EE) as the robot's mass_model says. Its row sums equal the lumped masses except
// on the nodes next to an anchor (which lose the coupling ρ·l/6 to the fixed anchor).
Eigen::MatrixXd MassMatrix(const FeModel& model, const Eigen::VectorXd& L);
// Nodal gravity forces, ndof [N]: −(lumped nodal mass)·g on every z coordinate (the consistent
// load vector of a uniform weight equals the lumped one).
Eigen::VectorXd GravityForces(const FeModel& model, const Eigen::VectorXd& L);

// Tension of the last element of every cable (attached to the EE), N [N].
Eigen::VectorXd EeEndTensions(const FeModel& model, const Eigen::VectorXd& x, const Eigen::VectorXd& L);
// Tension of the first element of every cable (attached to the anchor), N [N].
Eigen::VectorXd AnchorEndTensions(const FeModel& model, const Eigen::VectorXd& x,
                                  const Eigen::VectorXd& L);

// Elastic energy Σ EA·(Lc − l)²/(2l) over taut elements [J]; −∂/∂x of it is the elastic force.
double ElasticEnergy(const FeModel& model, const Eigen::VectorXd& x, const Eigen::VectorXd& L);
// Gravity potential Σ m_j·g·z_j over the free nodes with lumped masses [J].
double GravityEnergy(const FeModel& model, const Eigen::VectorXd& x, const Eigen::VectorXd& L);

}  // namespace cdpm

#pragma once
// The FE model of docs/model.md §2 as a SecondOrderSystem for the integrators:
//   M(L(t)) ẍ = F(x, L(t)) − C_d ẋ,   C_d = α M + β K(x)   (Rayleigh, with the current tangent).
// The element law is the model's (cable_element.h); this class only assembles it into the
// fixed sparse pattern of ComputeForcesSparse through a precomputed scatter map, so the step loop
// is allocation-free (ComputeForcesSparse rebuilds its matrix from triplets on every call).
// M(L) and the gravity forces are affine in L: M = M_0 + Σ_i L_i M_i, taken from the model's own
// MassMatrix / GravityForces once at construction. The element forces and tensions are formed for
// all elements in passes (AddElementForces, the law of EvaluateCableElementForce to round-off); the
// tangent, when asked for (or for β K ẋ), from the model's EvaluateCableElement.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <array>
#include <vector>

#include "cdpm/design/fe_model.h"
#include "cdpm/design/time_integration.h"
#include "simulated_dynamics.h"

namespace cdpm::detail {

class EeDisturbance;  // ee_disturbance.h

// The unstressed lengths the machine has at time t (nominal + winch offsets).
class LengthProgram {
 public:
  virtual ~LengthProgram() = default;
  virtual void Lengths(double t, Eigen::VectorXd* L) = 0;  // N [m]
};

class FeDynamics final : public SimulatedDynamics {
 public:
  // model and lengths: not owned, outlive this object.
  FeDynamics(const FeModel& model, LengthProgram* lengths);

  int num_dofs() const override { return model_.num_dofs(); }
  const Eigen::SparseMatrix<double>& pattern() const override { return pattern_; }
  void Evaluate(double t, const Eigen::VectorXd& x, const Eigen::VectorXd& v, Eigen::VectorXd* f,
                Eigen::SparseMatrix<double>* stiffness,
                Eigen::SparseMatrix<double>* damping) override;
  void Mass(double t, Eigen::SparseMatrix<double>* mass) override;
  bool has_damping() const override { return alpha_ > 0 || beta_ > 0; }
  bool mass_is_diagonal() const override;

  // F(x, L) and K for given lengths (no damping), into the fixed pattern. Allocation-free.
  // With `velocity` (and force), also subtracts the stiffness-proportional damping β K(x) ẋ,
  // formed element by element (K itself need not be assembled for it).
  void Assemble(const Eigen::VectorXd& x, const Eigen::VectorXd& L, Eigen::VectorXd* force,
                Eigen::SparseMatrix<double>* stiffness, const Eigen::VectorXd* velocity = nullptr);
  // M(L) values into a matrix of pattern(). Allocation-free.
  void AssembleMass(const Eigen::VectorXd& L, Eigen::SparseMatrix<double>* mass) const;

  // Tension of every element at the last Evaluate/Assemble: N × n [N], column k−1 = element k
  // (element n is attached to the EE); 0 = slack.
  const Eigen::MatrixXd& element_tensions() const override { return element_tension_; }
  const Eigen::VectorXd& last_lengths() const { return L_; }

  // External EE force and EE mass change (docs/model.md §11), added by Evaluate and Mass (not by
  // Assemble/AssembleMass); nullptr: none. Not owned, outlives this object.
  void SetDisturbance(const EeDisturbance* disturbance) override;

  // The EE node: x.tail<3>(), v.tail<3>().
  Eigen::Vector3d EePosition(const Eigen::VectorXd& x) const override { return x.tail<3>(); }
  Eigen::Vector3d EeVelocity(const Eigen::VectorXd& v) const override { return v.tail<3>(); }
  Eigen::Vector3d Cable1Midpoint(const Eigen::VectorXd& x) const override;

 private:
  const FeModel& model_;
  LengthProgram* lengths_;
  double alpha_, beta_;
  Eigen::SparseMatrix<double> pattern_;
  // Per element (cable-major, element k = 1..n): value positions of the blocks bb, aa, ab, ba
  // (9 each, column-major within the block; −1 where the anchor side has no dof).
  std::vector<std::array<int, 36>> scatter_;
  std::vector<std::array<int, 2>> element_dofs_;  // per element: the dofs of a and b (−1: anchor)
  Eigen::VectorXd mass_base_;         // nnz: M_0 values
  Eigen::MatrixXd mass_per_length_;   // nnz × N: M_i values
  Eigen::VectorXd gravity_base_;      // ndof
  Eigen::MatrixXd gravity_per_length_;  // ndof × N
  // The same two, sparse (what the step loop multiplies by the lengths).
  Eigen::SparseMatrix<double> mass_per_length_sparse_, gravity_per_length_sparse_;
  std::vector<int> length_dependent_mass_;  // value positions of M that depend on L
  // The lengths-only parts, kept for the lengths they were formed at (a step's Newton iterations
  // all evaluate at the same t, so at the same lengths): M(L) values and the gravity forces.
  void UpdateLengthTerms(const Eigen::VectorXd& L);
  Eigen::VectorXd terms_lengths_;  // N: the lengths of mass_ and gravity_ (NaN: none yet)
  Eigen::VectorXd gravity_;        // ndof
  // Scratch.
  Eigen::VectorXd L_;
  Eigen::SparseMatrix<double> stiffness_, mass_;
  Eigen::VectorXd product_;
  Eigen::MatrixXd element_tension_;
  // Per element of one cable: chord length, T/chord, chord vector (3 each).
  Eigen::VectorXd chord_, scale_, chord_vector_;
  // Every element's tension into element_tension_ and, when force is not null, its force on its
  // nodes added to *force.
  void AddElementForces(const Eigen::VectorXd& x, const Eigen::VectorXd& L, Eigen::VectorXd* force);
  const EeDisturbance* disturbance_ = nullptr;
  std::array<int, 3> ee_mass_index_{{-1, -1, -1}};  // value positions of the EE's diagonal of M
};

}  // namespace cdpm::detail

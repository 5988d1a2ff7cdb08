#pragma once
// Newton–Euler dynamics of a rigid platform on FE cables (docs/model.md §2, §9) as a
// SecondOrderSystem for the generalised-α integrator:
//   cables' interior nodes: m_j ẍ_j = F_j(x, L(t)) − damping (lumped mass, as FeDynamics);
//   platform, [p̈; α] with the lumped 6 × 6 mass M_P(R) of PlatformLumpedMass (the body plus the
//   cables' end-node masses μ_i carried at the attachments a_i = p + R b_i):
//     M_P [p̈; α] = Σ_i J_iᵀ (−f_i + w_i − μ_i ω × (ω × r_i)) + [−m g e_z + F_d; −ω × (I ω)],
//   J_i = [I₃, −[r_i]×], r_i = R b_i, f_i the last element's force on a_i's side, w_i the end
//   weight, I = R I_G Rᵀ. The ω × (ω × r_i) and ω × I ω are the end masses' centripetal and the
//   body's gyroscopic terms: with them the equations are exact for the kinetic energy
//   ½ Σ m_j |ẋ_j|² + ½ [ṗ; ω]ᵀ M_P [ṗ; ω].
// State (SimulationInitialState's convention, see SimulatedDynamics): x = [nodes; p; Δθ],
// v = [node velocities; ṗ; ω], ω in the world frame; the system keeps R of the last accepted
// state, x's Δθ is the rotation increment from it, R(x) = exp([Δθ]×) R (the Lie-group update of
// time_integration.h). The Jacobian's tangent is the model's K = −∂F/∂δ (platform_forces.h)
// with its θθ block symmetrised (K is symmetric only at equilibrium; the modified Newton needs a
// symmetric matrix, and converges to the same state with it); the inertial terms' derivatives
// are left out of it (they are O(h ω) of the mass term).
// Lumped mass only (a consistent-mass platform robot is refused by the plant). Evaluate and
// MassAt allocate only inside PlatformLumpedMass (two small vectors).
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <array>
#include <vector>

#include "cdpm/design/platform_model.h"
#include "fe_dynamics.h"
#include "simulated_dynamics.h"

namespace cdpm::detail {

class PlatformDynamics final : public SimulatedDynamics {
 public:
  // model and lengths: not owned, outlive this object. The rotation starts at the identity until
  // AdoptInitialState.
  PlatformDynamics(const PlatformModel& model, LengthProgram* lengths);

  int num_dofs() const override { return model_.num_dofs(); }
  const Eigen::SparseMatrix<double>& pattern() const override { return pattern_; }
  void Evaluate(double t, const Eigen::VectorXd& x, const Eigen::VectorXd& v, Eigen::VectorXd* f,
                Eigen::SparseMatrix<double>* stiffness, Eigen::SparseMatrix<double>* damping) override;
  void Mass(double t, Eigen::SparseMatrix<double>* mass) override;  // at the accepted rotation
  bool has_damping() const override { return alpha_ > 0 || beta_ > 0; }
  bool mass_is_diagonal() const override { return false; }
  bool mass_depends_on_state() const override { return true; }
  void MassAt(double t, const Eigen::VectorXd& x, Eigen::SparseMatrix<double>* mass) override;
  void AcceptState(Eigen::VectorXd* x) override;

  const Eigen::MatrixXd& element_tensions() const override { return element_tension_; }
  void SetDisturbance(const EeDisturbance* disturbance) override { disturbance_ = disturbance; }
  void AdoptInitialState(Eigen::VectorXd* x) override;

  Eigen::Vector3d EePosition(const Eigen::VectorXd& x) const override { return x.segment<3>(P_); }
  Eigen::Vector3d EeVelocity(const Eigen::VectorXd& v) const override { return v.segment<3>(P_); }
  Eigen::Matrix3d EeRotation(const Eigen::VectorXd& x) const override;
  Eigen::Vector3d EeAngularVelocity(const Eigen::VectorXd& v) const override { return v.segment<3>(P_ + 3); }
  Eigen::Vector3d Cable1Midpoint(const Eigen::VectorXd& x) const override;

  // The pose as the model's PlatformState (for tests and energy checks).
  PlatformState State(const Eigen::VectorXd& x) const;

 private:
  const PlatformModel& model_;
  LengthProgram* lengths_;
  double alpha_, beta_;
  int P_;  // platform_dof(): Δp at P_, Δθ at P_ + 3
  Eigen::Matrix3d rotation_ = Eigen::Matrix3d::Identity();  // R of the last accepted state
  Eigen::SparseMatrix<double> pattern_;
  // Value positions in the pattern (column-major within each block).
  struct ElementIndex {
    int a = -1, b = -1;                // dofs of the nodes (−1: the anchor; b −1: the attachment)
    std::array<int, 36> nodes{};       // bb, aa, ab, ba 3 × 3 blocks (−1 where absent)
    std::array<int, 18> a_platform{};  // 3 × 6 block (a, platform), last element with a >= 0
    std::array<int, 18> platform_a{};  // 6 × 3 block (platform, a)
  };
  std::vector<ElementIndex> elements_;  // cable-major
  std::array<int, 36> platform_block_{};  // 6 × 6 (platform, platform)
  std::vector<int> node_diagonal_;      // per interior dof: its diagonal entry
  Eigen::MatrixXd element_tension_;     // N × n
  Eigen::VectorXd L_;
  const EeDisturbance* disturbance_ = nullptr;
  Eigen::SparseMatrix<double> mass_scratch_;
  Eigen::VectorXd mass_product_;
  Eigen::Matrix3d RotationAt(const Eigen::VectorXd& x) const;
  // M(x, L) into *mass (values of pattern()).
  void AssembleMass(double t, const Eigen::Matrix3d& R, const Eigen::VectorXd& L,
                    Eigen::SparseMatrix<double>* mass) const;
};

}  // namespace cdpm::detail

#include "platform_dynamics.h"

#include <Eigen/Geometry>
#include <cmath>

#include "cdpm/design/cable_element.h"
#include "cdpm/design/platform_forces.h"
#include "cdpm/runtime/demand.h"
#include "ee_disturbance.h"

namespace cdpm::detail {
namespace {

// Value positions of the rows × cols block at (row, col), column-major.
template <std::size_t Size>
void BlockIndices(const Eigen::SparseMatrix<double>& pattern, int row, int rows, int col, int cols,
                  std::array<int, Size>* out, int offset = 0) {
  for (int q = 0; q < cols; ++q) {
    for (int p = 0; p < rows; ++p) {
      const int e = PatternValueIndex(pattern, row + p, col + q);
      CDPM_DEMAND(e >= 0);
      (*out)[offset + rows * q + p] = e;
    }
  }
}

// Adds the column-major values of a block to the matrix values at `index`, scaled.
template <typename Block, std::size_t Size>
void Scatter(const Block& block, const std::array<int, Size>& index, double scale, double* values,
             int offset = 0, int count = static_cast<int>(Size)) {
  for (int e = 0; e < count; ++e) values[index[offset + e]] += scale * block.data()[e];
}

}  // namespace

PlatformDynamics::PlatformDynamics(const PlatformModel& model, LengthProgram* lengths)
    : model_(model),
      lengths_(lengths),
      alpha_(model.robot().rayleigh_alpha),
      beta_(model.robot().rayleigh_beta),
      P_(model.platform_dof()) {
  CDPM_DEMAND(lengths_ != nullptr && model.robot().mass_model == MassModel::kLumped);
  const int N = model.num_cables(), n = model.elements_per_cable(), ndof = model.num_dofs();
  // The pattern: every element's blocks (through J_i = [I₃, −[r_i]×] at the attachment) and the
  // platform's full 6 × 6.
  std::vector<Eigen::Triplet<double>> entries;
  auto block = [&](int row, int rows, int col, int cols) {
    for (int q = 0; q < cols; ++q)
      for (int p = 0; p < rows; ++p) entries.emplace_back(row + p, col + q, 1.0);
  };
  block(P_, 6, P_, 6);
  elements_.resize(N * n);
  for (int i = 0; i < N; ++i) {
    for (int k = 1; k <= n; ++k) {
      const int a = model.NodeDof(i, k - 1), b = model.NodeDof(i, k);
      elements_[i * n + k - 1].a = a;
      elements_[i * n + k - 1].b = b;
      if (a >= 0) block(a, 3, a, 3);
      if (b >= 0) {
        block(b, 3, b, 3);
        if (a >= 0) block(a, 3, b, 3), block(b, 3, a, 3);
      } else if (a >= 0) {
        block(a, 3, P_, 6);
        block(P_, 6, a, 3);
      }
    }
  }
  pattern_.resize(ndof, ndof);
  pattern_.setFromTriplets(entries.begin(), entries.end());
  pattern_.makeCompressed();
  pattern_.coeffs().setZero();
  for (ElementIndex& e : elements_) {
    e.nodes.fill(-1);
    if (e.b >= 0) {
      BlockIndices(pattern_, e.b, 3, e.b, 3, &e.nodes, 0);
      if (e.a >= 0) {
        BlockIndices(pattern_, e.a, 3, e.a, 3, &e.nodes, 9);
        BlockIndices(pattern_, e.a, 3, e.b, 3, &e.nodes, 18);
        BlockIndices(pattern_, e.b, 3, e.a, 3, &e.nodes, 27);
      }
    } else if (e.a >= 0) {
      BlockIndices(pattern_, e.a, 3, e.a, 3, &e.nodes, 9);
      BlockIndices(pattern_, e.a, 3, P_, 6, &e.a_platform);
      BlockIndices(pattern_, P_, 6, e.a, 3, &e.platform_a);
    }
  }
  BlockIndices(pattern_, P_, 6, P_, 6, &platform_block_);
  node_diagonal_.resize(P_);
  for (int j = 0; j < P_; ++j) node_diagonal_[j] = PatternValueIndex(pattern_, j, j);
  element_tension_.setZero(N, n);
  L_.setOnes(N);
  mass_scratch_ = pattern_;
  mass_product_.setZero(ndof);
}

Eigen::Matrix3d PlatformDynamics::RotationAt(const Eigen::VectorXd& x) const {
  const Eigen::Vector3d increment = x.segment<3>(P_ + 3);
  if (increment.isZero(0.0)) return rotation_;
  return RotationFromVector(increment) * rotation_;
}

Eigen::Matrix3d PlatformDynamics::EeRotation(const Eigen::VectorXd& x) const { return RotationAt(x); }

PlatformState PlatformDynamics::State(const Eigen::VectorXd& x) const {
  PlatformState q;
  q.nodes = x.head(P_);
  q.position = x.segment<3>(P_);
  q.rotation = RotationAt(x);
  return q;
}

void PlatformDynamics::AdoptInitialState(Eigen::VectorXd* x) {
  rotation_ = RotationFromVector(x->segment<3>(P_ + 3));
  x->segment<3>(P_ + 3).setZero();
}

void PlatformDynamics::AcceptState(Eigen::VectorXd* x) {
  const Eigen::Matrix3d R = RotationAt(*x);
  // One Newton–Schulz step of the polar factor: the products of exp() keep R on SO(3) to
  // round-off per step; this stops the round-off from accumulating over a long run.
  rotation_ = 0.5 * R * (3.0 * Eigen::Matrix3d::Identity() - R.transpose() * R);
  x->segment<3>(P_ + 3).setZero();
}

void PlatformDynamics::AssembleMass(double t, const Eigen::Matrix3d& R, const Eigen::VectorXd& L,
                                    Eigen::SparseMatrix<double>* mass) const {
  CDPM_DEMAND(mass->nonZeros() == pattern_.nonZeros());
  mass->coeffs().setZero();
  double* m = mass->valuePtr();
  const int n = model_.elements_per_cable();
  for (int i = 0; i < model_.num_cables(); ++i) {
    const double node_mass = model_.mass_per_length(i) * model_.ElementLength(L, i);
    for (int k = 1; k < n; ++k) {
      for (int c = 0; c < 3; ++c) m[node_diagonal_[model_.NodeDof(i, k) + c]] = node_mass;
    }
  }
  PlatformState q;
  q.rotation = R;
  Eigen::Matrix<double, 6, 6> block = PlatformLumpedMass(model_, q, L);
  if (disturbance_) block.topLeftCorner<3, 3>().diagonal().array() += disturbance_->MassChange(t);
  Scatter(block, platform_block_, 1.0, m);
}

void PlatformDynamics::Mass(double t, Eigen::SparseMatrix<double>* mass) {
  lengths_->Lengths(t, &L_);
  AssembleMass(t, rotation_, L_, mass);
}

void PlatformDynamics::MassAt(double t, const Eigen::VectorXd& x, Eigen::SparseMatrix<double>* mass) {
  lengths_->Lengths(t, &L_);
  AssembleMass(t, RotationAt(x), L_, mass);
}

void PlatformDynamics::Evaluate(double t, const Eigen::VectorXd& x, const Eigen::VectorXd& v,
                                Eigen::VectorXd* f, Eigen::SparseMatrix<double>* stiffness,
                                Eigen::SparseMatrix<double>* damping) {
  lengths_->Lengths(t, &L_);
  const int N = model_.num_cables(), n = model_.elements_per_cable();
  const double g = model_.gravity();
  const Eigen::Matrix3d R = RotationAt(x);
  const Eigen::Vector3d p = x.segment<3>(P_), pv = v.segment<3>(P_), w = v.segment<3>(P_ + 3);
  const bool element_damping = f && beta_ > 0;
  const bool tangent = stiffness || element_damping;
  double* kv = nullptr;
  if (stiffness) {
    CDPM_DEMAND(stiffness->nonZeros() == pattern_.nonZeros());
    stiffness->coeffs().setZero();
    kv = stiffness->valuePtr();
  }
  if (f) f->setZero(model_.num_dofs());
  Eigen::Matrix<double, 6, 6> k_platform = Eigen::Matrix<double, 6, 6>::Zero();
  auto k_rotation = k_platform.bottomRightCorner<3, 3>();
  // The body: weight at G, gyroscopic term −ω × I ω.
  const Eigen::Matrix3d inertia = model_.WorldInertia(R);
  Eigen::Vector3d force(0.0, 0.0, -model_.platform_mass() * g);
  Eigen::Vector3d moment = -w.cross(inertia * w);
  for (int i = 0; i < N; ++i) {
    const double l = model_.ElementLength(L_, i), ea = model_.axial_stiffness(i);
    const double rho = model_.mass_per_length(i), mu = 0.5 * rho * l;
    const Eigen::Vector3d r = R * model_.platform().attachments[i];
    const Eigen::Vector3d attachment = p + r, attachment_velocity = pv + w.cross(r);
    Eigen::Matrix<double, 3, 6> J;
    J << Eigen::Matrix3d::Identity(), -CrossMatrix(r);
    // The end mass at the attachment: its weight (force, moment, lever arm) and its centripetal
    // acceleration ω × (ω × r) (its share μ J [p̈; α] is in the mass matrix).
    const Eigen::Vector3d end_weight(0.0, 0.0, -mu * g);
    const Eigen::Vector3d end_load = end_weight - mu * w.cross(w.cross(r));
    force += end_load;
    moment += r.cross(end_load);
    if (stiffness) k_rotation -= CrossMatrix(end_weight) * CrossMatrix(r);
    if (f) {
      for (int k = 1; k < n; ++k) (*f)[model_.NodeDof(i, k) + 2] -= rho * l * g;
    }
    for (int k = 1; k <= n; ++k) {
      const ElementIndex& e = elements_[i * n + k - 1];
      const Eigen::Vector3d xa = e.a >= 0 ? Eigen::Vector3d(x.segment<3>(e.a)) : model_.anchor(i);
      const Eigen::Vector3d xb = e.b >= 0 ? Eigen::Vector3d(x.segment<3>(e.b)) : attachment;
      CableElementState s;
      if (tangent) {
        s = EvaluateCableElement(xa, xb, l, ea);
      } else {
        const CableElementForce sf = EvaluateCableElementForce(xa, xb, l, ea);
        s.tension = sf.tension;
        s.direction = sf.direction;
        s.slack = sf.slack;
      }
      element_tension_(i, k - 1) = s.tension;
      const Eigen::Vector3d elastic = s.tension * s.direction;  // +on a, −on b
      if (f) {
        Eigen::Vector3d on_a = elastic;
        if (element_damping && !s.slack) {
          // −β K_e (ẋ_b − ẋ_a), the element's stiffness-proportional damping (as FeDynamics).
          const Eigen::Vector3d va = e.a >= 0 ? Eigen::Vector3d(v.segment<3>(e.a)) : Eigen::Vector3d::Zero();
          const Eigen::Vector3d vb = e.b >= 0 ? Eigen::Vector3d(v.segment<3>(e.b)) : attachment_velocity;
          on_a += beta_ * (s.stiffness * (vb - va));
        }
        if (e.a >= 0) f->segment<3>(e.a) += on_a;
        if (e.b >= 0) {
          f->segment<3>(e.b) -= on_a;
        } else {
          force -= on_a;
          moment -= r.cross(on_a);
        }
      }
      if (!stiffness) continue;
      if (e.b < 0) k_rotation -= CrossMatrix(-elastic) * CrossMatrix(r);  // the rotating lever arm
      if (s.slack) continue;
      const Eigen::Matrix3d& ke = s.stiffness;
      if (e.b >= 0) {
        Scatter(ke, e.nodes, 1.0, kv, 0, 9);
        if (e.a >= 0) {
          Scatter(ke, e.nodes, 1.0, kv, 9, 9);
          Scatter(ke, e.nodes, -1.0, kv, 18, 9);
          Scatter(ke, e.nodes, -1.0, kv, 27, 9);
        }
        continue;
      }
      const Eigen::Matrix<double, 3, 6> kj = ke * J;
      k_platform += J.transpose() * kj;
      if (e.a >= 0) {
        Scatter(ke, e.nodes, 1.0, kv, 9, 9);
        Scatter(kj, e.a_platform, -1.0, kv);
        const Eigen::Matrix<double, 6, 3> jk = kj.transpose();
        Scatter(jk, e.platform_a, -1.0, kv);
      }
    }
  }
  if (f) {
    if (disturbance_) force += disturbance_->Force(t);
    f->segment<3>(P_) += force;
    f->segment<3>(P_ + 3) += moment;
  }
  if (stiffness) {
    const Eigen::Matrix3d symmetric = 0.5 * (k_rotation + k_rotation.transpose());
    k_rotation = symmetric;
    Scatter(k_platform, platform_block_, 1.0, kv);
  }
  if (!has_damping()) {
    if (damping) damping->coeffs().setZero();
    return;
  }
  AssembleMass(t, R, L_, &mass_scratch_);
  AddRayleighDamping(alpha_, beta_, mass_scratch_, v, f, stiffness, damping, &mass_product_);
}

Eigen::Vector3d PlatformDynamics::Cable1Midpoint(const Eigen::VectorXd& x) const {
  const int n = model_.elements_per_cable();
  const Eigen::Matrix3d R = RotationAt(x);
  const Eigen::Vector3d attachment = x.segment<3>(P_) + R * model_.platform().attachments[0];
  auto node = [&](int k) -> Eigen::Vector3d {
    if (k == 0) return model_.anchor(0);
    if (k == n) return attachment;
    return x.segment<3>(model_.NodeDof(0, k));
  };
  const Eigen::Vector3d mid = n % 2 == 0 ? node(n / 2) : Eigen::Vector3d(0.5 * (node((n - 1) / 2) + node((n + 1) / 2)));
  return ChordFrameOffset(model_.anchor(0), attachment, mid);
}

}  // namespace cdpm::detail

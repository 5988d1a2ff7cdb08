#include "fe_dynamics.h"

#include <algorithm>
#include <cmath>

#include "cdpm/design/cable_element.h"
#include "cdpm/design/fe_forces.h"
#include "cdpm/runtime/demand.h"
#include "ee_disturbance.h"

namespace cdpm::detail {
namespace {

// The values of a dense matrix at the pattern's positions; every nonzero must be in the pattern.
Eigen::VectorXd ValuesOnPattern(const Eigen::MatrixXd& dense, const Eigen::SparseMatrix<double>& p) {
  Eigen::VectorXd values(p.nonZeros());
  double covered = 0.0;
  for (int col = 0; col < p.outerSize(); ++col) {
    for (int e = p.outerIndexPtr()[col]; e < p.outerIndexPtr()[col + 1]; ++e) {
      values[e] = dense(p.innerIndexPtr()[e], col);
      covered += std::abs(values[e]);
    }
  }
  CDPM_DEMAND(std::abs(covered - dense.cwiseAbs().sum()) <= 1e-12 * (1.0 + covered));
  return values;
}

}  // namespace

FeDynamics::FeDynamics(const FeModel& model, LengthProgram* lengths)
    : model_(model),
      lengths_(lengths),
      alpha_(model.robot().rayleigh_alpha),
      beta_(model.robot().rayleigh_beta) {
  CDPM_DEMAND(lengths_ != nullptr);
  const int ndof = model.num_dofs(), num_cables = model.num_cables();
  const int n = model.elements_per_cable();
  // The pattern: ComputeForcesSparse's at straight chords (it depends on the model only).
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(num_cables);
  Eigen::VectorXd x0(ndof);
  for (int i = 0; i < num_cables; ++i) {
    for (int k = 1; k < n; ++k) {
      x0.segment<3>(model.NodeDof(i, k)) = model.anchor(i) * (1.0 - double(k) / n);
    }
  }
  x0.tail<3>().setZero();
  ComputeForcesSparse(model, x0, ones, nullptr, &pattern_);
  pattern_.makeCompressed();
  pattern_.coeffs().setZero();
  scatter_.resize(num_cables * n);
  element_dofs_.resize(num_cables * n);
  for (int i = 0; i < num_cables; ++i) {
    for (int k = 1; k <= n; ++k) {
      const int a = model.NodeDof(i, k - 1), b = model.NodeDof(i, k);
      element_dofs_[i * n + k - 1] = {a, b};
      std::array<int, 36>& s = scatter_[i * n + k - 1];
      const int rows[4] = {b, a, a, b}, cols[4] = {b, a, b, a};
      for (int blk = 0; blk < 4; ++blk) {
        for (int q = 0; q < 3; ++q) {
          for (int p = 0; p < 3; ++p) {
            const bool present = rows[blk] >= 0 && cols[blk] >= 0;
            s[9 * blk + 3 * q + p] = present ? PatternValueIndex(pattern_, rows[blk] + p, cols[blk] + q) : -1;
            CDPM_DEMAND(!present || s[9 * blk + 3 * q + p] >= 0);
          }
        }
      }
    }
  }
  // Affine decompositions of M(L) and of the gravity forces (exact: both are linear in each l_i).
  mass_base_ = ValuesOnPattern(MassMatrix(model, ones), pattern_);
  gravity_base_ = GravityForces(model, ones);
  mass_per_length_.resize(pattern_.nonZeros(), num_cables);
  gravity_per_length_.resize(ndof, num_cables);
  for (int i = 0; i < num_cables; ++i) {
    Eigen::VectorXd twice = ones;
    twice[i] = 2.0;
    mass_per_length_.col(i) = ValuesOnPattern(MassMatrix(model, twice), pattern_) - mass_base_;
    gravity_per_length_.col(i) = GravityForces(model, twice) - gravity_base_;
  }
  mass_base_ -= mass_per_length_.rowwise().sum();
  gravity_base_ -= gravity_per_length_.rowwise().sum();
  // Each entry depends on one cable's length (the EE's on all): sparse, for the per-step update.
  mass_per_length_sparse_ = mass_per_length_.sparseView(0.0, 0.0);
  gravity_per_length_sparse_ = gravity_per_length_.sparseView(0.0, 0.0);
  mass_per_length_sparse_.makeCompressed();
  gravity_per_length_sparse_.makeCompressed();
  L_ = ones;
  terms_lengths_ = Eigen::VectorXd::Constant(num_cables, NAN);
  gravity_.setZero(ndof);
  stiffness_ = pattern_;
  mass_ = pattern_;
  std::copy(mass_base_.data(), mass_base_.data() + mass_base_.size(), mass_.valuePtr());
  length_dependent_mass_.assign(mass_per_length_sparse_.innerIndexPtr(),
                                mass_per_length_sparse_.innerIndexPtr() + mass_per_length_sparse_.nonZeros());
  std::sort(length_dependent_mass_.begin(), length_dependent_mass_.end());
  length_dependent_mass_.erase(std::unique(length_dependent_mass_.begin(), length_dependent_mass_.end()),
                               length_dependent_mass_.end());
  product_.setZero(ndof);
  element_tension_.setZero(num_cables, n);
  chord_.setZero(n);
  scale_.setZero(n);
  chord_vector_.setZero(3 * n);
}

bool FeDynamics::mass_is_diagonal() const {
  return model_.robot().mass_model == MassModel::kLumped;
}

void FeDynamics::AssembleMass(const Eigen::VectorXd& L, Eigen::SparseMatrix<double>* mass) const {
  CDPM_DEMAND(mass->nonZeros() == pattern_.nonZeros());
  Eigen::Map<Eigen::VectorXd> values(mass->valuePtr(), mass->nonZeros());
  values = mass_base_;
  values.noalias() += mass_per_length_sparse_ * L;
}

void FeDynamics::UpdateLengthTerms(const Eigen::VectorXd& L) {
  // Bitwise comparison: the same lengths give the same terms, exactly.
  if (L == terms_lengths_) return;
  // AssembleMass's values, touching only the entries that depend on L (the others stay M_0's):
  // the same sums in the same order (column by column of the sparse M_i).
  double* m = mass_.valuePtr();
  for (int e : length_dependent_mass_) m[e] = mass_base_[e];
  for (int i = 0; i < mass_per_length_sparse_.outerSize(); ++i) {
    for (int p = mass_per_length_sparse_.outerIndexPtr()[i]; p < mass_per_length_sparse_.outerIndexPtr()[i + 1]; ++p) {
      m[mass_per_length_sparse_.innerIndexPtr()[p]] += mass_per_length_sparse_.valuePtr()[p] * L[i];
    }
  }
  gravity_ = gravity_base_;
  gravity_.noalias() += gravity_per_length_sparse_ * L;
  terms_lengths_ = L;
}

void FeDynamics::AddElementForces(const Eigen::VectorXd& x, const Eigen::VectorXd& L, Eigen::VectorXd* force) {
  // The element law of docs/model.md §2 (cable_element.h), per cable in passes without calls or
  // dependencies between elements, so that the square roots and divisions of different elements
  // overlap: T = (EA/l)(c − l) when taut (c = |x_b − x_a| > l), and T·(x_b − x_a)/c on the nodes.
  const int n = model_.elements_per_cable(), num_cables = model_.num_cables();
  CDPM_DEMAND(x.size() == model_.num_dofs() && (!force || force->size() == x.size()));
  const double* xd = x.data();
  double* fd = force ? force->data() : nullptr;
  double* tension = element_tension_.data();  // N × n, column-major
  double *chord = chord_.data(), *scale = scale_.data(), *d = chord_vector_.data();
  for (int i = 0; i < num_cables; ++i) {
    const double l = model_.ElementLength(L, i), ea_per_l = model_.axial_stiffness(i) / l;
    const double* anchor = model_.anchor(i).data();
    const std::array<int, 2>* dofs = element_dofs_.data() + i * n;
    for (int k = 0; k < n; ++k) {
      const double* xa = dofs[k][0] >= 0 ? xd + dofs[k][0] : anchor;
      const double* xb = xd + dofs[k][1];
      for (int c = 0; c < 3; ++c) d[3 * k + c] = xb[c] - xa[c];
      chord[k] = std::sqrt(d[3 * k] * d[3 * k] + d[3 * k + 1] * d[3 * k + 1] + d[3 * k + 2] * d[3 * k + 2]);
    }
    for (int k = 0; k < n; ++k) {
      const bool taut = chord[k] > l;  // NaN: slack, as the model's law
      const double t = taut ? ea_per_l * (chord[k] - l) : 0.0;
      tension[i + num_cables * k] = t;
      scale[k] = taut ? t / chord[k] : 0.0;
    }
    if (!fd) continue;
    for (int k = 0; k < n; ++k) {
      const int a = dofs[k][0], b = dofs[k][1];
      for (int c = 0; c < 3; ++c) {
        const double f = scale[k] * d[3 * k + c];
        if (a >= 0) fd[a + c] += f;
        fd[b + c] -= f;
      }
    }
  }
}

void FeDynamics::Assemble(const Eigen::VectorXd& x, const Eigen::VectorXd& L,
                          Eigen::VectorXd* force, Eigen::SparseMatrix<double>* stiffness,
                          const Eigen::VectorXd* velocity) {
  const int n = model_.elements_per_cable();
  if (force) {
    UpdateLengthTerms(L);
    *force = gravity_;
  }
  AddElementForces(x, L, force);
  const bool damp = force && velocity && beta_ > 0;
  if (!stiffness && !damp) return;
  double* kv = nullptr;
  if (stiffness) {
    CDPM_DEMAND(stiffness->nonZeros() == pattern_.nonZeros());
    stiffness->coeffs().setZero();
    kv = stiffness->valuePtr();
  }
  // The element tangents (the model's law): K itself, and −β K ẋ.
  for (int i = 0; i < model_.num_cables(); ++i) {
    const double l = model_.ElementLength(L, i), ea = model_.axial_stiffness(i);
    const Eigen::Vector3d& anchor = model_.anchor(i);
    for (int k = 1; k <= n; ++k) {
      // The element's nodes as FeModel::NodePosition gives them (the dofs kept from construction).
      const auto [a, b] = element_dofs_[i * n + k - 1];
      const CableElementState s = EvaluateCableElement(
          a >= 0 ? Eigen::Vector3d(x.segment<3>(a)) : anchor, x.segment<3>(b), l, ea);
      if (s.slack) continue;  // zero force, zero stiffness (the pattern keeps its zeros)
      if (damp) {
        // −β K ẋ: the element's K_e (ẋ_b − ẋ_a) acts like −(the elastic force on b).
        const Eigen::Vector3d dv = a >= 0 ? Eigen::Vector3d(velocity->segment<3>(b) - velocity->segment<3>(a))
                                          : Eigen::Vector3d(velocity->segment<3>(b));
        const Eigen::Vector3d f = beta_ * (s.stiffness * dv);
        if (a >= 0) force->segment<3>(a) += f;
        force->segment<3>(b) -= f;
      }
      if (kv) {
        const std::array<int, 36>& map = scatter_[i * n + k - 1];
        for (int e = 0; e < 9; ++e) {
          const double value = s.stiffness.data()[e];
          kv[map[e]] += value;  // bb
          if (map[9 + e] >= 0) {
            kv[map[9 + e]] += value;   // aa
            kv[map[18 + e]] -= value;  // ab
            kv[map[27 + e]] -= value;  // ba
          }
        }
      }
    }
  }
}

void FeDynamics::Evaluate(double t, const Eigen::VectorXd& x, const Eigen::VectorXd& v,
                          Eigen::VectorXd* f, Eigen::SparseMatrix<double>* stiffness,
                          Eigen::SparseMatrix<double>* damping) {
  lengths_->Lengths(t, &L_);
  const bool damped = has_damping();
  // F − β K ẋ element by element; K assembled only when asked for.
  Assemble(x, L_, f, stiffness, damped ? &v : nullptr);
  if (disturbance_ && f) f->tail<3>() += disturbance_->Force(t);
  if (!damped) {
    if (damping) damping->coeffs().setZero();
    return;
  }
  UpdateLengthTerms(L_);
  AddRayleighDamping(alpha_, beta_, mass_, v, f, stiffness, damping, &product_);
}

void FeDynamics::Mass(double t, Eigen::SparseMatrix<double>* mass) {
  lengths_->Lengths(t, &L_);
  UpdateLengthTerms(L_);
  CDPM_DEMAND(mass->nonZeros() == mass_.nonZeros());
  std::copy(mass_.valuePtr(), mass_.valuePtr() + mass_.nonZeros(), mass->valuePtr());
  if (disturbance_) {
    const double dm = disturbance_->MassChange(t);
    for (int index : ee_mass_index_) mass->valuePtr()[index] += dm;
  }
}

void FeDynamics::SetDisturbance(const EeDisturbance* disturbance) {
  disturbance_ = disturbance;
  const int ee = model_.num_dofs() - 3;
  for (int axis = 0; axis < 3; ++axis) {
    ee_mass_index_[axis] = PatternValueIndex(pattern_, ee + axis, ee + axis);
    CDPM_DEMAND(ee_mass_index_[axis] >= 0);
  }
}

}  // namespace cdpm::detail

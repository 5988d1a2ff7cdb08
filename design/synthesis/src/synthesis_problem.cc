#include "synthesis_problem.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>

#include "cdpm/runtime/demand.h"

namespace cdpm::detail {

int GainLayout::num_gains() const {
  const int N = num_cables;
  const int tension_block = structure == GainStructure::kFull ? N * N : N;
  return tension_block * (anchor_tension ? 2 : 1) + (ee_velocity ? velocity_rows * N : 0) + (leak_free ? N : 0);
}

namespace {

// Visits every free gain entry in the order of k (GainLayout): visit(row, column of K) for the
// stacked gain, then visit(i, -1) for the leak entries.
template <typename Visit>
void ForEachGain(const GainLayout& layout, Visit&& visit) {
  const int N = layout.num_cables;
  const int tension_blocks = layout.anchor_tension ? 2 : 1;
  for (int block = 0; block < tension_blocks; ++block) {
    const int column0 = block * N;
    for (int i = 0; i < N; ++i) {
      if (layout.structure == GainStructure::kFull) {
        for (int j = 0; j < N; ++j) visit(i, column0 + j);
      } else {
        visit(i, column0 + i);
      }
    }
  }
  if (layout.ee_velocity) {
    const int column0 = tension_blocks * N;
    for (int i = 0; i < N; ++i) {
      for (int a = 0; a < layout.velocity_rows; ++a) visit(i, column0 + a);
    }
  }
  if (layout.leak_free) {
    for (int i = 0; i < N; ++i) visit(i, -1);
  }
}

}  // namespace

void GainLayout::Unpack(const Eigen::VectorXd& k, Eigen::MatrixXd* K_T,
                        Eigen::VectorXd* K_L) const {
  const int N = num_cables;
  K_T->setZero(N, num_measurements());
  if (!leak_free) K_L->setConstant(N, leak_fixed);
  else K_L->resize(N);
  int p = 0;
  ForEachGain(*this, [&](int i, int j) {
    if (j >= 0) (*K_T)(i, j) = k(p++);
    else (*K_L)(i) = k(p++);
  });
}

Eigen::VectorXd GainLayout::Pack(const Eigen::MatrixXd& K_T, const Eigen::VectorXd& K_L) const {
  CDPM_DEMAND(K_T.rows() == num_cables && K_T.cols() == num_measurements());
  Eigen::VectorXd k(num_gains());
  int p = 0;
  ForEachGain(*this, [&](int i, int j) { k(p++) = j >= 0 ? K_T(i, j) : K_L(i); });
  return k;
}

void GainLayout::Gradient(const EigenvalueSensitivity& s, std::complex<double> w,
                          double* out) const {
  auto project = [&](std::complex<double> d) { return (std::conj(w) * d).real(); };
  int p = 0;
  ForEachGain(*this, [&](int i, int j) {
    out[p++] = project(j >= 0 ? s.dK_T(i, j) : s.dK_L(i));
  });
}

SynthesisProblem::SynthesisProblem(Spectrum* spectrum, GainLayout layout, ProblemSpec spec)
    : spectrum_(spectrum), layout_(layout), spec_(spec) {
  // Exactly one objective: the epigraph variable, the gain norm or the vibration energy.
  CDPM_DEMAND((spec_.epigraph != ProblemSpec::Epigraph::kNone) + spec_.minimise_norm +
                  (spec_.energy != nullptr) == 1);
  CDPM_DEMAND(spec_.energy_scale > 0.0);
  num_slots_ = kSlots;
  const bool damping = spec_.epigraph == ProblemSpec::Epigraph::kDamping ||
                       spec_.damping_floor.has_value();
  const bool decay =
      spec_.epigraph == ProblemSpec::Epigraph::kDecay || spec_.decay_floor.has_value();
  num_constraints_ = num_slots_ * (1 + (damping ? 1 : 0) + (decay ? 1 : 0));
}

int SynthesisProblem::num_variables() const {
  return layout_.num_gains() + (spec_.epigraph != ProblemSpec::Epigraph::kNone ? 1 : 0);
}

Eigen::VectorXd SynthesisProblem::lower() const {
  Eigen::VectorXd lower(num_variables());
  const int n_t = layout_.num_gains() - (layout_.leak_free ? layout_.num_cables : 0);
  lower.head(n_t).setConstant(-spec_.gain_bound);
  if (layout_.leak_free) lower.segment(n_t, layout_.num_cables).setConstant(spec_.leak_min);
  if (spec_.epigraph == ProblemSpec::Epigraph::kDamping) lower(num_variables() - 1) = -1.0;
  if (spec_.epigraph == ProblemSpec::Epigraph::kDecay) lower(num_variables() - 1) = -1e4;
  return lower;
}

Eigen::VectorXd SynthesisProblem::upper() const {
  Eigen::VectorXd upper(num_variables());
  const int n_t = layout_.num_gains() - (layout_.leak_free ? layout_.num_cables : 0);
  upper.head(n_t).setConstant(spec_.gain_bound);
  if (layout_.leak_free) upper.segment(n_t, layout_.num_cables).setConstant(spec_.leak_max);
  if (spec_.epigraph == ProblemSpec::Epigraph::kDamping) upper(num_variables() - 1) = 1.0;
  if (spec_.epigraph == ProblemSpec::Epigraph::kDecay) upper(num_variables() - 1) = 1e4;
  return upper;
}

namespace {

// Indices of modes sorted by key ascending (ties by index: deterministic).
template <typename Key>
std::vector<int> SortedBy(std::vector<int> indices, Key key) {
  std::stable_sort(indices.begin(), indices.end(), [&](int a, int b) { return key(a) < key(b); });
  return indices;
}

}  // namespace

bool SynthesisProblem::EpigraphStart(const Eigen::VectorXd& k, double* t) {
  layout_.Unpack(k, &K_T_, &K_L_);
  if (!spectrum_->Decompose(K_T_, K_L_)) return false;
  const bool damping = spec_.epigraph == ProblemSpec::Epigraph::kDamping;
  *t = damping ? 1.0 : 1e4;
  for (const SpectrumMode& mode : spectrum_->modes()) {
    if (mode.participation >= spec_.participation_min) {
      *t = std::min(*t, damping ? mode.damping : mode.decay);
    }
  }
  return true;
}

bool SynthesisProblem::Evaluate(const Eigen::VectorXd& x, double* f, Eigen::VectorXd* grad_f,
                                Eigen::VectorXd* c, Eigen::MatrixXd* jac_c) {
  const int n = num_variables();
  const int n_k = layout_.num_gains();
  // Values only (nlp.h): the derivatives go to scratch and the eigenvalue sensitivities, most of
  // their cost, are skipped.
  const bool derivatives = grad_f != nullptr && jac_c != nullptr;
  Eigen::VectorXd grad_scratch;
  Eigen::MatrixXd jac_scratch;
  if (!derivatives) {
    grad_f = &grad_scratch;
    jac_c = &jac_scratch;
  }
  const Eigen::VectorXd k = x.head(n_k);
  layout_.Unpack(k, &K_T_, &K_L_);
  if (!spectrum_->Decompose(K_T_, K_L_)) return false;
  const std::vector<SpectrumMode>& modes = spectrum_->modes();

  std::vector<int> all(modes.size()), ee;
  std::iota(all.begin(), all.end(), 0);
  for (int i : all) {
    if (modes[i].participation >= spec_.participation_min) ee.push_back(i);
  }
  struct Block {
    std::vector<int> slots;  // mode indices, at most num_slots_
    std::function<double(const SpectrumMode&)> value;           // the constraint c <= 0
    std::function<std::complex<double>(const SpectrumMode&)> weight;  // ∂c/∂Re λ + i ∂c/∂Im λ
    bool uses_t = false;
  };
  auto first_slots = [&](std::vector<int> sorted) {
    if (static_cast<int>(sorted.size()) > num_slots_) sorted.resize(num_slots_);
    return sorted;
  };
  const bool has_t = spec_.epigraph != ProblemSpec::Epigraph::kNone;
  const double t = has_t ? x(n - 1) : 0.0;
  auto damping_weight = [](const SpectrumMode& m) {
    // ζ = −a/|λ|: ∂ζ/∂a = −b²/|λ|³, ∂ζ/∂b = a b/|λ|³.
    const double a = m.eigenvalue.real(), b = m.eigenvalue.imag();
    const double r3 = std::pow(std::abs(m.eigenvalue), 3);
    return r3 > 0.0 ? std::complex<double>(-b * b / r3, a * b / r3) : 0.0;
  };
  std::vector<Block> blocks;
  if (spec_.epigraph == ProblemSpec::Epigraph::kDamping || spec_.damping_floor) {
    const double floor = spec_.damping_floor.value_or(0.0);
    const bool epi = spec_.epigraph == ProblemSpec::Epigraph::kDamping;
    blocks.push_back(
        {first_slots(SortedBy(ee, [&](int i) { return modes[i].damping; })),
         [=](const SpectrumMode& m) { return (epi ? t : floor) - m.damping; },
         [=](const SpectrumMode& m) { return -damping_weight(m); }, epi});
  }
  if (spec_.epigraph == ProblemSpec::Epigraph::kDecay || spec_.decay_floor) {
    const double floor = spec_.decay_floor.value_or(0.0);
    const bool epi = spec_.epigraph == ProblemSpec::Epigraph::kDecay;
    blocks.push_back({first_slots(SortedBy(ee, [&](int i) { return modes[i].decay; })),
                      [=](const SpectrumMode& m) { return (epi ? t : floor) - m.decay; },
                      [](const SpectrumMode&) { return std::complex<double>(1.0, 0.0); }, epi});
  }
  const double margin = spec_.stability_margin;
  blocks.push_back(
      {first_slots(SortedBy(all, [&](int i) { return modes[i].decay; })),  // largest Re λ first
       [=](const SpectrumMode& m) { return m.eigenvalue.real() + margin; },
       [](const SpectrumMode&) { return std::complex<double>(1.0, 0.0); }, false});

  std::vector<int> needed;
  for (const Block& block : blocks) needed.insert(needed.end(), block.slots.begin(), block.slots.end());
  std::sort(needed.begin(), needed.end());
  needed.erase(std::unique(needed.begin(), needed.end()), needed.end());
  if (derivatives) spectrum_->Sensitivities(needed, &sensitivities_);
  auto sensitivity_of = [&](int mode) -> const EigenvalueSensitivity& {
    return sensitivities_[std::lower_bound(needed.begin(), needed.end(), mode) - needed.begin()];
  };

  c->resize(num_constraints_);
  jac_c->setZero(num_constraints_, n);
  int row = 0;
  for (const Block& block : blocks) {
    for (int s = 0; s < num_slots_; ++s, ++row) {
      if (s >= static_cast<int>(block.slots.size())) {
        (*c)(row) = -1.0;  // empty slot: inactive
        continue;
      }
      const SpectrumMode& mode = modes[block.slots[s]];
      (*c)(row) = block.value(mode);
      if (!derivatives) continue;
      Eigen::RowVectorXd g(n_k);
      layout_.Gradient(sensitivity_of(block.slots[s]), block.weight(mode), g.data());
      jac_c->row(row).head(n_k) = g;
      if (block.uses_t) (*jac_c)(row, n - 1) = 1.0;
    }
  }
  grad_f->setZero(n);
  if (spec_.energy != nullptr) {
    if (!(spectrum_->spectral_abscissa() < 0.0)) return false;  // J is only defined when stable
    double j = 0.0;
    Eigen::MatrixXd dK_T;
    Eigen::VectorXd dK_L;
    if (!spec_.energy->Evaluate(K_T_, K_L_, &j, &dK_T, &dK_L)) return false;
    *f = j / spec_.energy_scale;
    grad_f->head(n_k) = layout_.Pack(dK_T, dK_L) / spec_.energy_scale;
    if (spec_.anchor_weight > 0.0 && spec_.anchor.size() == n_k) {
      const double scale2 = std::max(spec_.anchor.squaredNorm(), 1.0);
      const Eigen::VectorXd d = k - spec_.anchor;
      *f += 0.5 * spec_.anchor_weight * d.squaredNorm() / scale2;
      grad_f->head(n_k) += spec_.anchor_weight * d / scale2;
    }
  } else if (spec_.minimise_norm) {
    const double scale2 = spec_.norm_scale * spec_.norm_scale;
    *f = 0.5 * k.squaredNorm() / scale2;
    grad_f->head(n_k) = k / scale2;
  } else {
    *f = -t;
    (*grad_f)(n - 1) = -1.0;
  }
  return true;
}

}  // namespace cdpm::detail

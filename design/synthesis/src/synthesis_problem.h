#pragma once
// The gain-synthesis problem as an Nlp over x = [k; t] (k: free gain entries in the plant's
// normalised units, t: the epigraph variable when the goal is a max-min).
//
// Non-smoothness. min_k ζ_k(K) and max_k Re λ_k(K) are non-smooth where the minimising mode
// changes, and the EE mode set {π ≥ π_min} changes with K. The problem is written in epigraph
// form with a fixed number of constraint SLOTS per measure: slot m holds the m-th smallest ζ
// (or σ) among the EE modes, or the m-th largest Re λ among all modes, re-identified at every
// evaluation. Each slot is a continuous function of K (an order statistic); when two modes
// cross, both are in slots, so the optimiser sees both gradients (the standard treatment of
// max-min eigenvalue problems). What remains non-smooth: a mode entering or leaving the EE set
// (π crossing π_min) and coalescing eigenvalues (sensitivities blow up). Empty slots are
// constant inactive constraints (value −1, zero gradient).
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "cdpm/design/gains.h"
#include "energy_evaluator.h"
#include "nlp.h"
#include "spectrum.h"

namespace cdpm::detail {

// Which gain entries are free and how they map to (K, K_L), in the plant's units; K = [K_T, K_A,
// K_V] is the stacked N × m gain on the plant's measurements (first_order_plant.h). k holds K_T's
// free entries (row by row; the diagonal for kDiagonal), then K_A's (same structure), then K_V's
// (N × velocity_rows, always full, row by row), then K_L's.
struct GainLayout {
  int num_cables = 0;
  GainStructure structure = GainStructure::kFull;
  bool leak_free = false;    // K_L entries are variables (rate with leak_min < leak_max)
  double leak_fixed = 0.0;   // K_L,i otherwise
  bool anchor_tension = false;  // K_A block (N × N)
  bool ee_velocity = false;     // K_V block (N × velocity_rows)
  int velocity_rows = 3;        // 3: a point mass's velocity; 6: a platform's twist [v_G; ω]

  int num_measurements() const {
    return num_cables * (anchor_tension ? 2 : 1) + (ee_velocity ? velocity_rows : 0);
  }
  int num_gains() const;
  void Unpack(const Eigen::VectorXd& k, Eigen::MatrixXd* K_T, Eigen::VectorXd* K_L) const;
  Eigen::VectorXd Pack(const Eigen::MatrixXd& K_T, const Eigen::VectorXd& K_L) const;
  // d f/dk for a real function f of λ with df = Re(conj(w) dλ), w = ∂f/∂Re λ + i ∂f/∂Im λ.
  void Gradient(const EigenvalueSensitivity& s, std::complex<double> w, double* out) const;
};

struct ProblemSpec {
  enum class Epigraph { kNone, kDamping, kDecay };
  Epigraph epigraph = Epigraph::kNone;   // maximise t with t <= min ζ (or min σ) over EE modes
  std::optional<double> damping_floor;   // min ζ over EE modes >= floor
  std::optional<double> decay_floor;     // min σ over EE modes >= floor [1/s]
  double stability_margin = 1e-6;        // max Re λ <= −margin, all modes [1/s]
  bool minimise_norm = false;            // objective ½‖k‖² / norm_scale² (else −t)
  double norm_scale = 1.0;
  // Objective J(k) / energy_scale (min-vibration, energy_evaluator.h) when non-null; it must
  // realise the same plant as the spectrum. A point that is not strictly stable is not evaluable.
  EnergyEvaluator* energy = nullptr;
  double energy_scale = 1.0;
  // With the energy objective: + anchor_weight · ½‖k − anchor‖² / max(‖anchor‖, 1)² (the
  // min-vibration continuity term toward the warm start; empty anchor or weight 0: none).
  Eigen::VectorXd anchor;
  double anchor_weight = 0.0;
  double participation_min = 0.2;
  double gain_bound = 100.0;             // |k_T,ij| <= bound
  double leak_min = 0.0, leak_max = 0.0; // bounds of free K_L entries
};

class SynthesisProblem final : public Nlp {
 public:
  static constexpr int kSlots = 6;  // per measure

  SynthesisProblem(Spectrum* spectrum, GainLayout layout, ProblemSpec spec);

  int num_variables() const override;
  int num_constraints() const override { return num_constraints_; }
  Eigen::VectorXd lower() const override;
  Eigen::VectorXd upper() const override;
  bool Evaluate(const Eigen::VectorXd& x, double* f, Eigen::VectorXd* grad_f, Eigen::VectorXd* c,
                Eigen::MatrixXd* jac_c) override;

  // The epigraph variable's best start at k: min ζ (or min σ) over the EE modes at k.
  // Returns false if the spectrum cannot be evaluated at k.
  bool EpigraphStart(const Eigen::VectorXd& k, double* t);

  const GainLayout& layout() const { return layout_; }

 private:
  Spectrum* spectrum_;
  GainLayout layout_;
  ProblemSpec spec_;
  int num_slots_ = 0;
  int num_constraints_ = 0;
  Eigen::MatrixXd K_T_;
  Eigen::VectorXd K_L_;
  std::vector<EigenvalueSensitivity> sensitivities_;
};

}  // namespace cdpm::detail

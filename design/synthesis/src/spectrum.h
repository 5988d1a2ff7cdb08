#pragma once
// The optimiser's view of the closed-loop spectrum: decomposes A_cl(K) of a FirstOrderPlant,
// classifies the modes (EE participation) and gives first-order eigenvalue sensitivities
//   dλ_k = u_k dA v_k,  u_k = e_kᵀ V⁻¹ (the left eigenvector with u_k v_k = 1),
// exploiting that dA/dK only touches the command rows (rate) or is a rank-one product (length).
#include <complex>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "cdpm/design/actuator_model.h"
#include "cdpm/design/linear_model.h"
#include "first_order_plant.h"
#include "real_eigen_solver.h"

namespace cdpm::detail {

struct SpectrumMode {
  std::complex<double> eigenvalue;  // λ, Im λ >= 0 (conjugate pairs once)
  double damping = 0.0;             // ζ = −Re λ / |λ|
  double decay = 0.0;               // σ = −Re λ
  double participation = 0.0;       // EE participation π of the displacement part
  int column = 0;                   // column of the eigenvector in the decomposition
};

// dλ/dK for one mode, in the plant's units: dK_T N × m (the stacked gain on the plant's m
// measurements, first_order_plant.h), dK_L N (zero for length).
struct EigenvalueSensitivity {
  Eigen::MatrixXcd dK_T;
  Eigen::VectorXcd dK_L;
};

// EE participation (model.md §6) of a closed-loop mode with physical displacement part Δx and
// winch part ΔL (both [m]; empty for length). A mode that does not move the structure
// (‖Δx‖ <= 1e-9 ‖ΔL‖, e.g. the prestress mode ΔL ∈ ker B) has π = 0: its displacement part is
// rounding noise, whose π would be meaningless (1 for a model made of the EE alone).
double ModeParticipation(const LinearModel& model, const Eigen::Ref<const Eigen::VectorXcd>& displacement,
                         double winch_norm);

// How many leading columns of a plant's displacement map P the mode shapes Δx = P x_p need: below
// 128 columns, those up to the last nonzero one (a product over them equals P x_p bit for bit);
// otherwise all of them.
int DisplacementColumns(const Eigen::MatrixXd& displacement);

// The solution X of Aᵀ X = B for a square, invertible A: Eigen::PartialPivLU<MatrixXcd>(A)
// .transpose().solve(B) bit for bit, without the L1 norm it computes for rcond().
Eigen::MatrixXcd SolveTransposed(const Eigen::MatrixXcd& a, const Eigen::MatrixXcd& b);

// *out = P.leftCols(cols) v (P real, v: cols complex entries) with the values of Eigen's product
// for finite v, bit for bit, without a complex product per entry.
void ProductWithComplex(const Eigen::MatrixXd& P, Eigen::Index cols,
                        const std::complex<double>* v, Eigen::VectorXcd* out);

class Spectrum final {
 public:
  // model: only its participation weights and ee_dof are read; it must outlive *this.
  Spectrum(const LinearModel& model, FirstOrderPlant plant, const ActuatorModel& actuator);

  // Assembles and decomposes A_cl for K_T (N × m, the stacked gain), K_L (N) in the plant's units.
  // Cost: one dense real eigen-decomposition with eigenvectors of the closed-loop size, none when
  // K_T and K_L are bit for bit those of the last successful call (its results are kept: an
  // optimiser asks for the derivatives at a point whose values it already has).
  // Returns false if the closed loop does not exist (length: I + K_T D singular) or the
  // decomposition failed.
  bool Decompose(const Eigen::MatrixXd& K_T, const Eigen::VectorXd& K_L);

  const std::vector<SpectrumMode>& modes() const { return modes_; }
  double spectral_abscissa() const { return spectral_abscissa_; }
  const FirstOrderPlant& plant() const { return plant_; }
  int num_states() const { return num_states_; }
  int decompositions() const { return decompositions_; }  // decompositions computed so far

  // Sensitivities of the modes modes()[which[i]] at the last decomposition.
  // Cost: one complex LU of the eigenvector matrix, then O(n²) per mode.
  void Sensitivities(const std::vector<int>& which, std::vector<EigenvalueSensitivity>* out);

 private:
  const LinearModel& model_;
  FirstOrderPlant plant_;
  ActuatorModel actuator_;
  CommandRows rows_;
  int num_states_ = 0;
  // The leading columns of plant_.displacement that are not all zero (a modal plant's velocity
  // half is): the mode shapes are products over these alone.
  int displacement_cols_ = 0;
  Eigen::MatrixXd a_cl_;
  Eigen::VectorXd balance_;  // A_cl = S A_b S⁻¹, S = diag(balance_)
  Eigen::MatrixXd K_T_;
  Eigen::VectorXd K_L_;
  bool decomposed_ = false;  // K_T_, K_L_ are those of the current results
  RealEigenSolver solver_;
  Eigen::MatrixXcd vectors_;
  Eigen::VectorXcd displacement_;  // one mode's Δx, kept between modes and calls
  std::vector<SpectrumMode> modes_;
  double spectral_abscissa_ = 0.0;
  int decompositions_ = 0;
};

}  // namespace cdpm::detail

#pragma once
// Statics and massless inverse kinematics of a platform robot (docs/model.md §3, §9).
#include <Eigen/Core>
#include <string>
#include <vector>

#include "cdpm/design/platform_forces.h"
#include "cdpm/design/platform_model.h"

namespace cdpm {

struct PlatformEquilibriumOptions {
  // max |F_j| at the solution [N, and N m / max(1 m, max |b_i|) for the moments]; raised to
  // 16·max_i ulp(L_i)·EA_i/l_i where double precision cannot do better (model.md §9).
  double force_tolerance = 1e-9;
  int max_iterations = 100;  // Newton iterations
  PlatformWrench external;   // constant external wrench on the platform, e.g. d'Alembert terms
};

struct PlatformEquilibrium {
  PlatformState state;
  Eigen::VectorXd L;                   // unstressed lengths, N [m]
  Eigen::VectorXd tension_ee_end;      // last element (at the attachment) of every cable, N [N]
  Eigen::VectorXd tension_anchor_end;  // first element of every cable, N [N]
  PlatformWrench external;             // the external wrench it balances
  int iterations = 0;                  // Newton iterations
  double residual = 0.0;               // max |F_j| (moments scaled as in the options) [N]
  double tolerance = 0.0;              // the tolerance the residual met [N]
};

// The residual measure of the options: max |F_j| over the node and force rows, and over the
// moment rows divided by max(1 m, max_i |b_i|).
double PlatformResidual(const PlatformModel& model, const Eigen::VectorXd& force);

// Solves F(q, L) = 0 (platform_forces.h) by Newton on q ⊕ δ with a backtracking line search on
// |F|, from `initial` (its pose; its interior nodes are replaced by every cable's fixed-ends chain
// equilibrium, cable_chain.h, or the straight chord where the chain has no taut solution). Where
// Newton stops (a tangent made singular by slack elements, whose interior nodes then have no
// stiffness, or no decrease along its step) the cables are re-shaped so at the current pose and
// Newton goes on, at most 5 times (successful iterations are unchanged). Where that Newton fails
// (max_iterations, or a singular tangent or no decrease after the re-shapes: a start far from the
// solution, e.g. 0.3 m away on an 8-cable platform), the same start is followed by the Newton
// homotopy F(q) − (1 − λ) F(q_start) = 0 from λ = 0 to 1 (platform_equilibrium.cc); `iterations`
// then counts both. Throws InputError naming the cable and the element when an element is slack
// at the solution, or "static equilibrium (platform): no equilibrium found from the start pose p =
// (…) m, rotation vector (…) rad: Newton: <why>; the continuation …" when both fail. With every
// attachment at G (b_i = 0, the point-mass limit, refused in robot files) the rotation is neutral:
// K's rotational rows and columns vanish, and R stays as given.
PlatformEquilibrium SolvePlatformEquilibrium(const PlatformModel& model, const Eigen::VectorXd& L,
                                             const PlatformState& initial,
                                             const PlatformEquilibriumOptions& options = {});

// The structure matrix W (6 × N) at the pose (p, R): column i = [u_i; r_i × u_i],
// u_i = (A_i − a_i)/|A_i − a_i| the unit direction from the attachment towards the anchor,
// r_i = R b_i [-, m].
Eigen::MatrixXd PlatformStructureMatrix(const PlatformModel& model, const Eigen::Vector3d& position,
                                        const Eigen::Matrix3d& rotation);
// rank W with the moment rows scaled by 1/max(max_i |b_i|, 1e-300) and singular values below 1e-9
// of the largest counted as zero.
int PlatformStructureRank(const PlatformModel& model, const Eigen::MatrixXd& W);

// The platform's motion at the pose (inertial terms of the IK, model.md §9; world frame).
struct PlatformMotion {
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();          // a of G [m/s²]
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();      // ω [rad/s]
  Eigen::Vector3d angular_acceleration = Eigen::Vector3d::Zero();  // α [rad/s²]
};

// What a massless IK result satisfies, recomputed from the final FE equilibrium.
struct PlatformIkCertificate {
  std::string method = "massless";
  double position_error_m = 0.0;    // |G of the FE equilibrium − p| [m]
  double rotation_error_rad = 0.0;  // |rotation vector of R_desᵀ R| [rad]
  // Relative KKT residual of the criterion on the straight-line W: max(‖T − clamp(Wᵀλ)‖∞,
  // ‖W T − w‖∞ (moments scaled as W)) / max(‖T‖∞, ‖w‖∞) [-], T = the criterion's tensions.
  double kkt_residual_rel = 0.0;
  Eigen::VectorXd ik_tensions;      // N: the criterion's tensions on the straight lines [N]
  Eigen::VectorXi active;           // N: −1 at T_min, +1 at T_max, 0 free
  Eigen::VectorXd length_to_chord;  // N: L_i / |A_i − a_i| at the desired pose [-]
  // Sag IK only (platform_sag_ik.h); ik_tensions are then the equilibrium's EE-end tensions.
  Eigen::VectorXd lower_bounds;          // N: the criterion's lower bounds [N]
  std::vector<int> raised_lower_bounds;  // cables whose bound is raised above T_min (their weight)
  std::vector<int> cables_off_taut_branch;  // always empty for a returned sag result
  Eigen::VectorXd tension_slope;         // N: ∂T_ee,i/∂L_i with the pose held [N/m] (< 0: taut)
  int newton_iterations = 0;             // KKT Newton iterations over all steps
  int continuation_steps = 0;            // weight steps (1: solved at the full weight directly)
};

struct PlatformIkResult {
  PlatformEquilibrium equilibrium;  // the FE equilibrium under the lengths found
  PlatformIkCertificate certificate;
};

// The external wrench of the d'Alembert terms at (R, motion): (−m a, −(I α + ω × I ω)), I = R I_G Rᵀ.
PlatformWrench PlatformInertialWrench(const PlatformModel& model, const Eigen::Matrix3d& rotation,
                                      const PlatformMotion& motion);

// The seed's massless elastic IK for a pose (model.md §9): W T = [m (a − g⃗); I α + ω × I ω] with
// min Σ T² in [T_min, T_max] (wrench_tension_distribution.h), L_i = |A_i − a_i|/(1 + T_i/EA_i),
// then the FE equilibrium under these lengths from the pose, with the d'Alembert wrench. With cable
// mass that equilibrium is NOT at the pose (the cables' sag). Throws InputError
// "inverse kinematics: pose p = (x, y, z) m, rotation vector (…) rad is unreachable: <why>" for
// rank W < 6 or a pose outside the wrench-feasible workspace (naming the cable and the bound).
PlatformIkResult SolvePlatformMasslessIk(const PlatformModel& model, const Eigen::Vector3d& position,
                                         const Eigen::Matrix3d& rotation,
                                         const PlatformMotion& motion = {});

}  // namespace cdpm

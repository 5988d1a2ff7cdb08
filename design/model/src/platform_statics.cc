#include "cdpm/design/platform_statics.h"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "cdpm/design/cable_chain.h"
#include "cdpm/design/cable_element.h"
#include "cdpm/design/wrench_tension_distribution.h"
#include "cdpm/runtime/demand.h"
#include "cdpm/runtime/input_error.h"
#include "model_internal.h"
#include "platform_internal.h"

namespace cdpm {
namespace {

using detail::FormatNumber;
using detail::FormatVector;
using detail::MomentScale;
using detail::UnreachablePose;

// Every cable's interior nodes as its fixed-ends chain between the anchor and the attachment.
void ShapeCables(const PlatformModel& model, const Eigen::VectorXd& L, PlatformState* q) {
  const int n = model.elements_per_cable();
  if (n == 1) return;
  for (int i = 0; i < model.num_cables(); ++i) {
    const Eigen::Vector3d a = model.anchor(i), b = model.NodePosition(*q, i, n);
    const CableSpec spec{model.axial_stiffness(i), model.mass_per_length(i), n, model.gravity()};
    try {
      const CableChain chain = SolveCableChain(a, b, L[i], spec);
      for (int k = 1; k < n; ++k) q->nodes.segment<3>(model.NodeDof(i, k)) = chain.nodes.col(k);
    } catch (const InputError&) {
      for (int k = 1; k < n; ++k) q->nodes.segment<3>(model.NodeDof(i, k)) = a + (b - a) * double(k) / n;
    }
  }
}

}  // namespace

double PlatformResidual(const PlatformModel& model, const Eigen::VectorXd& force) {
  const int T = model.platform_dof() + 3;
  const double scale = std::max(1.0, MomentScale(model));
  return std::max(force.head(T).cwiseAbs().maxCoeff(), force.tail<3>().cwiseAbs().maxCoeff() / scale);
}

PlatformEquilibrium SolvePlatformEquilibrium(const PlatformModel& model, const Eigen::VectorXd& L,
                                             const PlatformState& initial,
                                             const PlatformEquilibriumOptions& options) {
  model.CheckLengths(L);
  CDPM_DEMAND(initial.nodes.size() == model.num_node_dofs());
  PlatformState q = initial;
  ShapeCables(model, L, &q);
  // model.md §9: a residual cannot go below about ulp(L)·EA/l.
  double tolerance = options.force_tolerance;
  for (int i = 0; i < model.num_cables(); ++i) {
    const double ulp = std::nextafter(L[i], std::numeric_limits<double>::infinity()) - L[i];
    tolerance = std::max(tolerance, 16.0 * ulp * model.axial_stiffness(i) / model.ElementLength(L, i));
  }
  const bool neutral_rotation = MomentScale(model) == 0.0;
  Eigen::VectorXd F, F_trial;
  Eigen::MatrixXd K;
  int iteration = 0, reshapes = 0;
  constexpr int kMaxReshapes = 5;
  ComputePlatformForces(model, q, L, &F, &K, options.external);
  double residual = PlatformResidual(model, F);
  while (!(residual <= tolerance)) {
    if (iteration >= options.max_iterations) {
      throw InputError("static equilibrium (platform): no convergence after " +
                       std::to_string(iteration) + " Newton iterations, residual " +
                       FormatNumber(residual) + " N (tolerance " + FormatNumber(tolerance) + " N)");
    }
    ++iteration;
    // Every attachment at G (the point-mass limit): the rotation has no stiffness and no
    // coupling (K's θ rows and columns are exactly zero), any R is an equilibrium: keep it.
    if (neutral_rotation) K.block<3, 3>(model.platform_dof() + 3, model.platform_dof() + 3).setIdentity();
    const Eigen::PartialPivLU<Eigen::MatrixXd> lu(K);
    if (!(lu.rcond() > 1e-15) && reshapes < kMaxReshapes) {
      // A singular tangent: interior nodes between slack elements carry their weight and no
      // stiffness (a step made them slack). Re-shape every cable as its chain between the anchor
      // and the current attachment, as at the start, and go on from there.
      ++reshapes;
      ShapeCables(model, L, &q);
      ComputePlatformForces(model, q, L, &F, &K, options.external);
      residual = PlatformResidual(model, F);
      continue;
    }
    if (!(lu.rcond() > 1e-15)) {
      throw InputError("static equilibrium (platform): singular tangent stiffness (reciprocal "
                       "condition " + FormatNumber(lu.rcond()) + ") at residual " +
                       FormatNumber(residual) + " N");
    }
    const Eigen::VectorXd step = lu.solve(F);  // F(q ⊕ δ) ≈ F − K δ
    const double merit = F.norm();
    double t = 1.0;
    bool accepted = false;
    PlatformState trial;
    for (int halving = 0; halving < 40; ++halving, t *= 0.5) {
      trial = model.Retract(q, t * step);
      ComputePlatformForces(model, trial, L, &F_trial, nullptr, options.external);
      if (F_trial.allFinite() && F_trial.norm() < (1.0 - 1e-4 * t) * merit) {
        accepted = true;
        break;
      }
    }
    if (!accepted && reshapes < kMaxReshapes) {
      // No decrease along Newton's step (a slack/taut kink on the way): re-shape the cables at the
      // current pose as above.
      ++reshapes;
      ShapeCables(model, L, &q);
      ComputePlatformForces(model, q, L, &F, &K, options.external);
      residual = PlatformResidual(model, F);
      continue;
    }
    if (!accepted) {
      throw InputError("static equilibrium (platform): the line search found no decrease at "
                       "residual " + FormatNumber(residual) + " N (tolerance " +
                       FormatNumber(tolerance) + " N)");
    }
    q = std::move(trial);
    ComputePlatformForces(model, q, L, &F, &K, options.external);
    residual = PlatformResidual(model, F);
  }
  const int n = model.elements_per_cable();
  for (int i = 0; i < model.num_cables(); ++i) {
    for (int k = 1; k <= n; ++k) {
      const CableElementForce s =
          EvaluateCableElementForce(model.NodePosition(q, i, k - 1), model.NodePosition(q, i, k),
                                    model.ElementLength(L, i), model.axial_stiffness(i));
      if (s.slack) {
        throw InputError("static equilibrium (platform): cable " + std::to_string(i) + " element " +
                         std::to_string(k) + " is slack at the solution (chord " +
                         FormatNumber(s.chord) + " m <= unstressed " +
                         FormatNumber(model.ElementLength(L, i)) + " m), residual " +
                         FormatNumber(residual) + " N");
      }
    }
  }
  PlatformEquilibrium eq;
  eq.state = std::move(q);
  eq.L = L;
  eq.tension_ee_end = PlatformEeEndTensions(model, eq.state, L);
  eq.tension_anchor_end = PlatformAnchorEndTensions(model, eq.state, L);
  eq.external = options.external;
  eq.iterations = iteration;
  eq.residual = residual;
  eq.tolerance = tolerance;
  return eq;
}

Eigen::MatrixXd PlatformStructureMatrix(const PlatformModel& model, const Eigen::Vector3d& p,
                                        const Eigen::Matrix3d& R) {
  Eigen::MatrixXd W(6, model.num_cables());
  for (int i = 0; i < model.num_cables(); ++i) {
    const Eigen::Vector3d r = R * model.platform().attachments[i];
    const Eigen::Vector3d d = model.anchor(i) - (p + r);
    const Eigen::Vector3d u = d / d.norm();
    W.col(i) << u, r.cross(u);
  }
  return W;
}

int PlatformStructureRank(const PlatformModel& model, const Eigen::MatrixXd& W) {
  Eigen::MatrixXd scaled = W;
  scaled.bottomRows<3>() /= std::max(MomentScale(model), 1e-300);
  if (!scaled.allFinite()) return 0;
  const Eigen::VectorXd sigma = Eigen::JacobiSVD<Eigen::MatrixXd>(scaled).singularValues();
  int rank = 0;
  for (int k = 0; k < sigma.size(); ++k) rank += sigma[k] > 1e-9 * sigma[0] ? 1 : 0;
  return rank;
}

PlatformWrench PlatformInertialWrench(const PlatformModel& model, const Eigen::Matrix3d& R,
                                      const PlatformMotion& motion) {
  const Eigen::Matrix3d I = model.WorldInertia(R);
  PlatformWrench w;
  w.force = -model.platform_mass() * motion.acceleration;
  w.moment = -(I * motion.angular_acceleration + motion.angular_velocity.cross(I * motion.angular_velocity));
  return w;
}

namespace detail {

double MomentScale(const PlatformModel& model) {
  double rho = 0.0;
  for (const auto& b : model.platform().attachments) rho = std::max(rho, b.norm());
  return rho;
}

std::string PoseText(const Eigen::Vector3d& p, const Eigen::Matrix3d& R) {
  return "pose p = " + FormatVector(p) + " m, rotation vector " + FormatVector(RotationVector(R)) + " rad";
}

void UnreachablePose(const Eigen::Vector3d& p, const Eigen::Matrix3d& R,
                                  const std::string& why) {
  throw InputError("inverse kinematics: " + PoseText(p, R) + " is unreachable: " + why);
}

MasslessPoseTensions SolveMasslessPoseTensions(const PlatformModel& model, const Eigen::Vector3d& p,
                                               const Eigen::Matrix3d& R, const PlatformMotion& motion,
                                               bool allow_point_mass_limit) {
  const RobotDescription& robot = model.robot();
  const int N = model.num_cables();
  MasslessPoseTensions out;
  out.W = PlatformStructureMatrix(model, p, R);
  const double rho = MomentScale(model);
  if (!(allow_point_mass_limit && rho == 0.0)) {
    const int rank = PlatformStructureRank(model, out.W);
    if (rank < 6) {
      UnreachablePose(p, R, "the structure matrix W has rank " + std::to_string(rank) +
                                " < 6 there (docs/model.md §9)");
    }
  }
  // W T = [m (a − g⃗); I α + ω × I ω], moment rows scaled by 1/ρ like W.
  const double scale = rho > 0 ? rho : 1.0;
  const PlatformWrench inertial = PlatformInertialWrench(model, R, motion);
  out.w.resize(6);
  out.w << -inertial.force + Eigen::Vector3d(0.0, 0.0, model.platform_mass() * model.gravity()),
      -inertial.moment / scale;
  out.W.bottomRows<3>() /= scale;
  const Eigen::VectorXd lo = Eigen::VectorXd::Constant(N, robot.tension_min);
  const Eigen::VectorXd hi = Eigen::VectorXd::Constant(N, robot.tension_max);
  if (rho > 0) {
    out.distribution = DistributeWrenchTensions(out.W, out.w, lo, hi);
  } else {  // the point-mass limit: the moment rows are zero, the force rows are the problem
    out.distribution = DistributeWrenchTensions(out.W.topRows<3>(), out.w.head<3>(), lo, hi);
    out.distribution.multiplier.conservativeResizeLike(Eigen::VectorXd::Zero(6));
  }
  out.chord.resize(N);
  out.L.resize(N);
  for (int i = 0; i < N; ++i) {
    out.chord[i] = (model.anchor(i) - (p + R * model.platform().attachments[i])).norm();
    out.L[i] = out.chord[i] / (1.0 + out.distribution.tensions[i] / model.axial_stiffness(i));
  }
  return out;
}

}  // namespace detail

PlatformIkResult SolvePlatformMasslessIk(const PlatformModel& model, const Eigen::Vector3d& p,
                                         const Eigen::Matrix3d& R, const PlatformMotion& motion) {
  const RobotDescription& robot = model.robot();
  const detail::MasslessPoseTensions m = detail::SolveMasslessPoseTensions(model, p, R, motion, false);
  const WrenchTensionDistribution& td = m.distribution;
  if (td.status != TensionStatus::kOptimal) {
    UnreachablePose(p, R, "outside the wrench-feasible workspace: " + td.message);
  }
  PlatformIkResult result;
  result.certificate.length_to_chord = m.L.cwiseQuotient(m.chord);
  PlatformEquilibriumOptions options;
  options.external = PlatformInertialWrench(model, R, motion);
  result.equilibrium = SolvePlatformEquilibrium(model, m.L, model.StraightState(p, R), options);
  const PlatformState& q = result.equilibrium.state;
  PlatformIkCertificate& cert = result.certificate;
  cert.position_error_m = (q.position - p).norm();
  cert.rotation_error_rad = RotationVector(R.transpose() * q.rotation).norm();
  cert.ik_tensions = td.tensions;
  cert.active = td.active;
  const Eigen::VectorXd clamped =
      (m.W.transpose() * td.multiplier).cwiseMax(robot.tension_min).cwiseMin(robot.tension_max);
  const double kkt = std::max((td.tensions - clamped).cwiseAbs().maxCoeff(),
                              (m.W * td.tensions - m.w).cwiseAbs().maxCoeff());
  cert.kkt_residual_rel = kkt / std::max(td.tensions.cwiseAbs().maxCoeff(), m.w.cwiseAbs().maxCoeff());
  return result;
}

}  // namespace cdpm

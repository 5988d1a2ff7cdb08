#include "cdpm/design/platform_statics.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <string>

#include "cdpm/design/wrench_tension_distribution.h"
#include "cdpm/runtime/demand.h"
#include "cdpm/runtime/input_error.h"
#include "model_internal.h"
#include "platform_internal.h"

namespace cdpm {

using detail::FormatVector;
using detail::MomentScale;
using detail::UnreachablePose;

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

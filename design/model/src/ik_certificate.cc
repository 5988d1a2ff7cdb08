// The certificate of an IK result (ik_certificate.h).
#include "ik_certificate.h"

#include <Eigen/Dense>
#include <algorithm>
#include <limits>

#include "cdpm/design/tension_distribution.h"
#include "model_internal.h"
#include "sag_kkt_solver.h"

namespace cdpm::detail {


IkCertificate Certify(const FeModel& model, const Eigen::Vector3d& p, IkMethod method,
                      const Equilibrium& eq, const Eigen::Matrix3Xd& W, const Eigen::Vector3d& w,
                      const Eigen::VectorXd& T, const Eigen::Vector3d& lambda,
                      const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) {
  const int N = model.num_cables();
  IkCertificate cert;
  cert.method = method == IkMethod::kMassless ? "massless" : "sag-kkt-newton";
  const Eigen::Vector3d ee = eq.ee_position();
  cert.ee_error_m = (ee - p).norm();
  Eigen::VectorXd natural(N);
  cert.active = Eigen::VectorXi::Zero(N);
  for (int i = 0; i < N; ++i) {
    natural[i] = T[i] - std::clamp(W.col(i).dot(lambda), lo[i], hi[i]);
    const double tol = TensionBoundTolerance(lo[i], hi[i]);
    cert.active[i] = T[i] <= lo[i] + tol ? -1 : (T[i] >= hi[i] - tol ? 1 : 0);
  }
  const double scale = std::max({T.cwiseAbs().maxCoeff(), w.cwiseAbs().maxCoeff(), 1e-300});
  cert.kkt_residual_rel = std::max(natural.cwiseAbs().maxCoeff(), (W * T - w).cwiseAbs().maxCoeff()) / scale;
  cert.length_to_chord.resize(N);
  cert.tension_slope.resize(N);
  cert.drop_below_ee_m.resize(N);
  const int n = model.elements_per_cable();
  for (int i = 0; i < N; ++i) {
    cert.length_to_chord[i] = eq.L[i] / (model.anchor(i) - ee).norm();
    CableState state;
    const bool ok = EvaluateCable(model.anchor(i), ee, eq.L[i], detail::CableSpecOf(model, i), nullptr, &state);
    cert.tension_slope[i] = ok ? state.slope : std::numeric_limits<double>::quiet_NaN();
    if (!(cert.tension_slope[i] < 0)) cert.hanging_cables.push_back(i);
    if (ok && state.below_end) cert.cables_below_ee_end.push_back(i);
    double lowest = ee.z();
    for (int k = 1; k < n; ++k) lowest = std::min(lowest, model.NodePosition(eq.x, i, k).z());
    cert.drop_below_ee_m[i] = ee.z() - lowest;
  }
  cert.anchor_end_min_n = eq.tension_anchor_end.size() ? eq.tension_anchor_end.minCoeff() : 0.0;
  for (int i = 0; i < eq.tension_anchor_end.size(); ++i) {
    const double tmin = model.robot().tension_min, tmax = model.robot().tension_max;
    if (eq.tension_anchor_end[i] < tmin - TensionBoundTolerance(tmin, tmax)) cert.anchor_end_below_min.push_back(i);
  }
  cert.lower_bounds = lo;
  return cert;
}

IkCertificate CertifySag(const FeModel& model, const Eigen::Vector3d& p, const Equilibrium& eq,
                         const Eigen::Vector3d& load, const Eigen::VectorXd& lo,
                         const Eigen::VectorXd& hi, Eigen::Vector3d* lambda) {
  const int N = model.num_cables(), n = model.elements_per_cable();
  Eigen::Matrix3Xd W(3, N);
  for (int i = 0; i < N; ++i) W.col(i) = (model.NodePosition(eq.x, i, n - 1) - eq.ee_position()).normalized();
  const Eigen::Vector3d w =
      load + (detail::EeNodeWeight(model, eq.L) - model.robot().ee_mass * model.gravity()) *
                 Eigen::Vector3d::UnitZ();
  const TensionDistribution d = DistributeTensions(W, w, lo, hi);
  *lambda = d.multiplier;
  IkCertificate cert = Certify(model, p, IkMethod::kSag, eq, W, w, eq.tension_ee_end, *lambda, lo, hi);
  cert.lower_bounds = lo;
  return cert;
}

}  // namespace cdpm::detail

// The waypoint spline of Trajectory::Waypoints (docs/trajectory-format.md, "waypoints"): a C²
// cubic spline per coordinate, clamped, natural or periodic; with the "rest" end condition its
// first and last segments are quartics so that it starts and stops with zero velocity and
// acceleration (C² across the rest before and after).
#include <Eigen/LU>
#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include "trajectory_curve.h"

namespace cdpm::detail {
namespace {

using nlohmann::json;

// Cubic spline per coordinate through (t_k, p_k), from the knot second derivatives M_k (the
// classical moment form, e.g. de Boor, "A Practical Guide to Splines", ch. IV).
class SplineCurve final : public TrajectoryCurve {
 public:
  SplineCurve(std::string name, std::vector<double> times, std::vector<Eigen::Vector3d> points,
              SplineEnd end)
      : TrajectoryCurve(std::move(name), times.back(), end == SplineEnd::kPeriodic),
        times_(std::move(times)), points_(std::move(points)), end_(end) {
    const int segments = static_cast<int>(times_.size()) - 1;
    const Eigen::MatrixXd moments = SolveMoments();  // (segments + 1) × 3
    coefficients_.resize(segments);
    for (int i = 0; i < segments; ++i) {
      const double h = times_[i + 1] - times_[i];
      const Eigen::Vector3d m0 = moments.row(i).transpose(), m1 = moments.row(i + 1).transpose();
      Eigen::Matrix<double, 3, 4>& c = coefficients_[i];
      c.col(0) = points_[i];
      c.col(1) = (points_[i + 1] - points_[i]) / h - h * (2.0 * m0 + m1) / 6.0;
      c.col(2) = 0.5 * m0;
      c.col(3) = (m1 - m0) / (6.0 * h);
    }
    if (end_ == SplineEnd::kRest) BuildRestEnds(moments);
  }

  TrajectoryPoint EvaluateInside(double t) const override {
    const auto it = std::upper_bound(times_.begin(), times_.end(), t);
    const int last = static_cast<int>(coefficients_.size()) - 1;
    const int i = std::clamp(static_cast<int>(it - times_.begin()) - 1, 0, last);
    if (end_ == SplineEnd::kRest && (i == 0 || i == last)) return (i == 0 ? first_ : last_).Evaluate(t);
    const double u = t - times_[i];
    const Eigen::Matrix<double, 3, 4>& c = coefficients_[i];
    TrajectoryPoint point;
    point.position = c.col(0) + u * (c.col(1) + u * (c.col(2) + u * c.col(3)));
    point.velocity = c.col(1) + u * (2.0 * c.col(2) + 3.0 * u * c.col(3));
    point.acceleration = 2.0 * c.col(2) + 6.0 * u * c.col(3);
    return point;
  }

  json Fields() const override {
    json waypoints = json::array();
    for (std::size_t k = 0; k < times_.size(); ++k) {
      waypoints.push_back({{"t", times_[k]}, {"p", Vector3Json(points_[k])}});
    }
    return {{"type", "waypoints"}, {"end_condition", SplineEndName(end_)},
            {"waypoints", std::move(waypoints)}};
  }

 private:
  // Continuity of ṗ at the knots: h_{k−1} M_{k−1} + 2 (h_{k−1} + h_k) M_k + h_k M_{k+1}
  //   = 6 [(p_{k+1} − p_k)/h_k − (p_k − p_{k−1})/h_{k−1}], closed by the end condition.
  Eigen::MatrixXd SolveMoments() const {
    const int m = static_cast<int>(times_.size()) - 1;  // segments
    const bool periodic = end_ == SplineEnd::kPeriodic;
    const int unknowns = periodic ? m : m + 1;  // periodic: M_m = M_0
    auto h = [&](int k) { return times_[k + 1] - times_[k]; };
    auto slope = [&](int k) -> Eigen::RowVector3d { return (points_[k + 1] - points_[k]).transpose() / h(k); };
    // The bands (sub, diag, sup); periodic rows wrap, their corner entries are h_{m−1}.
    std::vector<double> sub(unknowns, 0.0), diag(unknowns, 0.0), sup(unknowns, 0.0);
    Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(unknowns, 3);
    for (int k = 1; k < m; ++k) {
      sub[k] = h(k - 1);
      diag[k] = 2.0 * (h(k - 1) + h(k));
      sup[k] = h(k);
      rhs.row(k) = 6.0 * (slope(k) - slope(k - 1));
    }
    if (periodic) {  // the knot t_0 ≡ t_m, between segments m−1 and 0
      diag[0] = 2.0 * (h(m - 1) + h(0));
      sup[0] = h(0);
      rhs.row(0) = 6.0 * (slope(0) - slope(m - 1));
    } else if (end_ == SplineEnd::kNatural || end_ == SplineEnd::kRest) {  // rest: M_0 = M_m = 0 too
      diag[0] = 1.0;
      diag[m] = 1.0;
    } else {  // clamped, zero end velocities: ṗ(t_0) = slope_0 − h_0 (2 M_0 + M_1)/6 = 0, ...
      diag[0] = 2.0 * h(0);
      sup[0] = h(0);
      rhs.row(0) = 6.0 * slope(0);
      sub[m] = h(m - 1);
      diag[m] = 2.0 * h(m - 1);
      rhs.row(m) = -6.0 * slope(m - 1);
    }
    if (end_ == SplineEnd::kRest) RestEndRows(h, slope, &sub, &diag, &sup, &rhs);
    Eigen::Matrix2d a;  // periodic, m = 2: rows 0 and 1 of the wrapped system, entries summed
    if (periodic && m == 2) a << diag[0], h(1) + h(0), h(0) + h(1), diag[1];
    // O(n) in time and memory (thousands of waypoints): the system is tridiagonal, cyclic when
    // periodic, and diagonally dominant for increasing times, so elimination needs no pivoting.
    Eigen::MatrixXd moments(m + 1, 3);
    if (periodic && m == 2) {
      // Both neighbours of a knot are the other unknown: a dense 2 × 2 system.
      moments.topRows(2) = a.inverse() * rhs;
    } else if (periodic) {
      moments.topRows(m) = SolveCyclicTridiagonal(sub, diag, sup, h(m - 1), rhs);
    } else {
      moments = SolveTridiagonal(sub, diag, sup, rhs);
    }
    if (periodic) moments.row(m) = moments.row(0);
    return moments;
  }

  // Thomas algorithm for sub[k] x[k−1] + diag[k] x[k] + sup[k] x[k+1] = rhs[k] (sub[0], sup[n−1]
  // unused), three right-hand sides at once.
  static Eigen::MatrixXd SolveTridiagonal(const std::vector<double>& sub, const std::vector<double>& diag,
                                          const std::vector<double>& sup, Eigen::MatrixXd rhs) {
    const int n = static_cast<int>(diag.size());
    std::vector<double> c(n);
    double pivot = diag[0];
    c[0] = n > 1 ? sup[0] / pivot : 0.0;
    rhs.row(0) /= pivot;
    for (int k = 1; k < n; ++k) {
      pivot = diag[k] - sub[k] * c[k - 1];
      c[k] = k + 1 < n ? sup[k] / pivot : 0.0;
      rhs.row(k) = (rhs.row(k) - sub[k] * rhs.row(k - 1)) / pivot;
    }
    for (int k = n - 2; k >= 0; --k) rhs.row(k) -= c[k] * rhs.row(k + 1);
    return rhs;
  }

  // The same with the corner entries A(0, n−1) = A(n−1, 0) = corner (Sherman–Morrison, as in
  // Press et al., "Numerical Recipes", §2.7), n >= 3.
  static Eigen::MatrixXd SolveCyclicTridiagonal(const std::vector<double>& sub, std::vector<double> diag,
                                                const std::vector<double>& sup, double corner,
                                                const Eigen::MatrixXd& rhs) {
    const int n = static_cast<int>(diag.size());
    const double gamma = -diag[0];
    diag[0] -= gamma;
    diag[n - 1] -= corner * corner / gamma;
    const Eigen::MatrixXd x = SolveTridiagonal(sub, diag, sup, rhs);
    Eigen::MatrixXd u = Eigen::MatrixXd::Zero(n, 1);
    u(0, 0) = gamma;
    u(n - 1, 0) = corner;
    const Eigen::MatrixXd z = SolveTridiagonal(sub, diag, sup, u);
    const double denominator = 1.0 + z(0, 0) + corner * z(n - 1, 0) / gamma;
    Eigen::MatrixXd result = x;
    for (int j = 0; j < 3; ++j) {
      const double factor = (x(0, j) + corner * x(n - 1, j) / gamma) / denominator;
      result.col(j) -= factor * z.col(0);
    }
    return result;
  }

  // kRest: the first and last segments are quartics p = p_e + a w³ + b w⁴ in the distance w from
  // the end (ṗ = p̈ = 0 there), with p̈ = M at the inner knot. Their slope at the inner knot,
  // 2δ ± M h/6 (δ the segment's chord slope), replaces the cubic's δ ± h (M_e + 2M)/6 in the
  // ṗ-continuity rows 1 and m−1: 6× each side's constant is 12δ instead of 6δ, its M coefficient
  // h instead of 2h, and M_e (= 0) drops out.
  template <typename H, typename Slope>
  void RestEndRows(const H& h, const Slope& slope, std::vector<double>* sub, std::vector<double>* diag,
                   std::vector<double>* sup, Eigen::MatrixXd* rhs) const {
    const int m = static_cast<int>(times_.size()) - 1;
    if (m < 2) return;  // one segment: the quintic, no inner knot
    // Row 1 (left side the first quartic) and row m−1 (right side the last quartic).
    const double left0 = m == 2 ? 1.0 : 2.0;  // the right side of row 1 is a cubic unless m = 2
    (*sub)[1] = 0.0;
    (*diag)[1] = h(0) + left0 * h(1);
    (*sup)[1] = m == 2 ? 0.0 : h(1);
    rhs->row(1) = (m == 2 ? 12.0 : 6.0) * slope(1) - 12.0 * slope(0);
    if (m == 2) return;
    (*sub)[m - 1] = h(m - 2);
    (*diag)[m - 1] = 2.0 * h(m - 2) + h(m - 1);
    (*sup)[m - 1] = 0.0;
    rhs->row(m - 1) = 12.0 * slope(m - 1) - 6.0 * slope(m - 2);
  }

  // A polynomial of degree <= 5 in w = sign·(t − origin) [s], per coordinate (columns w⁰ … w⁵).
  struct EndPiece {
    Eigen::Matrix<double, 3, 6> c = Eigen::Matrix<double, 3, 6>::Zero();
    double origin = 0.0, sign = 1.0;
    TrajectoryPoint Evaluate(double t) const {
      const double w = sign * (t - origin);
      TrajectoryPoint point;
      for (int j = 5; j >= 0; --j) point.position = point.position * w + c.col(j);
      for (int j = 5; j >= 1; --j) point.velocity = point.velocity * w + j * c.col(j);
      for (int j = 5; j >= 2; --j) point.acceleration = point.acceleration * w + j * (j - 1) * c.col(j);
      point.velocity *= sign;
      return point;
    }
  };

  // The rest ends from the moments: quartics, or with two waypoints the quintic rest-to-rest law
  // 10τ³ − 15τ⁴ + 6τ⁵ of a line (zero velocity and acceleration at both ends).
  void BuildRestEnds(const Eigen::MatrixXd& moments) {
    const int m = static_cast<int>(times_.size()) - 1;
    const double h0 = times_[1] - times_[0];
    if (m == 1) {
      const Eigen::Vector3d delta = points_[1] - points_[0];
      first_.origin = times_[0];
      first_.c.col(0) = points_[0];
      first_.c.col(3) = 10.0 * delta / (h0 * h0 * h0);
      first_.c.col(4) = -15.0 * delta / (h0 * h0 * h0 * h0);
      first_.c.col(5) = 6.0 * delta / (h0 * h0 * h0 * h0 * h0);
      last_ = first_;
      return;
    }
    // p = p_e + a w³ + b w⁴, p(h) = p_e + Δ, p̈(h) = M: b h⁴ = M h²/6 − Δ, a h³ = 2Δ − M h²/6.
    const auto quartic = [](const Eigen::Vector3d& end, const Eigen::Vector3d& inner, const Eigen::Vector3d& M,
                            double h, double origin, double sign) {
      EndPiece piece;
      const Eigen::Vector3d delta = inner - end;
      piece.origin = origin;
      piece.sign = sign;
      piece.c.col(0) = end;
      piece.c.col(3) = (2.0 * delta - M * h * h / 6.0) / (h * h * h);
      piece.c.col(4) = (M * h * h / 6.0 - delta) / (h * h * h * h);
      return piece;
    };
    first_ = quartic(points_[0], points_[1], moments.row(1).transpose(), h0, times_[0], 1.0);
    last_ = quartic(points_[m], points_[m - 1], moments.row(m - 1).transpose(), times_[m] - times_[m - 1],
                    times_[m], -1.0);
  }

  std::vector<double> times_;
  std::vector<Eigen::Vector3d> points_;
  SplineEnd end_;
  std::vector<Eigen::Matrix<double, 3, 4>> coefficients_;  // columns: u⁰ … u³, u = t − t_k
  EndPiece first_, last_;  // kRest only: the first and last segments
};

}  // namespace

std::shared_ptr<const TrajectoryCurve> MakeSplineCurve(std::string name, std::vector<double> times,
                                                       std::vector<Eigen::Vector3d> points, SplineEnd end) {
  return std::make_shared<SplineCurve>(std::move(name), std::move(times), std::move(points), end);
}

}  // namespace cdpm::detail

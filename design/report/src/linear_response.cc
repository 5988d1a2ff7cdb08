#include "linear_response.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <unsupported/Eigen/MatrixFunctions>

#include "cdpm/design/scenario_study.h"

namespace cdpm::detail {

void LinearResponse(const Eigen::MatrixXd& F, const Eigen::VectorXd& s0, int ee_dof, double h, int steps,
                    Eigen::Ref<Eigen::Vector3d> rms, Eigen::Ref<Eigen::Vector3d> peak,
                    Eigen::Ref<Eigen::Vector3d> settling, int rms_from_step) {
  const Eigen::MatrixXd step = (F * h).exp();
  std::vector<double> time(steps + 1);
  std::vector<std::vector<double>> e(3, std::vector<double>(steps + 1));
  Eigen::VectorXd s = s0, next(s0.size());
  for (int k = 0; k <= steps; ++k) {
    time[k] = k * h;
    for (int a = 0; a < 3; ++a) e[a][k] = 1000.0 * s[ee_dof + a];
    next.noalias() = step * s;
    s.swap(next);
  }
  const int first = std::clamp(rms_from_step, 0, steps);
  double largest = 0.0;
  for (int a = 0; a < 3; ++a) {
    double sum = 0.0, p = 0.0;
    for (int k = 0; k <= steps; ++k) {
      if (k >= first) sum += e[a][k] * e[a][k];
      p = std::max(p, std::abs(e[a][k]));
    }
    rms[a] = std::sqrt(sum / (steps + 1 - first));
    peak[a] = p;
    largest = std::max(largest, p);
  }
  for (int a = 0; a < 3; ++a) settling[a] = peak[a] <= 1e-6 * largest ? 0.0 : SettlingTime(time, e[a]);
}

}  // namespace cdpm::detail

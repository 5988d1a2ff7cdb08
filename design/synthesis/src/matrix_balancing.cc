#include "matrix_balancing.h"

#include <cmath>

namespace cdpm::detail {

void Balance(Eigen::MatrixXd* a, Eigen::VectorXd* scale) {
  const int n = static_cast<int>(a->rows());
  scale->setOnes(n);
  for (bool converged = false; !converged;) {
    converged = true;
    for (int i = 0; i < n; ++i) {
      const double c = a->col(i).cwiseAbs().sum() - std::abs((*a)(i, i));
      const double r = a->row(i).cwiseAbs().sum() - std::abs((*a)(i, i));
      if (c == 0.0 || r == 0.0) continue;
      double f = 1.0, cf = c, rf = r;
      while (cf < rf / 2) {
        f *= 2;
        cf *= 2;
        rf /= 2;
      }
      while (cf >= rf * 2) {
        f /= 2;
        cf /= 2;
        rf *= 2;
      }
      if (cf + rf < 0.95 * (c + r)) {
        converged = false;
        (*scale)(i) *= f;
        a->row(i) /= f;
        a->col(i) *= f;
      }
    }
  }
}

}  // namespace cdpm::detail

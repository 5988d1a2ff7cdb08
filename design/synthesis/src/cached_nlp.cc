#include "nlp.h"

#include <cmath>

namespace cdpm::detail {

CachedNlp::CachedNlp(Nlp* nlp, double constraint_tolerance)
    : nlp_(nlp), constraint_tolerance_(constraint_tolerance) {}

bool CachedNlp::At(const Eigen::VectorXd& x) {
  if (x_.size() == x.size() && x_ == x) return valid_;
  x_ = x;
  ++evaluations_;
  valid_ = nlp_->Evaluate(x, &f_, &grad_f_, &c_, &jac_c_) && std::isfinite(f_) &&
           grad_f_.allFinite() && c_.allFinite() && jac_c_.allFinite();
  if (valid_ && (c_.size() == 0 || c_.maxCoeff() <= constraint_tolerance_) &&
      (best_x_.size() == 0 || f_ < best_f_)) {
    best_x_ = x;
    best_f_ = f_;
  }
  return valid_;
}

}  // namespace cdpm::detail

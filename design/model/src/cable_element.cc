#include "cdpm/design/cable_element.h"

#include "cdpm/runtime/demand.h"

namespace cdpm {

CableElementState EvaluateCableElement(const Eigen::Vector3d& x_a, const Eigen::Vector3d& x_b,
                                       double l, double ea) {
  CDPM_DEMAND(l > 0 && ea > 0);
  CableElementState s;
  const Eigen::Vector3d d = x_b - x_a;
  s.chord = d.norm();
  s.direction = s.chord > 0 ? Eigen::Vector3d(d / s.chord) : Eigen::Vector3d::Zero();
  s.slack = !(s.chord > l);
  if (s.slack) {
    s.stiffness.setZero();
    return s;
  }
  s.tension = ea * (s.chord - l) / l;
  const Eigen::Matrix3d eet = s.direction * s.direction.transpose();
  s.stiffness = (ea / l) * eet + (s.tension / s.chord) * (Eigen::Matrix3d::Identity() - eet);
  s.dtension_dlength = -ea * s.chord / (l * l);
  return s;
}

}  // namespace cdpm

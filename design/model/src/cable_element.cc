#include "cdpm/design/cable_element.h"

#include "cdpm/runtime/demand.h"

namespace cdpm {

CableElementForce EvaluateCableElementForce(const Eigen::Vector3d& x_a, const Eigen::Vector3d& x_b,
                                            double l, double ea) {
  CDPM_DEMAND(l > 0 && ea > 0);
  CableElementForce s;
  const Eigen::Vector3d d = x_b - x_a;
  s.chord = d.norm();
  s.direction = s.chord > 0 ? Eigen::Vector3d(d / s.chord) : Eigen::Vector3d::Zero();
  s.slack = !(s.chord > l);
  if (!s.slack) s.tension = ea * (s.chord - l) / l;
  return s;
}

CableElementState EvaluateCableElement(const Eigen::Vector3d& x_a, const Eigen::Vector3d& x_b,
                                       double l, double ea) {
  // The force part is EvaluateCableElementForce's (one definition of the law, docs/model.md §2).
  const CableElementForce force = EvaluateCableElementForce(x_a, x_b, l, ea);
  CableElementState s;
  s.chord = force.chord;
  s.direction = force.direction;
  s.slack = force.slack;
  if (s.slack) {
    s.stiffness.setZero();
    return s;
  }
  s.tension = force.tension;
  const Eigen::Matrix3d eet = s.direction * s.direction.transpose();
  s.stiffness = (ea / l) * eet + (s.tension / s.chord) * (Eigen::Matrix3d::Identity() - eet);
  s.dtension_dlength = -ea * s.chord / (l * l);
  return s;
}

}  // namespace cdpm

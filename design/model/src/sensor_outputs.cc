#include "cdpm/design/sensor_outputs.h"

#include "cdpm/design/cable_element.h"
#include <algorithm>

#include "cdpm/runtime/demand.h"
#include "cdpm/runtime/input_error.h"

namespace cdpm {
namespace detail {
namespace {

// Adds the tension row of element k (nodes k−1, k) of `cable` to row `row` of *out.
void AddTensionRow(const FeModel& model, const Equilibrium& eq, int cable, int k, int row,
                   SensorOutputs* out) {
  const int n = model.elements_per_cable();
  const double l = model.ElementLength(eq.L, cable), ea = model.axial_stiffness(cable);
  const CableElementState s = EvaluateCableElement(model.NodePosition(eq.x, cable, k - 1),
                                                   model.NodePosition(eq.x, cable, k), l, ea);
  if (s.slack) return;  // zero tension, zero sensitivity
  const int a = model.NodeDof(cable, k - 1), b = model.NodeDof(cable, k);
  out->position.block<1, 3>(row, b) += (ea / l) * s.direction.transpose();
  if (a >= 0) out->position.block<1, 3>(row, a) -= (ea / l) * s.direction.transpose();
  out->length(row, cable) = s.dtension_dlength / n;
}

}  // namespace
}  // namespace detail

std::string SensorSet::Name() const {
  std::string name;
  if (ee_tension) name += "ee-tension+";
  if (anchor_tension) name += "anchor-tension+";
  name += "winch";
  if (ee_velocity) name += "+ee-velocity";
  return name;
}

std::string SensorSet::ListName() const {
  std::string name;
  auto add = [&](bool on, const char* what) {
    if (!on) return;
    if (!name.empty()) name += ",";
    name += what;
  };
  add(ee_tension, "ee-tension");
  add(anchor_tension, "anchor-tension");
  add(ee_velocity, "ee-velocity");
  return name;
}

SensorSet SensorSetFromList(const std::string& list, const std::string& where) {
  SensorSet set{false, false, false};
  std::size_t begin = 0;
  while (true) {
    const std::size_t end = std::min(list.find(',', begin), list.size());
    const std::string item = list.substr(begin, end - begin);
    bool* flag = item == "ee-tension"       ? &set.ee_tension
                 : item == "anchor-tension" ? &set.anchor_tension
                 : item == "ee-velocity"    ? &set.ee_velocity
                                            : nullptr;
    if (flag == nullptr) {
      throw InputError(where + " = \"" + list + "\": unknown sensor \"" + item +
                       "\" (expected ee-tension, anchor-tension, ee-velocity, comma-separated)");
    }
    if (*flag) throw InputError(where + " = \"" + list + "\": \"" + item + "\" listed twice");
    *flag = true;
    if (end == list.size()) break;
    begin = end + 1;
  }
  if (!set.ee_tension) {
    throw InputError(where + " = \"" + list +
                     "\": must include ee-tension (every sensor set measures the EE-end tensions)");
  }
  return set;
}

Eigen::MatrixXd SensorOutputs::RateStateMatrix() const {
  Eigen::MatrixXd out(position.rows(), position.cols() + velocity.cols() + length.cols());
  out << position, velocity, length;
  return out;
}

SensorOutputs ComputeSensorOutputs(const FeModel& model, const Equilibrium& equilibrium,
                                   const SensorSet& sensors) {
  CDPM_DEMAND(equilibrium.x.size() == model.num_dofs());
  model.CheckLengths(equilibrium.L);
  const int N = model.num_cables(), n = model.elements_per_cable(), ndof = model.num_dofs();
  const int rows = (sensors.ee_tension ? N : 0) + (sensors.anchor_tension ? N : 0) + N +
                   (sensors.ee_velocity ? 3 : 0);
  SensorOutputs out;
  out.position.setZero(rows, ndof);
  out.velocity.setZero(rows, ndof);
  out.length.setZero(rows, N);
  int row = 0;
  if (sensors.ee_tension) {
    for (int i = 0; i < N; ++i, ++row) {
      detail::AddTensionRow(model, equilibrium, i, n, row, &out);
      out.names.push_back("T_ee[" + std::to_string(i) + "]");
    }
  }
  if (sensors.anchor_tension) {
    for (int i = 0; i < N; ++i, ++row) {
      detail::AddTensionRow(model, equilibrium, i, 1, row, &out);
      out.names.push_back("T_anchor[" + std::to_string(i) + "]");
    }
  }
  for (int i = 0; i < N; ++i, ++row) {
    out.length(row, i) = 1.0;
    out.names.push_back("dL[" + std::to_string(i) + "]");
  }
  if (sensors.ee_velocity) {
    for (int a = 0; a < 3; ++a, ++row) {
      out.velocity(row, model.ee_dof() + a) = 1.0;
      out.names.push_back(std::string("v_ee.") + "xyz"[a]);
    }
  }
  CDPM_DEMAND(row == rows);
  return out;
}

}  // namespace cdpm

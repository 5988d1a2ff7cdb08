// The synthesis' setup, the goal's constraint check and the physical <-> packed gain conversion
// (synthesis_setup.h).
#include "synthesis_setup.h"

#include <cstdio>
#include <sstream>

#include "cdpm/runtime/demand.h"

namespace cdpm::detail {

Setup MakeSetup(const LinearModel& model, const ActuatorModel& actuator,
                const SynthesisOptions& options) {
  options.Validate();
  actuator.Validate();
  Setup setup{model, actuator, options, 1.0, GainLayout{}, Eigen::VectorXd()};
  CDPM_DEMAND(model.num_cables() > 0 && model.feedthrough.size() == model.num_cables());
  setup.d_ref = model.feedthrough.cwiseAbs().mean();
  CDPM_DEMAND(setup.d_ref > 0.0);
  const bool rate = actuator.kind == ActuatorKind::kRate;
  setup.layout.num_cables = model.num_cables();
  setup.layout.structure = options.structure;
  setup.layout.leak_free = rate && options.leak_min < options.leak_max;
  setup.layout.leak_fixed = rate ? options.leak_min : 0.0;
  setup.layout.anchor_tension = options.sensors.anchor_tension;
  setup.layout.ee_velocity = options.sensors.ee_velocity;
  setup.layout.velocity_rows = model.ee_num_dofs;  // a platform measures its 6-dof twist
  setup.column_scale = Eigen::VectorXd::Constant(setup.layout.num_measurements(), setup.d_ref);
  if (options.sensors.ee_velocity) setup.column_scale.tail(setup.layout.velocity_rows).setOnes();
  return setup;
}

Gains ToPhysical(const Setup& setup, const Eigen::VectorXd& k) {
  Gains gains;
  Eigen::MatrixXd stacked;
  setup.layout.Unpack(k, &stacked, &gains.K_L);
  if (!setup.layout.anchor_tension && !setup.layout.ee_velocity) {
    gains.K_T = stacked / setup.d_ref;  // the paper's set, as it always was
    return gains;
  }
  stacked = stacked * setup.column_scale.cwiseInverse().asDiagonal();
  UnstackGains(setup.options.sensors, stacked, &gains);
  return gains;
}

Eigen::VectorXd FromPhysical(const Setup& setup, const Gains& gains) {
  const int N = setup.layout.num_cables;
  if (!setup.layout.anchor_tension && !setup.layout.ee_velocity) {
    return setup.layout.Pack(gains.K_T * setup.d_ref, gains.K_L);
  }
  Eigen::MatrixXd stacked = Eigen::MatrixXd::Zero(N, setup.layout.num_measurements());
  stacked.leftCols(N) = gains.K_T;
  if (setup.layout.anchor_tension && gains.K_A.size() > 0) stacked.middleCols(N, N) = gains.K_A;
  if (setup.layout.ee_velocity && gains.K_V.size() > 0) {
    stacked.rightCols(setup.layout.velocity_rows) = gains.K_V;
  }
  return setup.layout.Pack(stacked * setup.column_scale.asDiagonal(), gains.K_L);
}

Eigen::MatrixXd Decentralized(const GainLayout& layout, double g) {
  const int N = layout.num_cables;
  Eigen::MatrixXd k = Eigen::MatrixXd::Zero(N, layout.num_measurements());
  k.leftCols(N).diagonal().setConstant(g);
  return k;
}

std::string Violation(const SynthesisOptions& o, const ClosedLoopFigures& f) {
  std::ostringstream out;
  const char* separator = "";
  if (!f.stable) {
    out << "unstable: spectral abscissa " << f.spectral_abscissa << " 1/s >= 0";
    separator = "; ";
  }
  const bool decay_floor =
      o.goal == SynthesisGoal::kMaxDamping || o.goal == SynthesisGoal::kMinVibration;
  if (decay_floor && f.num_ee_modes > 0 &&
      f.min_ee_decay < o.decay_min - kCheckTolerance) {
    out << separator << "min EE decay " << f.min_ee_decay << " 1/s < decay_min " << o.decay_min
        << " 1/s";
  }
  if (o.goal != SynthesisGoal::kMaxDamping &&
      f.min_ee_damping < o.damping_target - kCheckTolerance) {
    out << separator << "min EE damping " << f.min_ee_damping << " < damping_target "
        << o.damping_target;
  }
  return out.str();
}

std::string FiguresText(const ClosedLoopFigures& f) {
  char text[200];
  std::snprintf(text, sizeof(text),
                "min EE damping %.6g, min EE decay %.6g 1/s, spectral abscissa %.6g 1/s, "
                "%d EE modes",
                f.min_ee_damping, f.min_ee_decay, f.spectral_abscissa, f.num_ee_modes);
  return text;
}

}  // namespace cdpm::detail

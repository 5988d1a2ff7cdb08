#pragma once
// The EE displacement of a linear closed loop ṡ = F s released from s₀, on the exact
// discretisation e^{F h} (the linear references of the report: the held hammer's LQR row and the
// sensor-set comparison).
#include <Eigen/Core>

namespace cdpm::detail {

// At the instants k h, k = 0..steps: per axis, the RMS over k >= rms_from_step, the peak and the
// settling time (SettlingTime of scenario_study.h) over every instant [mm, s]; an axis whose peak
// is at most 1e-6 of the largest axis' has settling 0 (not excited, as the simulation's).
void LinearResponse(const Eigen::MatrixXd& F, const Eigen::VectorXd& s0, int ee_dof, double h, int steps,
                    Eigen::Ref<Eigen::Vector3d> rms, Eigen::Ref<Eigen::Vector3d> peak,
                    Eigen::Ref<Eigen::Vector3d> settling, int rms_from_step = 0);

}  // namespace cdpm::detail

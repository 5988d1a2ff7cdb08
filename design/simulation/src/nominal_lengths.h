#pragma once
// The nominal unstressed lengths L_nom(t) along a trajectory (simulation.h): from a gain
// schedule (s = t), or from the inverse kinematics sampled along the trajectory.
#include <functional>
#include <memory>

#include "cdpm/design/fe_model.h"
#include "cdpm/design/inverse_kinematics.h"
#include "cdpm/design/trajectory.h"
#include "cdpm/runtime/gain_schedule.h"
#include "fe_dynamics.h"

namespace cdpm::detail {

// L(s = t) of the schedule through the runtime's interpolator. `schedule` must outlive it.
std::unique_ptr<LengthProgram> MakeScheduleLengths(const GainSchedule& schedule);

// IK lengths (with the trajectory's acceleration as the d'Alembert force on the EE) at times
// j·Δ, j = −1 .. J+1, Δ = duration / J <= interval, joined by cubic Hermite pieces with
// central-difference slopes (Catmull–Rom: error O(Δ³ L''')); t is clamped to [0, duration].
// Throws InputError naming the time when the IK fails.
std::unique_ptr<LengthProgram> MakeIkLengths(const FeModel& model, const Trajectory& trajectory,
                                             IkMethod method, double duration, double interval);
// The same table from any IK: solve(t, first) returns the N lengths at t (first: the first sample,
// no warm start from the previous one); its InputError is prefixed with the time.
std::unique_ptr<LengthProgram> MakeSampledLengths(int num_cables, double duration, double interval,
                                                  const std::function<Eigen::VectorXd(double, bool)>& solve);

}  // namespace cdpm::detail

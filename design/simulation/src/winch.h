#pragma once
// The winch of the simulated machine (simulation.h): offsets ΔL(t) and rates ν(t) = ΔL̇ between
// two control instants for a held command u, the exact solution of the first-order lag τ:
//   rate actuator:   τ ṙ + r = u, ΔL̇ = r;   length actuator: τ ΔL̇ + ΔL = u.
#include <Eigen/Core>
#include <cmath>

#include "cdpm/runtime/gain_schedule.h"
#include "fe_dynamics.h"

namespace cdpm::detail {

class Winch final {
 public:
  Winch(ActuatorKind kind, double lag, int num_cables)
      : kind_(kind), lag_(lag), offset0_(Eigen::VectorXd::Zero(num_cables)),
        rate0_(Eigen::VectorXd::Zero(num_cables)), command_(Eigen::VectorXd::Zero(num_cables)) {}

  // The state before the first hold: offsets [m] and rates [m/s], N each.
  void SetInitial(const Eigen::VectorXd& offset, const Eigen::VectorXd& rate) {
    offset0_ = offset;
    rate0_ = rate;
  }
  // Holds `command` from time t on (the state is continued from the current hold).
  void Hold(double t, const Eigen::VectorXd& command) {
    for (int i = 0; i < command_.size(); ++i) {
      const double offset = Offset(t, i), rate = Rate(t, i);
      offset0_[i] = offset;
      rate0_[i] = rate;
    }
    t0_ = t;
    command_ = command;
    held_ = true;
  }
  // True when the offsets jump at the hold (length actuator without lag).
  bool jumps() const { return kind_ == ActuatorKind::kLength && lag_ == 0.0; }

  double Offset(double t, int i) const {
    if (!held_) return offset0_[i];
    const double dt = t - t0_, u = command_[i];
    if (kind_ == ActuatorKind::kRate) {
      if (lag_ == 0.0) return offset0_[i] + u * dt;
      return offset0_[i] + u * dt + (rate0_[i] - u) * lag_ * (1.0 - std::exp(-dt / lag_));
    }
    if (lag_ == 0.0) return u;
    return u + (offset0_[i] - u) * std::exp(-dt / lag_);
  }
  double Rate(double t, int i) const {
    if (!held_) return rate0_[i];
    const double dt = t - t0_, u = command_[i];
    if (kind_ == ActuatorKind::kRate) {
      if (lag_ == 0.0) return u;
      return u + (rate0_[i] - u) * std::exp(-dt / lag_);
    }
    if (lag_ == 0.0) return 0.0;  // steps; the simulation reports the difference quotient
    return -(offset0_[i] - u) / lag_ * std::exp(-dt / lag_);
  }

 private:
  ActuatorKind kind_;
  double lag_;
  double t0_ = 0.0;
  bool held_ = false;
  Eigen::VectorXd offset0_, rate0_, command_;
};

// Offsets and rates of `winch` at t into *offset, *rate (N each, preallocated); zeros without a
// winch (no controller). Allocation-free.
inline void SampleWinch(const Winch* winch, double t, Eigen::VectorXd* offset, Eigen::VectorXd* rate) {
  for (int i = 0; i < offset->size(); ++i) {
    (*offset)[i] = winch ? winch->Offset(t, i) : 0.0;
    (*rate)[i] = winch ? winch->Rate(t, i) : 0.0;
  }
}

// The machine's unstressed lengths: the nominal program plus the winch offsets (none without a
// winch). Both not owned. The nominal program depends on t only: its value is kept for the last t
// (a step's Newton iterations all ask for the same t).
class MachineLengths final : public LengthProgram {
 public:
  MachineLengths(LengthProgram* nominal, const Winch* winch, int num_cables)
      : nominal_(nominal), winch_(winch), nominal_at_(num_cables) {}
  void Lengths(double t, Eigen::VectorXd* L) override {
    if (!(t == nominal_t_)) {
      nominal_->Lengths(t, &nominal_at_);
      nominal_t_ = t;
    }
    *L = nominal_at_;
    if (winch_ == nullptr) return;
    for (int i = 0; i < L->size(); ++i) (*L)[i] += winch_->Offset(t, i);
  }

 private:
  LengthProgram* nominal_;
  const Winch* winch_;
  Eigen::VectorXd nominal_at_;  // N: the nominal lengths at nominal_t_
  double nominal_t_ = NAN;
};

}  // namespace cdpm::detail

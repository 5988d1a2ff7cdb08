#pragma once
// The simulation's time stepper (simulation.h, Integrators): one interface over the
// generalised-α and RK4 integrators of time_integration.h, so the main loop does not branch on
// the kind. After construction and after every successful Step, the FE dynamics' element
// tensions are those of the current state.
#include <Eigen/Core>
#include <memory>
#include <string>

#include "cdpm/design/simulation.h"
#include "simulated_dynamics.h"

namespace cdpm::detail {

class SimulationIntegrator {
 public:
  virtual ~SimulationIntegrator() = default;

  // Steps per control period of length `control_period` [s]: `requested`, or more where the
  // integrator's stability needs it.
  virtual int Substeps(double control_period, int requested) const = 0;
  // Advances by h [s] to t_end; adds the Newton counters to *summary. On failure returns the
  // status and writes what failed into *message (allocates only then).
  virtual SimulationStatus Step(double t_end, double h, SimulationSummary* summary,
                                std::string* message) = 0;
  // The system's forcing jumped at the current time (a held length command stepped).
  virtual void ForcingJumped() = 0;

  virtual const Eigen::VectorXd& x() const = 0;  // ndof [m]
  virtual const Eigen::VectorXd& v() const = 0;  // ndof [m/s]
};

// The integrator of options.integrator on `dynamics` (not owned, outlives it), initialised at
// t = 0 with (x0, v0).
std::unique_ptr<SimulationIntegrator> MakeSimulationIntegrator(const SimulationOptions& options,
                                                               SimulatedDynamics* dynamics,
                                                               const Eigen::VectorXd& x0,
                                                               const Eigen::VectorXd& v0);

}  // namespace cdpm::detail

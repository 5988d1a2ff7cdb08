#include "simulation_integrator.h"

#include <algorithm>
#include <cmath>

#include "cdpm/design/time_integration.h"
#include "json/json_field.h"

namespace cdpm::detail {
namespace {

std::string Num(double x) { return ShortestDouble(x); }

// Implicit steps; a step whose Newton fails is retried as two halves, recursively.
class GeneralizedAlphaStepper final : public SimulationIntegrator {
 public:
  GeneralizedAlphaStepper(const SimulationOptions& options, SimulatedDynamics* dynamics,
                          const Eigen::VectorXd& x0, const Eigen::VectorXd& v0)
      : integrator_(dynamics, options.rho_inf, options.newton_max_iterations, options.newton_tolerance),
        max_step_halvings_(options.max_step_halvings) {
    // Initialize evaluates the dynamics at the state: its element tensions are current.
    integrator_.Initialize(0.0, x0, v0);
  }

  int Substeps(double, int requested) const override { return requested; }

  SimulationStatus Step(double, double h, SimulationSummary* summary, std::string* message) override {
    if (Advance(h, 0, summary)) return SimulationStatus::kCompleted;
    *message = "Newton did not converge at t = " + Num(integrator_.time()) + " s even with h/" +
               std::to_string(1 << max_step_halvings_) + " (" + std::to_string(last_.iterations) +
               " iterations, last correction " + Num(last_.correction) + " m)";
    return std::isfinite(last_.correction) ? SimulationStatus::kNewtonFailure : SimulationStatus::kNonFinite;
  }

  void ForcingJumped() override { integrator_.RefreshForce(); }
  const Eigen::VectorXd& x() const override { return integrator_.x(); }
  const Eigen::VectorXd& v() const override { return integrator_.v(); }

 private:
  bool Advance(double h, int depth, SimulationSummary* summary) {
    last_ = integrator_.Step(h);
    summary->newton_iterations += last_.iterations;
    summary->factorizations += last_.factorizations;
    summary->max_newton_iterations = std::max(summary->max_newton_iterations, last_.iterations);
    if (last_.converged) return true;
    if (depth >= max_step_halvings_ || !std::isfinite(last_.correction)) return false;
    ++summary->step_subdivisions;
    return Advance(0.5 * h, depth + 1, summary) && Advance(0.5 * h, depth + 1, summary);
  }

  GeneralizedAlphaIntegrator integrator_;
  int max_step_halvings_;
  IntegratorStats last_;
};

// Explicit steps below the stability limit of the highest frequency.
class Rk4Stepper final : public SimulationIntegrator {
 public:
  Rk4Stepper(const SimulationOptions& options, SimulatedDynamics* dynamics, const Eigen::VectorXd& x0,
             const Eigen::VectorXd& v0)
      : dynamics_(dynamics), integrator_(dynamics), force_(x0.size()) {
    integrator_.Initialize(0.0, x0, v0);
    // The highest frequency is at the stiffest state; the bound at the start times 1.5 covers the
    // tension changes of a run (checked: the step stays stable, or the run reports non-finite).
    const double omega_max = 1.5 * integrator_.MaxFrequencyBound();
    stable_step_ = options.rk4_step_safety * 2.78 / omega_max;
    EvaluateTensions(0.0);
  }

  int Substeps(double control_period, int requested) const override {
    return std::max(requested, static_cast<int>(std::ceil(control_period / stable_step_)));
  }

  SimulationStatus Step(double t_end, double h, SimulationSummary*, std::string* message) override {
    integrator_.Step(h);
    if (!integrator_.x().allFinite() || !integrator_.v().allFinite()) {
      *message = "the explicit integrator diverged at t = " + Num(t_end) + " s";
      return SimulationStatus::kNonFinite;
    }
    EvaluateTensions(t_end);
    return SimulationStatus::kCompleted;
  }

  void ForcingJumped() override {}  // every RK4 stage evaluates the forcing anew
  const Eigen::VectorXd& x() const override { return integrator_.x(); }
  const Eigen::VectorXd& v() const override { return integrator_.v(); }

 private:
  void EvaluateTensions(double t) {
    dynamics_->Evaluate(t, integrator_.x(), integrator_.v(), &force_, nullptr, nullptr);
  }

  SimulatedDynamics* dynamics_;
  Rk4Integrator integrator_;
  Eigen::VectorXd force_;
  double stable_step_ = 0.0;
};

}  // namespace

std::unique_ptr<SimulationIntegrator> MakeSimulationIntegrator(const SimulationOptions& options,
                                                               SimulatedDynamics* dynamics,
                                                               const Eigen::VectorXd& x0,
                                                               const Eigen::VectorXd& v0) {
  if (options.integrator == IntegratorKind::kGeneralizedAlpha) {
    return std::make_unique<GeneralizedAlphaStepper>(options, dynamics, x0, v0);
  }
  return std::make_unique<Rk4Stepper>(options, dynamics, x0, v0);
}

}  // namespace cdpm::detail

// A linear ring-down of the nonlinear simulation: the paper robot at rest at the circle's centre
// with constant gains, started along one closed-loop EE mode of the linearisation
// (closed_loop.h), must oscillate and decay with that mode's eigenvalue.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <vector>

#include <Eigen/Dense>

#include "cdpm/design/closed_loop.h"
#include "cdpm/design/gain_synthesis.h"
#include "cdpm/design/inverse_kinematics.h"
#include "cdpm/design/linearization.h"
#include "cdpm/design/schedule_synthesis.h"
#include "cdpm/design/simulation.h"
#include "simulation/discrete_fit.h"

namespace cdpm {
namespace {

// The continuous eigenvalue log(z)/Δt of a sampled single damped complex pair.
std::complex<double> FitEigenvalue(const std::vector<double>& x, double dt) {
  return std::log(testing::FitDiscretePair(x)) / dt;
}

// A schedule holding one configuration and constant gains over s ∈ [0, 10].
GainSchedule ConstantSchedule(const RobotDescription& robot, const Equilibrium& eq,
                              const ActuatorModel& actuator, const Gains& gains) {
  ScheduleData data;
  data.robot = robot;
  data.actuator = actuator.kind;
  data.winch_lag = actuator.winch_lag;
  data.s_min = 0.0;
  data.s_max = 10.0;
  data.periodic = false;
  data.interpolation = Interpolation::kLinear;
  for (double s : {0.0, 10.0}) {
    ScheduleSample sample;
    sample.s = s;
    sample.ee_position = eq.ee_position();
    sample.lengths = eq.L;
    sample.tensions_ref = eq.tension_ee_end;
    sample.K_T = gains.K_T;
    sample.K_L = gains.K_L;
    data.samples.push_back(sample);
  }
  return GainSchedule::FromData(data);
}

struct RingDown {
  std::complex<double> predicted, simulated;
};

// Starts the nonlinear model at x* + ε Re(v) of the closed-loop EE mode with the largest EE
// participation below 5 Hz, ε such that the EE moves by 1 mm, and fits the EE's response.
// Gains: ScanDecentralizedGain's best K_T = g·I (leak 1 s⁻¹ for rate) when `gains` is null.
RingDown RunRingDown(const ActuatorModel& actuator, const Gains* given_gains, double control_rate) {
  RobotDescription robot = PaperRobot();
  // The structural damping a rate design assumes (model.md §6), so that the loop is strictly
  // stable; the simulation applies the same Rayleigh damping.
  if (actuator.kind == ActuatorKind::kRate) robot.rayleigh_beta = kAssumedStructuralBeta;
  const FeModel model(robot);
  const Eigen::Vector3d p(0.0, 0.0, 0.0);
  const Equilibrium eq = SolveInverseKinematics(model, p, Eigen::Vector3d::Zero(), IkMethod::kSag);
  const LinearModel linear = Linearize(model, eq);
  const Gains gains = given_gains ? *given_gains
                                  : ScanDecentralizedGain(linear, actuator, SynthesisOptions{}, 1.0).gains;
  const ClosedLoopFigures figures = AnalyzeClosedLoop(linear, actuator, gains);
  if (actuator.kind == ActuatorKind::kRate) {
    EXPECT_TRUE(figures.stable);
  }
  const ClosedLoopMode* chosen = nullptr;
  for (const ClosedLoopMode& m : figures.modes) {
    if (m.is_ee_mode && m.frequency_hz > 0.1 && m.frequency_hz < 50.0 &&
        (!chosen || m.ee_participation > chosen->ee_participation))
      chosen = &m;
  }
  EXPECT_NE(chosen, nullptr);

  if (!chosen) return {};
  const Eigen::MatrixXd a = ClosedLoopMatrix(linear, actuator, gains);
  Eigen::EigenSolver<Eigen::MatrixXd> eigen(a);
  int best = 0;
  for (int j = 1; j < a.rows(); ++j) {
    if (std::abs(eigen.eigenvalues()[j] - chosen->eigenvalue) <
        std::abs(eigen.eigenvalues()[best] - chosen->eigenvalue))
      best = j;
  }
  const std::complex<double> lambda = eigen.eigenvalues()[best];
  Eigen::VectorXcd v = eigen.eigenvectors().col(best);
  const int ndof = model.num_dofs(), ee = model.ee_dof(), num_cables = model.num_cables();
  // Phase the eigenvector so that its largest EE coordinate is real, scale to 1 mm.
  int axis = 0;
  v.segment<3>(ee).cwiseAbs().maxCoeff(&axis);
  v *= std::conj(v[ee + axis]) / std::abs(v[ee + axis]) * (1e-3 / std::abs(v[ee + axis]));
  const Eigen::VectorXd s0 = v.real();
  SimulationInitialState initial;
  initial.x = eq.x + s0.head(ndof);
  initial.v = s0.segment(ndof, ndof);
  if (actuator.kind == ActuatorKind::kRate) {
    initial.delta_length = s0.segment(2 * ndof, num_cables);
    if (actuator.winch_lag > 0) initial.winch_rate = s0.segment(2 * ndof + num_cables, num_cables);
  }
  const GainSchedule schedule = ConstantSchedule(robot, eq, actuator, gains);
  const Trajectory still = Trajectory::Line(p, p, 10.0);
  SimulationOptions options;
  options.control_rate = control_rate;
  // Long enough for a few periods, short enough for the mode to stay well above round-off.
  options.duration = std::min(4.0 / chosen->frequency_hz, 3.0 / std::max(chosen->decay, 0.1));
  const SimulationResult result =
      Simulate(model, still, {ControllerKind::kSchedule, &schedule}, options, &initial);
  EXPECT_EQ(result.status, SimulationStatus::kCompleted) << result.message;
  // Sample the EE coordinate every millisecond.
  const int stride = static_cast<int>(std::lround(0.001 * control_rate));
  std::vector<double> signal;
  for (std::size_t k = 0; k < result.series.time.size(); k += stride)
    signal.push_back(result.series.ee_position(axis, k) - eq.ee_position()[axis]);
  return {lambda, FitEigenvalue(signal, stride / control_rate)};
}

// The linear closed loop is continuous in time; the simulated controller holds its command over
// a control period T (a delay of T/2 on average; the length loop also closes through the plant one
// sample late). That shifts λ by O(|λ_controller|·|λ|·T): a few % of |λ| at T = 1 ms for these
// fast EE modes (|λ| ≈ 50–90 s⁻¹), ten times less at T = 0.1 ms. Everything else is far smaller:
// generalised-α's period error 0.084 (ωh)² < 1e-3 and damping ξ̄ < 1e-7 at ωh < 0.09, and the
// 1 mm motion keeps the nonlinear terms ~1e-4 of the linear ones. So: within 2 % of |λ| at
// 10 kHz, within 8 % at 1 kHz, and the 1 kHz deviation at least 4 times the 10 kHz one (the
// discrepancy is the sampling's and vanishes with T).
void ExpectConverges(const ActuatorModel& actuator, const Gains* gains, const char* what) {
  const RingDown slow = RunRingDown(actuator, gains, 1000.0);
  const RingDown fast = RunRingDown(actuator, gains, 10000.0);
  const double deviation_slow = std::abs(slow.simulated - slow.predicted);
  const double deviation_fast = std::abs(fast.simulated - fast.predicted);
  const double size = std::abs(fast.predicted);
  std::printf("%s: linear λ = %.5g %+.5gi; simulated at 1 kHz %.5g %+.5gi, at 10 kHz %.5g %+.5gi [1/s]\n",
              what, fast.predicted.real(), fast.predicted.imag(), slow.simulated.real(),
              slow.simulated.imag(), fast.simulated.real(), fast.simulated.imag());
  EXPECT_LT(deviation_fast, 0.02 * size) << what;
  EXPECT_LT(deviation_slow, 0.08 * size) << what;
  EXPECT_GT(deviation_slow, 4.0 * deviation_fast) << what;
}

TEST(RingDown, RateFeedbackEeModeDecaysAsTheLinearClosedLoopPredicts) {
  ExpectConverges({ActuatorKind::kRate, 0.0}, nullptr, "rate, tau = 0");
  ExpectConverges({ActuatorKind::kRate, 0.02}, nullptr, "rate, tau = 20 ms");
}

TEST(RingDown, LengthFeedbackShiftsTheFrequencyAsTheLinearClosedLoopPredicts) {
  // The seed's law ΔL = −K_T ΔT only changes the stiffness (model.md §5): λ stays imaginary in
  // the continuous loop; sampled, its delay makes the added stiffness slightly anti-damping.
  const int n = 4;
  Gains gains;
  gains.K_T = 1e-5 * Eigen::MatrixXd::Identity(n, n);  // [m per N]
  gains.K_L = Eigen::VectorXd::Zero(n);
  ExpectConverges({ActuatorKind::kLength, 0.0}, &gains, "length");
}

}  // namespace
}  // namespace cdpm

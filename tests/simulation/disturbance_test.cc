// Disturbances in the simulation (docs/model.md §11, docs/simulate-command.md "Disturbances"):
// the twin-run difference against the linear model's impulse response, the payload step against
// the static closed form, the gust's determinism and statistics, the impulse's integral.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include <Eigen/Dense>
#include <unsupported/Eigen/MatrixFunctions>

#include "cdpm/design/closed_loop.h"
#include "cdpm/design/disturbance.h"
#include "cdpm/design/gain_synthesis.h"
#include "cdpm/design/inverse_kinematics.h"
#include "cdpm/design/linearization.h"
#include "cdpm/design/paper_controller.h"
#include "cdpm/design/schedule_synthesis.h"
#include "cdpm/design/simulation.h"
#include "cdpm/runtime/input_error.h"
#include "ee_disturbance.h"

namespace cdpm {
namespace {

// The paper robot shrunk tenfold (anchors 4 m × 3 m, 1 m above the EE), 3 elements: short, stiff
// cables whose EE modes are tens of Hz and whose sag is small, so a small impulse stays linear.
RobotDescription ShortStiffRobot() {
  RobotDescription robot = PaperRobot();
  for (auto& anchor : robot.anchors) anchor *= 0.1;
  robot.elements_per_cable = 3;
  return robot;
}

// The response Δx_EE(t) of ṡ = A s + b f(t) from s = 0, f the half-sine pulse of `pulse` on
// [t0, t0 + d]: exact by matrix exponentials of A augmented with the pulse's oscillator
// (ÿ = −(π/d)² y, y(t0) = 0, ẏ(t0) = F_max π/d: y is the pulse), then of A alone.
// ee_rows: the rows of s holding the EE position. Sampled at `times` (>= t0 + d or <= t0).
std::vector<Eigen::Vector3d> LinearPulseResponse(const Eigen::MatrixXd& a, const Eigen::VectorXd& b, int ee_row,
                                                 const Disturbance& pulse, const std::vector<double>& times) {
  const int n = static_cast<int>(a.rows());
  const double d = pulse.pulse_duration, w = M_PI / d, peak = M_PI * pulse.impulse / (2.0 * d);
  Eigen::MatrixXd augmented = Eigen::MatrixXd::Zero(n + 2, n + 2);
  augmented.topLeftCorner(n, n) = a;
  augmented.block(0, n, n, 1) = b;
  augmented(n, n + 1) = 1.0;
  augmented(n + 1, n) = -w * w;
  Eigen::VectorXd z0 = Eigen::VectorXd::Zero(n + 2);
  z0[n + 1] = peak * w;
  const Eigen::VectorXd after_pulse = (Eigen::MatrixXd(augmented * d).exp() * z0).head(n);
  std::vector<Eigen::Vector3d> out;
  for (double t : times) {
    if (t <= pulse.start) {
      out.push_back(Eigen::Vector3d::Zero());
      continue;
    }
    const double since = t - pulse.start - d;
    EXPECT_GE(since, -1e-12);
    const Eigen::VectorXd s = Eigen::MatrixXd(a * since).exp() * after_pulse;
    out.push_back(s.segment<3>(ee_row));
  }
  return out;
}

struct Comparison {
  double peak = 0.0, max_difference = 0.0;
};

// The caused vibration of a simulated pulse (the twin run's difference) against the linear
// prediction at every millisecond from the pulse's end on.
Comparison CompareWithLinear(const FeModel& model, const Trajectory& hold, const SimulationController& controller,
                             const SimulationOptions& options, const Eigen::MatrixXd& a, const Eigen::VectorXd& b,
                             int ee_row) {
  const SimulationResult result = Simulate(model, hold, controller, options);
  EXPECT_EQ(result.status, SimulationStatus::kCompleted) << result.message;
  EXPECT_EQ(result.summary.twin_status, SimulationStatus::kCompleted);
  EXPECT_EQ(result.summary.slack_events, 0);
  const Disturbance& pulse = options.disturbances.front();
  std::vector<double> times;
  std::vector<Eigen::Index> columns;
  const SimulationSeries& series = result.series;
  EXPECT_EQ(static_cast<std::size_t>(series.caused.cols()), series.time.size());
  const long stride = std::lround(1e-3 * options.control_rate);
  for (std::size_t k = 0; k < series.time.size(); k += stride) {
    if (series.time[k] < pulse.start + pulse.pulse_duration) continue;
    times.push_back(series.time[k]);
    columns.push_back(static_cast<Eigen::Index>(k));
  }
  const std::vector<Eigen::Vector3d> linear = LinearPulseResponse(a, b, ee_row, pulse, times);
  Comparison c;
  for (std::size_t j = 0; j < times.size(); ++j) {
    c.peak = std::max(c.peak, linear[j].cwiseAbs().maxCoeff());
    c.max_difference = std::max(c.max_difference, (series.caused.col(columns[j]) - linear[j]).cwiseAbs().maxCoeff());
  }
  // The summary's figures are those of the series it came from.
  EXPECT_NEAR(result.summary.caused_peak_mm[pulse.axis], 1e3 * c.peak, 0.05 * 1e3 * c.peak);
  return c;
}

SimulationOptions PulseOptions(int axis) {
  SimulationOptions options;
  options.control_rate = 20000.0;  // h = 50 µs: period error 0.12 (ωh)² < 1e-4 for the 30 Hz modes
  options.duration = 0.5;
  Disturbance pulse = ParseDisturbance(std::string("impulse:0.05,") + "xyz"[axis] + ",0.05");
  options.disturbances = {pulse};
  return options;
}

// Controller off: the linear model M Δẍ + C_d Δẋ + K Δx = e_axis f(t), C_d = 0 here, written as
// ṡ = A s + b f with s = [Δx; Δẋ].
TEST(Disturbance, TwinDifferenceIsTheLinearModelsImpulseResponse) {
  const RobotDescription robot = ShortStiffRobot();
  const FeModel model(robot);
  const Eigen::Vector3d p = Eigen::Vector3d::Zero();
  const Equilibrium eq = SolveInverseKinematics(model, p, Eigen::Vector3d::Zero(), IkMethod::kSag);
  const LinearModel linear = Linearize(model, eq);
  const int ndof = linear.num_dofs();
  const Eigen::MatrixXd m_inv = linear.mass.inverse();
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(2 * ndof, 2 * ndof);
  a.topRightCorner(ndof, ndof).setIdentity();
  a.bottomLeftCorner(ndof, ndof) = -m_inv * linear.stiffness;
  a.bottomRightCorner(ndof, ndof) = -m_inv * linear.damping;
  const Trajectory hold = Trajectory::Hold(p, 1.0);
  for (int axis : {0, 2}) {
    const SimulationOptions options = PulseOptions(axis);
    const Eigen::VectorXd b = Eigen::VectorXd(m_inv.col(linear.ee_dof + axis)).eval();
    Eigen::VectorXd b_full = Eigen::VectorXd::Zero(2 * ndof);
    b_full.tail(ndof) = b;
    const Comparison c = CompareWithLinear(model, hold, {}, options, a, b_full, linear.ee_dof);
    std::printf("controller off, axis %c: linear peak %.4g mm, max |simulated - linear| %.3g mm\n", "xyz"[axis],
                1e3 * c.peak, 1e3 * c.max_difference);
    // The 0.05 N·s pulse moves the EE by ~0.01 mm: nonlinear terms ~1e-5 of the linear ones; the
    // integrator's phase error over 0.5 s and the pulse's sampling stay below 1 % of the peak.
    EXPECT_GT(c.peak, 1e-6);
    EXPECT_LT(c.max_difference, 0.01 * c.peak);
  }
}

// With a constant-gain rate schedule (the decentralised K_T = g·I of ScanDecentralizedGain, leak
// 1/s, τ = 0) the difference follows the linear closed loop A_cl of closed_loop.h (state [Δx; Δẋ;
// ΔL]); the zero-order hold of the 20 kHz controller adds a deviation O(|λ| T) ~ 0.1 %.
TEST(Disturbance, TwinDifferenceWithConstantGainsIsTheClosedLoopsImpulseResponse) {
  RobotDescription robot = ShortStiffRobot();
  robot.rayleigh_beta = kAssumedStructuralBeta;  // strictly stable loop, simulated alike
  const FeModel model(robot);
  const Eigen::Vector3d p = Eigen::Vector3d::Zero();
  const Equilibrium eq = SolveInverseKinematics(model, p, Eigen::Vector3d::Zero(), IkMethod::kSag);
  const LinearModel linear = Linearize(model, eq);
  const ActuatorModel actuator{ActuatorKind::kRate, 0.0};
  const Gains gains = ScanDecentralizedGain(linear, actuator, SynthesisOptions{}, 1.0).gains;
  const Eigen::MatrixXd a = ClosedLoopMatrix(linear, actuator, gains);
  const Trajectory hold = Trajectory::Hold(p, 1.0);
  const GainSchedule schedule =
      ConstantGainSchedule(robot, hold, IkMethod::kSag, ActuatorKind::kRate, 0.0, gains.K_T, gains.K_L, 2);
  const int ndof = linear.num_dofs();
  const SimulationOptions options = PulseOptions(1);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(a.rows());
  b.segment(ndof, ndof) = linear.mass.inverse().col(linear.ee_dof + 1);
  const Comparison c = CompareWithLinear(model, hold, {ControllerKind::kSchedule, &schedule}, options, a, b,
                                         linear.ee_dof);
  std::printf("constant gains, axis y: linear peak %.4g mm, max |simulated - linear| %.3g mm\n", 1e3 * c.peak,
              1e3 * c.max_difference);
  EXPECT_GT(c.peak, 1e-6);
  EXPECT_LT(c.max_difference, 0.02 * c.peak);
}

// A payload step dm at the circle's centre of the paper robot (damped by α = 2/s so that it
// settles): no slack, and the EE-end tensions and the sag change as the statics of a cable under
// its own weight say. Each cable's horizontal tension H is constant along it, and the moment
// balance about its anchor gives the EE-end vertical component V = H tan θ − W x_c / a (θ, a: the
// chord's inclination and horizontal span, W x_c: the moment of the cable's own weight, which
// does not depend on the tension). The four cables are symmetric at the centre, so the weight
// dm g adds ΔV = dm g / 4 to each, hence ΔH = ΔV / tan θ and T_ee = hypot(H + ΔH, V + ΔV); the
// mid-span sag, w c² cos θ / (8 H) (parabolic, Irvine §2.3), shrinks by H / (H + ΔH).
// Tolerance 1 %: the EE's drop (mm over a 10 m height) changes θ by ~1e-3 relatively.
TEST(Disturbance, PayloadStepChangesTensionsAndSagAsTheCableStaticsSay) {
  RobotDescription robot = PaperRobot();
  robot.rayleigh_alpha = 2.0;
  const FeModel model(robot);
  const double dm = 0.2 * robot.ee_mass;
  SimulationOptions options;
  options.duration = 12.0;
  options.disturbances = {ParseDisturbance("payload:" + std::to_string(dm) + ",0.5")};
  const SimulationResult result = Simulate(model, Trajectory::Hold(Eigen::Vector3d::Zero(), 12.0), {}, options);
  ASSERT_EQ(result.status, SimulationStatus::kCompleted) << result.message;
  EXPECT_EQ(result.summary.slack_events, 0);
  EXPECT_GT(result.summary.min_tension_n, 0.0);
  for (int axis = 0; axis < 3; ++axis) EXPECT_TRUE(result.summary.caused_settled[axis]) << axis;
  const SimulationSeries& s = result.series;
  const Eigen::Index last = static_cast<Eigen::Index>(s.time.size()) - 1;
  // H and V of the EE-end element at the start (the equilibrium at the centre).
  const Equilibrium eq = SolveInverseKinematics(model, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), IkMethod::kSag);
  const int n = model.elements_per_cable();
  const Eigen::Vector3d direction = (model.NodePosition(eq.x, 0, n - 1) - eq.ee_position()).normalized();
  const double t0 = s.tension_ee_end(0, 0), h0 = t0 * direction.head<2>().norm(), v0 = t0 * direction.z();
  const Eigen::Vector3d chord = model.anchor(0) - eq.ee_position();
  const double tan_theta = chord.z() / chord.head<2>().norm();
  const double dv = dm * robot.gravity / 4.0, dh = dv / tan_theta;
  const double predicted = std::hypot(h0 + dh, v0 + dv) - t0;
  const double sag0 = -s.cable1_midpoint(2, 0), sag1 = -s.cable1_midpoint(2, last);
  const double sag_predicted = sag0 * (h0 / (h0 + dh) - 1.0);
  std::printf("payload +%.3g kg: EE-end tension %.6g -> %.6g N (rise %.5g N, statics %.5g N); sag %.5g -> %.5g mm "
              "(change %.4g mm, statics %.4g mm); EE drop %.4g mm\n",
              dm, t0, s.tension_ee_end(0, last), s.tension_ee_end(0, last) - t0, predicted, 1e3 * sag0, 1e3 * sag1,
              1e3 * (sag1 - sag0), 1e3 * sag_predicted, 1e3 * (s.ee_position(2, 0) - s.ee_position(2, last)));
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(s.tension_ee_end(i, last) - s.tension_ee_end(i, 0), predicted, 0.01 * predicted) << "cable " << i;
  }
  EXPECT_NEAR(sag1 - sag0, sag_predicted, 0.01 * std::abs(sag_predicted));
}

TEST(Disturbance, GustIsDeterministicWithTheStatedStatistics) {
  const Disturbance gust = ParseDisturbance("gust:5,2,42");
  const double duration = 600.0;
  const detail::EeDisturbance a({gust}, 20.0, 9.81, duration), b({gust}, 20.0, 9.81, duration);
  const detail::EeDisturbance other({ParseDisturbance("gust:5,2,43")}, 20.0, 9.81, duration);
  // Same seed, same series, bit for bit; another seed, another series.
  EXPECT_EQ(a.gust_series(), b.gust_series());
  EXPECT_GT((a.gust_series() - other.gust_series()).cwiseAbs().maxCoeff(), 1.0);
  for (double t : {0.0, 0.0004, 1.2345, 77.7}) EXPECT_EQ(a.Force(t), b.Force(t));
  // Between grid points the force is the linear interpolation, so it does not depend on the
  // instants an integrator asks for.
  const double t = 10.0 + 0.25 * kGustGridStep;
  EXPECT_LT((a.Force(t) - (0.75 * a.gust_series().col(10000) + 0.25 * a.gust_series().col(10001))).norm(), 1e-12);
  // RMS per axis: for this Ornstein–Uhlenbeck process (correlation time 1/(2π fc) = 80 ms) over
  // 600 s the estimate's relative standard deviation is sqrt(τ_c / T) ≈ 1.2 %: within 5 % of 5 N.
  // Its autocorrelation at lag τ_c is e^{−1} (within 0.05).
  const Eigen::Matrix3Xd& g = a.gust_series();
  const long lag = std::lround(1.0 / (2.0 * M_PI * 2.0) / kGustGridStep);
  for (int axis = 0; axis < 3; ++axis) {
    const Eigen::VectorXd y = g.row(axis).transpose();
    const double rms = std::sqrt(y.squaredNorm() / y.size());
    const double correlation = y.head(y.size() - lag).dot(y.tail(y.size() - lag)) / (y.size() - lag) / (rms * rms);
    std::printf("gust axis %d: RMS %.4f N, autocorrelation at tau_c %.4f (e^-1 = %.4f)\n", axis, rms, correlation,
                std::exp(-1.0));
    EXPECT_NEAR(rms, 5.0, 0.05 * 5.0);
    EXPECT_NEAR(correlation, std::exp(-1.0), 0.05);
  }
}

TEST(Disturbance, ImpulseIntegratesToJ) {
  const Disturbance pulse = ParseDisturbance("impulse:2,y,1,0.02");
  EXPECT_EQ(pulse.axis, 1);
  EXPECT_EQ(pulse.pulse_duration, 0.02);
  const detail::EeDisturbance hook({pulse}, 20.0, 9.81, 2.0);
  // Simpson on the half sine.
  const int k = 2000;
  const double h = pulse.pulse_duration / k;
  double integral = 0.0;
  for (int j = 0; j <= k; ++j) {
    const double w = (j == 0 || j == k) ? 1.0 : (j % 2 ? 4.0 : 2.0);
    integral += w * hook.Force(1.0 + j * h)[1];
  }
  integral *= h / 3.0;
  EXPECT_NEAR(integral, 2.0, 1e-9);
  EXPECT_EQ(hook.Force(0.999).norm(), 0.0);
  EXPECT_EQ(hook.Force(1.0201).norm(), 0.0);
  EXPECT_EQ(hook.Force(1.01)[0], 0.0);
  EXPECT_NEAR(hook.Force(1.01)[1], M_PI * 2.0 / (2 * 0.02), 1e-9);
  // A payload that would leave the EE without mass is refused.
  EXPECT_THROW(detail::EeDisturbance({ParseDisturbance("payload:-20,1")}, 20.0, 9.81, 2.0), InputError);
}

}  // namespace
}  // namespace cdpm

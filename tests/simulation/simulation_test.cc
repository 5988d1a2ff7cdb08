#include "cdpm/design/simulation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "cdpm/design/inverse_kinematics.h"
#include "cdpm/runtime/input_error.h"

namespace cdpm {
namespace {

const Trajectory& Still() {
  static const Trajectory still = Trajectory::Line(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 10.0);
  return still;
}

double MaxEeDifference(const SimulationSeries& a, const SimulationSeries& b) {
  EXPECT_EQ(a.time.size(), b.time.size());
  return (a.ee_position - b.ee_position).cwiseAbs().maxCoeff();
}

TEST(Simulation, ImplicitAndExplicitIntegratorsAgreeOnASmoothRunAtTheirOrders) {
  // The paper circle from the quasi-static moving state: a smooth run (no slack). RK4 at its
  // stable step (~0.33 ms; its error is O(h⁴)) is the reference. Generalised-α's error is its
  // phase error on the excited EE modes (ω ≲ 100 s⁻¹): ω t · 0.084 (ωh)² ≈ 2e-4 rad over 0.5 s at
  // h = 0.1 ms, times the ~0.2 mm vibration: < 5e-5 mm; and second order: h/4 cuts it by ~16.
  const FeModel model(PaperRobot());
  SimulationOptions options;
  options.duration = 0.5;
  options.start = StartState::kMoving;
  options.integrator = IntegratorKind::kRk4;
  const SimulationResult reference = Simulate(model, PaperCircle(), {}, options);
  options.integrator = IntegratorKind::kGeneralizedAlpha;
  options.steps_per_control_period = 10;
  const SimulationResult ga = Simulate(model, PaperCircle(), {}, options);
  options.steps_per_control_period = 40;
  const SimulationResult ga_fine = Simulate(model, PaperCircle(), {}, options);
  ASSERT_EQ(reference.status, SimulationStatus::kCompleted) << reference.message;
  EXPECT_EQ(reference.summary.slack_events, 0);
  const double vibration = reference.summary.ee_error_max_mm.maxCoeff();
  const double difference = 1e3 * MaxEeDifference(ga.series, reference.series);
  const double difference_fine = 1e3 * MaxEeDifference(ga_fine.series, reference.series);
  std::printf("moving start: EE error %.3g mm; GA (0.1 ms) vs RK4 %.3g mm, GA (25 us) vs RK4 %.3g mm\n",
              vibration, difference, difference_fine);
  EXPECT_GT(vibration, 0.05);
  EXPECT_LT(difference, 5e-5);
  EXPECT_GT(difference / difference_fine, 8.0);
}

TEST(Simulation, ImplicitAndExplicitIntegratorsAgreeOnTheJerkedStartWithSlack) {
  // From rest the reference starts at 0.63 m/s: the cables are jerked and elements go slack. The
  // element law's kink at slack makes every integrator first order there, and this run is
  // sensitive to it: RK4 at h and h/4 differ by ~1 % of the EE motion themselves. So GA and RK4
  // must agree to that level (1 %), at h = 0.1 ms and at the default 1 ms (5 %).
  const FeModel model(PaperRobot());
  SimulationOptions options;
  options.duration = 0.5;
  options.steps_per_control_period = 10;
  const SimulationResult implicit = Simulate(model, PaperCircle(), {}, options);
  options.integrator = IntegratorKind::kRk4;
  options.steps_per_control_period = 1;
  const SimulationResult explicit_rk4 = Simulate(model, PaperCircle(), {}, options);
  ASSERT_EQ(implicit.status, SimulationStatus::kCompleted) << implicit.message;
  ASSERT_EQ(explicit_rk4.status, SimulationStatus::kCompleted) << explicit_rk4.message;
  const double motion = implicit.summary.ee_error_max_mm.maxCoeff() * 1e-3;
  const double difference = MaxEeDifference(implicit.series, explicit_rk4.series);
  std::printf("max EE error %.4g mm; GA (h = 0.1 ms) vs RK4 (h = %.3g ms): %.3g mm; slack events %d, %d\n",
              1e3 * motion, 1e3 * explicit_rk4.summary.time_step_s, 1e3 * difference,
              implicit.summary.slack_events, explicit_rk4.summary.slack_events);
  EXPECT_GT(implicit.summary.slack_events, 0);
  EXPECT_LT(difference, 0.01 * motion);
  EXPECT_GT(motion, 1e-3);
  options.integrator = IntegratorKind::kGeneralizedAlpha;
  const SimulationResult coarse = Simulate(model, PaperCircle(), {}, options);
  const double coarse_difference = MaxEeDifference(coarse.series, explicit_rk4.series);
  std::printf("GA (h = 1 ms) vs RK4: %.3g mm\n", 1e3 * coarse_difference);
  EXPECT_LT(coarse_difference, 0.05 * motion);
}

TEST(Simulation, StationaryEquilibriumStaysPutAndItsMidpointSagIsTheCablesSag) {
  // At rest at the circle's centre without control: nothing moves. With the sag IK the EE is at
  // p; with the seed's massless IK it sits about 13 mm above p (model.md §3).
  const FeModel model(PaperRobot());
  SimulationOptions options;
  options.duration = 1.0;
  const SimulationResult sag = Simulate(model, Still(), {}, options);
  ASSERT_EQ(sag.status, SimulationStatus::kCompleted);
  EXPECT_LT(sag.summary.ee_error_max_mm.maxCoeff(), 1e-5);
  EXPECT_LT(sag.summary.ee_velocity_error_max_mm_s.maxCoeff(), 1e-5);
  EXPECT_EQ(sag.summary.slack_events, 0);
  options.ik = IkMethod::kMassless;
  const SimulationResult massless = Simulate(model, Still(), {}, options);
  EXPECT_NEAR(massless.summary.ee_error_max_mm[2], 13.0, 2.0);
  EXPECT_NEAR(massless.summary.ee_error_mean_mm[2], massless.summary.ee_error_max_mm[2], 1e-6);
  // Cable 1's midpoint hangs below its chord by the parabolic sag (Irvine, Cable Structures,
  // §2.3; a 2 % sag-to-span ratio makes the parabola accurate to ~4e-4): vertically
  // d = w c² cos θ / (8 H) at mid-span (w = ρg per length, c = chord, θ = its inclination,
  // H = the horizontal tension, constant along the cable), i.e. d·cos θ along the normal axis,
  // with no lateral component by symmetry. The lumped chain's nodes lie on that parabola, and for
  // odd n the midpoint is interpolated on the middle element's chord, which is shallower by the
  // factor (1 − 1/n²) — exact for the chain. Tolerance 0.5 % (stretch variation, parabola).
  const int n = model.elements_per_cable();
  const double w = model.mass_per_length(0) * model.gravity();
  const Eigen::Vector3d chord = Eigen::Vector3d::Zero() - model.anchor(0);
  const double c = chord.norm(), cos_theta = chord.head<2>().norm() / c;
  const Equilibrium eq = SolveInverseKinematics(model, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), IkMethod::kSag);
  const Eigen::Vector3d last = (model.NodePosition(eq.x, 0, n) - model.NodePosition(eq.x, 0, n - 1)).normalized();
  const double horizontal = eq.tension_ee_end[0] * last.head<2>().norm();
  const double sag_expected = w * c * c * cos_theta / (8.0 * horizontal) * cos_theta * (1.0 - 1.0 / (n * n));
  const Eigen::Vector3d mid = sag.series.cable1_midpoint.col(0);
  std::printf("cable-1 midpoint (axial, lateral, normal) = %.4g %.4g %.4g mm; parabolic sag %.4g mm\n",
              1e3 * mid[0], 1e3 * mid[1], 1e3 * mid[2], 1e3 * sag_expected);
  EXPECT_NEAR(-mid[2], sag_expected, 0.005 * sag_expected);
  EXPECT_NEAR(mid[1], 0.0, 1e-9);
  EXPECT_NEAR(sag.summary.cable1_midpoint_max_mm[2], -1e3 * mid[2], 1e-9);
  EXPECT_LT(sag.summary.cable1_midpoint_range_mm.maxCoeff(), 1e-6);
}

TEST(Simulation, SlackCablesAreCountedAndTheRunGoesOn) {
  // The EE thrown upwards at 1 m/s: every cable goes slack for a while.
  const FeModel model(PaperRobot());
  const Equilibrium eq =
      SolveInverseKinematics(model, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), IkMethod::kSag);
  SimulationInitialState initial;
  initial.x = eq.x;
  initial.v = Eigen::VectorXd::Zero(model.num_dofs());
  initial.v.tail<3>() << 0.0, 0.0, 1.0;
  SimulationOptions options;
  options.duration = 2.0;
  const SimulationResult r = Simulate(model, Still(), {}, options, &initial);
  ASSERT_EQ(r.status, SimulationStatus::kCompleted) << r.message;
  EXPECT_GT(r.summary.slack_events, 0);
  EXPECT_EQ(r.summary.min_tension_n, 0.0);
  EXPECT_EQ(r.summary.slack_cables.size(), 4u);
  int sum = 0;
  for (int e : r.summary.slack_events_per_cable) sum += e;
  EXPECT_EQ(sum, r.summary.slack_events);
  EXPECT_GT(r.summary.ee_error_max_mm[2], 10.0);
}

TEST(Simulation, SummaryAgreesWithItsSeriesAndFilesHaveTheDocumentedShape) {
  const FeModel model(PaperRobot());
  SimulationOptions options;
  options.duration = 0.2;
  const SimulationResult r = Simulate(model, PaperCircle(), {}, options);
  const SimulationSeries& s = r.series;
  ASSERT_EQ(s.time.size(), 201u);
  EXPECT_DOUBLE_EQ(s.time.back(), 0.2);
  const Eigen::Matrix3Xd e = s.ee_position - s.ee_desired;
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_DOUBLE_EQ(r.summary.ee_error_max_mm[axis], 1e3 * e.row(axis).cwiseAbs().maxCoeff());
    EXPECT_NEAR(r.summary.ee_error_mean_mm[axis], 1e3 * e.row(axis).cwiseAbs().mean(), 1e-9);
    EXPECT_NEAR(r.summary.ee_error_rms_mm[axis], 1e3 * std::sqrt(e.row(axis).squaredNorm() / e.cols()), 1e-9);
  }
  // At t = 0 the EE rests while the circle starts at R ω = 0.2π m/s along y.
  EXPECT_NEAR(r.summary.ee_velocity_error_max_mm_s[1], 200.0 * M_PI, 1e-6);
  const std::string csv = SimulationSeriesToCsv(s);
  std::istringstream lines(csv);
  std::string header, row;
  std::getline(lines, header);
  std::getline(lines, row);
  const auto count = [](const std::string& line) { return std::count(line.begin(), line.end(), ',') + 1; };
  EXPECT_EQ(count(header), 19 + 6 * 4);
  EXPECT_EQ(count(row), count(header));
  const std::string json = SimulationSummaryToJson(r.summary);
  for (const char* key : {"\"ee_error_max_mm\"", "\"ee_error_mean_mm\"", "\"ee_error_rms_mm\"",
                          "\"ee_velocity_error_max_mm_s\"", "\"cable1_midpoint_max_mm\"",
                          "\"min_tension_n\"", "\"slack_events\"", "\"wall_time_s\""})
    EXPECT_NE(json.find(key), std::string::npos) << key;
}

TEST(Simulation, BadOptionsAndControllersAreInputErrors) {
  const FeModel model(PaperRobot());
  SimulationOptions options;
  options.rho_inf = 1.5;
  EXPECT_THROW(Simulate(model, PaperCircle(), {}, options), InputError);
  try {
    options.Validate();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "simulation.rho_inf = 1.5: must be in [0, 1]");
  }
  EXPECT_THROW(Simulate(model, PaperCircle(), {ControllerKind::kSchedule, nullptr}), InputError);
  const GainSchedule rate = LoadGainSchedule(std::string(CDPM_SOURCE_DIR) + "/examples/schedules/example-rate.json");
  EXPECT_THROW(Simulate(model, PaperCircle(), {ControllerKind::kPaper, &rate}), InputError);
  RobotDescription three = PaperRobot();
  three.anchors.pop_back();
  three.cables.pop_back();
  EXPECT_THROW(Simulate(FeModel(three), PaperCircle(), {ControllerKind::kSchedule, &rate}), InputError);
}

}  // namespace
}  // namespace cdpm

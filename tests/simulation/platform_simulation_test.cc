// Simulate() on rigid-platform robots (docs/simulate-command.md, "Rigid platforms"): a pose the
// sag IK holds stays put, the point-mass limit reproduces the point-mass run, the orientation
// error of the summary is the one of the series recomputed from its rotations, and the options a
// platform does not support are input errors.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "cdpm/design/fe_model.h"
#include "cdpm/design/disturbance.h"
#include "cdpm/design/platform_model.h"
#include "cdpm/design/platform_sag_ik.h"
#include "cdpm/design/simulation.h"
#include "cdpm/runtime/gain_schedule.h"
#include "cdpm/runtime/input_error.h"
#include "cdpm/runtime/robot_description.h"
#include "model/platform_test_util.h"

namespace cdpm {
namespace {

RobotDescription Cogiro(int elements) {
  RobotDescription robot = LoadRobotFile(std::string(CDPM_SOURCE_DIR) + "/examples/robots/cogiro.json");
  robot.elements_per_cable = elements;
  return robot;
}

TEST(PlatformSimulation, APoseTheSagIkHoldsStaysPut) {
  const PlatformModel model(Cogiro(4));
  const Eigen::Vector3d tilt(0.05, -0.03, 0.1);
  const Trajectory hold = Trajectory::Hold({1.0, -0.5, 2.0}, 1.0).WithConstantOrientation(tilt);
  SimulationOptions options;
  options.ik = IkMethod::kSag;
  const SimulationResult result = Simulate(model, hold, {}, options);
  ASSERT_EQ(result.status, SimulationStatus::kCompleted) << result.message;
  const SimulationSummary& s = result.summary;
  std::printf("held pose: EE error max %.3g %.3g %.3g mm, orientation %.3g %.3g %.3g mrad\n", s.ee_error_max_mm[0],
              s.ee_error_max_mm[1], s.ee_error_max_mm[2], s.ee_orientation_error_max_mrad[0],
              s.ee_orientation_error_max_mrad[1], s.ee_orientation_error_max_mrad[2]);
  // The sag IK certifies its pose within 1e-9 m and 1e-9 rad; the Newton tolerance is 1e-10 m.
  EXPECT_LT(s.ee_error_max_mm.maxCoeff(), 1e-5);
  EXPECT_LT(s.ee_orientation_error_max_mrad.maxCoeff(), 1e-5);
  EXPECT_TRUE(s.platform);
  EXPECT_EQ(s.slack_events, 0);
  // The series' rotation is the held one.
  ASSERT_EQ(result.series.ee_rotation_vector.cols(), static_cast<Eigen::Index>(result.series.time.size()));
  EXPECT_LT((result.series.ee_rotation_vector.rightCols<1>() - tilt).norm(), 1e-8);
}

TEST(PlatformSimulation, PointMassLimitReproducesThePointMassRun) {
  RobotDescription v1 = PaperRobot();
  v1.elements_per_cable = 3;
  const RobotDescription v2 = testing::PointMassLimit(v1);
  const Trajectory circle = Trajectory::Circle(Eigen::Vector3d::Zero(), 1.0, 10.0);
  // Started moving (no velocity jump, so no slack element, where round-off differences grow).
  SimulationOptions options;
  options.duration = 2.0;
  options.start = StartState::kMoving;
  const SimulationResult a = Simulate(FeModel(v1), circle, {}, options);
  const SimulationResult b = Simulate(PlatformModel(v2), circle, {}, options);
  ASSERT_EQ(a.status, SimulationStatus::kCompleted);
  ASSERT_EQ(b.status, SimulationStatus::kCompleted);
  ASSERT_EQ(a.series.time.size(), b.series.time.size());
  const double difference = (a.series.ee_position - b.series.ee_position).cwiseAbs().maxCoeff();
  const double tension = (a.series.tension_ee_end - b.series.tension_ee_end).cwiseAbs().maxCoeff();
  std::printf("point-mass limit along the circle: max EE difference %.3g m, EE-end tension %.3g N (EE error %.4g mm)\n",
              difference, tension, a.summary.ee_error_max_mm.maxCoeff());
  // The two sag IKs agree to their 1e-9 m certificates: so do the runs.
  EXPECT_LT(difference, 1e-8);
  EXPECT_LT(tension, 1e-3);
  EXPECT_EQ(a.summary.slack_events, 0);
  EXPECT_GT(a.summary.ee_error_max_mm.maxCoeff(), 1e-3);  // there is a motion to compare
}

TEST(PlatformSimulation, OrientationErrorsAreTheSeriesRotationsAgainstTheTrajectory) {
  const RobotDescription robot = Cogiro(3);
  const PlatformModel model(robot);
  const Trajectory tour = Trajectory::Waypoints({0.0, 3.0}, {{-1.0, -0.5, 2.0}, {1.0, 0.5, 2.5}})
                              .WithOrientationWaypoints({0.0, 3.0}, {{0.0, 0.0, 0.0}, {0.04, -0.02, 0.12}});
  SimulationOptions options;
  options.output_interval = 0.0;  // every control period: the series holds every instant summarised
  const SimulationResult result = Simulate(model, tour, {}, options);
  ASSERT_EQ(result.status, SimulationStatus::kCompleted) << result.message;
  const SimulationSeries& series = result.series;
  Eigen::Vector3d max_error = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < series.time.size(); ++k) {
    const Eigen::Matrix3d R = RotationFromVector(series.ee_rotation_vector.col(k));
    const Eigen::Matrix3d R_des = tour.EvaluateOrientation(series.time[k], robot.platform->orientation).rotation;
    const Eigen::Vector3d error = RotationVector(R_des.transpose() * R);
    EXPECT_LT((error - series.ee_orientation_error.col(k)).norm(), 1e-12);
    max_error = max_error.cwiseMax(error.cwiseAbs());
  }
  const SimulationSummary& s = result.summary;
  std::printf("moving platform: EE error max %.3g %.3g %.3g mm, orientation %.3g %.3g %.3g mrad\n",
              s.ee_error_max_mm[0], s.ee_error_max_mm[1], s.ee_error_max_mm[2], s.ee_orientation_error_max_mrad[0],
              s.ee_orientation_error_max_mrad[1], s.ee_orientation_error_max_mrad[2]);
  EXPECT_LT((1e3 * max_error - s.ee_orientation_error_max_mrad).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_GT(s.ee_orientation_error_max_mrad.maxCoeff(), 0.0);
  // The files carry the orientation: CSV columns and JSON keys.
  const std::string csv = SimulationSeriesToCsv(series);
  EXPECT_NE(csv.find("ee_orientation_error_z_mrad"), std::string::npos);
  EXPECT_NE(SimulationSummaryToJson(s).find("\"ee_orientation_error_rms_mrad\""), std::string::npos);
}

// A hand-built rate schedule for a held pose: integral force feedback K_T = −k I (the winch pays
// out when its cable's tension rises) with a small leak, at the sag IK's configuration.
// With a non-empty k_v (N × 6) the schedule measures the platform's twist (ee-velocity).
GainSchedule HeldPoseSchedule(const PlatformModel& model, const Eigen::Vector3d& p, const Eigen::Matrix3d& R,
                              double k, double duration, const Eigen::MatrixXd& k_v = {}) {
  const PlatformIkResult ik = SolvePlatformSagIk(model, p, R);
  ScheduleData data;
  data.robot = model.robot();
  data.actuator = ActuatorKind::kRate;
  data.s_min = 0.0;
  data.s_max = duration;
  data.provenance.goal = "hand-built";
  data.provenance.solver = "none";
  data.provenance.elements_per_cable = model.elements_per_cable();
  const int N = model.num_cables();
  for (double s : {0.0, duration}) {
    ScheduleSample sample;
    sample.s = s;
    sample.ee_position = p;
    sample.ee_orientation = RotationVector(R);  // a platform schedule records its pose
    sample.lengths = ik.equilibrium.L;
    sample.tensions_ref = ik.equilibrium.tension_ee_end;
    sample.K_T = -k * Eigen::MatrixXd::Identity(N, N);
    sample.K_L = Eigen::VectorXd::Constant(N, 0.5);
    if (k_v.size() > 0) {
      data.sensors.ee_velocity = true;
      sample.K_V = k_v;
      sample.ee_velocity_ref = Eigen::VectorXd::Zero(6);  // the pose is held
    }
    data.samples.push_back(sample);
  }
  return GainSchedule::FromData(std::move(data));
}

// The runtime's VibrationController needs only the EE-end tensions and the winch offsets, so a
// time schedule drives a platform robot unchanged: with the right sign its integral force feedback
// damps the vibration an impulse on the platform causes; with the wrong sign it does not.
TEST(PlatformSimulation, ATimeScheduleDampsTheVibrationOfAnImpulseOnThePlatform) {
  const PlatformModel model(Cogiro(4));
  const Eigen::Vector3d p(1.0, -0.5, 2.0), tilt(0.05, -0.03, 0.1);
  const Trajectory hold = Trajectory::Hold(p, 4.0).WithConstantOrientation(tilt);
  SimulationOptions options;
  options.disturbances = {ParseDisturbance("impulse:5,x,0.5")};
  options.record_series = false;
  const SimulationResult open = Simulate(model, hold, {}, options);
  ASSERT_EQ(open.status, SimulationStatus::kCompleted) << open.message;
  double caused[2] = {0.0, 0.0};
  for (int sign : {1, -1}) {
    const GainSchedule schedule = HeldPoseSchedule(model, p, RotationFromVector(tilt), sign * 3e-4, 4.0);
    SimulationController controller;
    controller.kind = ControllerKind::kSchedule;
    controller.schedule = &schedule;
    const SimulationResult closed = Simulate(model, hold, controller, options);
    caused[sign > 0 ? 0 : 1] = closed.status == SimulationStatus::kCompleted ? closed.summary.caused_rms_mm[0] : INFINITY;
    if (sign > 0) {
      ASSERT_EQ(closed.status, SimulationStatus::kCompleted) << closed.message;
      EXPECT_GT(closed.summary.winch_rate_peak_m_s, 0.0);
    }
  }
  std::printf("impulse 5 N s along x on the held platform: caused x RMS %.4g mm without control, %.4g mm with "
              "K_T = -3e-4 I, %.4g mm with the wrong sign\n",
              open.summary.caused_rms_mm[0], caused[0], caused[1]);
  EXPECT_LT(caused[0], 0.7 * open.summary.caused_rms_mm[0]);
  EXPECT_GT(caused[1], open.summary.caused_rms_mm[0]);
}

// The ee-velocity sensor of a platform is its twist [v_G; ω]: with K_V = 0 the run is the
// tension-only run bit for bit; gains on the angular columns alone change it (ω reaches the law;
// the law's value for a given twist is checked in tests/runtime/platform_velocity_schedule_test).
TEST(PlatformSimulation, TheEeVelocitySensorFeedsBackTheTwist) {
  const PlatformModel model(Cogiro(4));
  const int N = model.num_cables();
  const Eigen::Vector3d p(1.0, -0.5, 2.0), tilt(0.05, -0.03, 0.1);
  const Trajectory hold = Trajectory::Hold(p, 2.0).WithConstantOrientation(tilt);
  SimulationOptions options;
  options.disturbances = {ParseDisturbance("impulse:5,y,0.2")};
  const Eigen::Matrix3d R = RotationFromVector(tilt);
  auto run = [&](const GainSchedule& schedule) {
    SimulationController controller;
    controller.kind = ControllerKind::kSchedule;
    controller.schedule = &schedule;
    return Simulate(model, hold, controller, options);
  };
  const SimulationResult tension_only = run(HeldPoseSchedule(model, p, R, 3e-4, 2.0));
  const SimulationResult zero = run(HeldPoseSchedule(model, p, R, 3e-4, 2.0, Eigen::MatrixXd::Zero(N, 6)));
  Eigen::MatrixXd k_v = Eigen::MatrixXd::Zero(N, 6);
  for (int i = 0; i < N; ++i) k_v(i, 3 + i % 3) = (i % 2 ? 0.05 : -0.05);  // [m/rad]: ω only
  const SimulationResult angular = run(HeldPoseSchedule(model, p, R, 3e-4, 2.0, k_v));
  for (const SimulationResult* r : {&tension_only, &zero, &angular}) {
    ASSERT_EQ(r->status, SimulationStatus::kCompleted) << r->message;
  }
  EXPECT_TRUE(zero.summary.ee_error_rms_mm == tension_only.summary.ee_error_rms_mm);
  EXPECT_TRUE(zero.summary.ee_orientation_error_rms_mrad == tension_only.summary.ee_orientation_error_rms_mrad);
  EXPECT_GT((angular.summary.ee_orientation_error_rms_mrad - tension_only.summary.ee_orientation_error_rms_mrad)
                .cwiseAbs()
                .maxCoeff(),
            1e-6);
  std::printf("impulse 5 N s along y, held platform: orientation RMS %.6g / %.6g / %.6g mrad (tension only), "
              "%.6g / %.6g / %.6g mrad (with K_V on ω)\n",
              tension_only.summary.ee_orientation_error_rms_mrad[0], tension_only.summary.ee_orientation_error_rms_mrad[1],
              tension_only.summary.ee_orientation_error_rms_mrad[2], angular.summary.ee_orientation_error_rms_mrad[0],
              angular.summary.ee_orientation_error_rms_mrad[1], angular.summary.ee_orientation_error_rms_mrad[2]);
}

TEST(PlatformSimulation, UnsupportedOptionsAreInputErrors) {
  const Trajectory hold = Trajectory::Hold({0.0, 0.0, 2.0}, 0.1);
  SimulationOptions rk4;
  rk4.integrator = IntegratorKind::kRk4;
  EXPECT_THROW(Simulate(PlatformModel(Cogiro(2)), hold, {}, rk4), InputError);
  RobotDescription consistent = Cogiro(2);
  consistent.mass_model = MassModel::kConsistent;
  EXPECT_THROW(Simulate(PlatformModel(consistent), hold, {}), InputError);
  // A point-mass run keeps its JSON keys (no orientation keys).
  const SimulationResult point = Simulate(FeModel(PaperRobot()), Trajectory::Hold({0, 0, 0}, 0.01), {});
  EXPECT_EQ(SimulationSummaryToJson(point.summary).find("orientation"), std::string::npos);
  EXPECT_EQ(point.series.ee_orientation_error.cols(), 0);
}

}  // namespace
}  // namespace cdpm

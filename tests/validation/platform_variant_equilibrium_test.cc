// The platform's equilibrium under a schedule's interpolated lengths, as validate's robustness
// variants solve it (NominalModel::AtLengths), at the points of schedules/cogiro.json where it did
// not converge before (issue 14: from the neighbouring point's state, 0.27 m away, Newton stopped
// after 100 iterations or at a singular tangent). Each solution is checked by an independent
// recomputation of the forces (Hooke's law per element, written out here), the closed loop there
// with the schedule's gains must be strictly stable (what validate measures; the variants' damping
// misses its floors and is not required), and the solver's continuation from the old, far start
// must reach the same equilibrium.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "cdpm/design/actuator_model.h"
#include "cdpm/design/closed_loop.h"
#include "cdpm/design/scheduled_gains.h"
#include "cdpm/design/nominal_model.h"
#include "cdpm/design/platform_statics.h"
#include "cdpm/design/trajectory.h"
#include "cdpm/design/trajectory_target.h"
#include "cdpm/runtime/gain_schedule.h"
#include "cdpm/runtime/input_error.h"
#include "cdpm/runtime/schedule_interpolator.h"

namespace cdpm {
namespace {

std::string Source(const std::string& relative) { return std::string(CDPM_SOURCE_DIR) + "/" + relative; }

// max |net force| over the interior nodes and the platform, and |net moment about G| divided by
// max(1 m, max |b_i|), recomputed from the node positions: element tension EA (chord − l)/l when
// taut, interior nodes weighing ρ l g, the platform m g plus every end node's ρ l g / 2.
double IndependentResidual(const PlatformModel& model, const PlatformState& q, const Eigen::VectorXd& L,
                           const PlatformWrench& external) {
  const int N = model.num_cables(), n = model.elements_per_cable();
  const Eigen::Vector3d down(0.0, 0.0, -model.gravity());
  const RigidPlatform& platform = model.platform();
  Eigen::Vector3d force = external.force + model.platform_mass() * down, moment = external.moment;
  double worst = 0.0, rho_b = 1.0;
  for (int i = 0; i < N; ++i) {
    const double l = L[i] / n, ea = model.axial_stiffness(i), w = model.mass_per_length(i) * l;
    const Eigen::Vector3d lever = q.rotation * platform.attachments[i];
    rho_b = std::max(rho_b, platform.attachments[i].norm());
    auto node = [&](int k) -> Eigen::Vector3d {
      if (k == 0) return model.anchor(i);
      if (k == n) return q.position + lever;
      return q.nodes.segment<3>(model.NodeDof(i, k));
    };
    // pull[k]: the force element k exerts on its node k (towards node k − 1).
    auto pull = [&](int k) -> Eigen::Vector3d {
      const Eigen::Vector3d d = node(k - 1) - node(k);
      const double chord = d.norm();
      return chord > l ? Eigen::Vector3d(ea * (chord - l) / l * d / chord) : Eigen::Vector3d::Zero();
    };
    for (int k = 1; k < n; ++k) worst = std::max(worst, (pull(k) - pull(k + 1) + w * down).cwiseAbs().maxCoeff());
    const Eigen::Vector3d at_attachment = pull(n) + 0.5 * w * down;
    force += at_attachment;
    moment += lever.cross(at_attachment);
  }
  return std::max({worst, force.cwiseAbs().maxCoeff(), moment.cwiseAbs().maxCoeff() / rho_b});
}

struct Case {
  const char* variant;  // "same robot" (the winch lags), "mass -20%", "elements x2"
  double s;             // where AtLengths failed from the neighbour's state
  double s_before;      // that neighbour
};

// validate's robustness points are the samples and the midpoints (3rd of 4 between); elements x2
// at the samples only. The points found failing on main (validate --schedule schedules/cogiro.json).
const Case kCases[] = {{"same robot", 8.0 + 0.8 / 3, 8.0}, {"same robot", 12.0, 11.6},
                       {"mass -20%", 32.0 / 3, 10.0 + 0.8 / 3}, {"mass -20%", 12.0, 11.6},
                       {"mass -20%", 13.6, 40.0 / 3}, {"elements x2", 10.0 / 3, 8.0 / 3},
                       {"elements x2", 14.0 / 3, 4.0}, {"elements x2", 12.0, 34.0 / 3},
                       {"elements x2", 44.0 / 3, 14.0}};

class CogiroVariantEquilibrium : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    schedule_ = new GainSchedule(LoadGainSchedule(Source("schedules/cogiro.json")));
    trajectory_ = new Trajectory(LoadTrajectoryFile(Source("examples/trajectories/cogiro-tour.json")));
  }
  static void TearDownTestSuite() {
    delete schedule_;
    delete trajectory_;
  }
  static RobotDescription Robot(const std::string& variant) {
    RobotDescription robot = schedule_->data().robot;
    if (variant == "mass -20%") robot.ee_mass *= 0.8;
    if (variant == "elements x2") robot.elements_per_cable *= 2;
    return robot;
  }
  static ScheduleEvaluation Evaluation(double s) {
    ScheduleWorkspace workspace(*schedule_);
    ScheduleEvaluation evaluation(*schedule_);
    Evaluate(*schedule_, s, &workspace, &evaluation);
    return evaluation;
  }
  static Eigen::VectorXd Lengths(double s) { return Evaluation(s).lengths; }
  static PlatformWrench Inertial(const PlatformModel& model, const NominalTarget& target) {
    return PlatformInertialWrench(model, target.rotation,
                                  {target.acceleration, target.angular_velocity, target.angular_acceleration});
  }
  static GainSchedule* schedule_;
  static Trajectory* trajectory_;
};
GainSchedule* CogiroVariantEquilibrium::schedule_ = nullptr;
Trajectory* CogiroVariantEquilibrium::trajectory_ = nullptr;

TEST_F(CogiroVariantEquilibrium, PreviouslyFailingPointsConvergeToTheEquilibrium) {
  const StructuralDamping damping{schedule_->data().provenance.structural_alpha,
                                  schedule_->data().provenance.structural_beta};
  int beyond_newton = 0;
  for (const Case& c : kCases) {
    SCOPED_TRACE(std::string(c.variant) + " at s = " + std::to_string(c.s));
    const RobotDescription robot = Robot(c.variant);
    const NominalModel model(robot);
    const NominalTarget target = TrajectoryTarget(*trajectory_, c.s, robot);
    const Eigen::VectorXd L = Lengths(c.s);
    const NominalPoint point = model.AtLengths(L, target, damping);
    ASSERT_TRUE(point.platform.has_value());
    const PlatformEquilibrium& eq = *point.platform;
    EXPECT_EQ(eq.L, L);
    EXPECT_LE(eq.residual, eq.tolerance);
    EXPECT_LE(IndependentResidual(model.platform(), eq.state, L, eq.external), eq.tolerance);
    // The model error moves G by millimetres, not by a trajectory step (mass −20 %: 1.9–3.2 mm).
    EXPECT_LT((eq.state.position - target.position).norm(), 5e-3);
    // What validate measures there now: the closed loop with the schedule's gains is strictly
    // stable (the same robot with the 20 ms winch lag; its min EE damping misses the floors,
    // README "Beyond the seed", and is not required here).
    const ScheduleData& data = schedule_->data();
    const ActuatorModel actuator{data.actuator, std::string(c.variant) == "same robot" ? 0.02 : data.winch_lag};
    const ClosedLoopFigures figures =
        AnalyzeClosedLoop(point.linear, actuator, GainsOf(Evaluation(c.s)), data.design->participation_min);
    EXPECT_LT(figures.spectral_abscissa, 0.0);
    EXPECT_GT(figures.num_ee_modes, 0);

    // The old start, the neighbour's equilibrium: the solver's continuation reaches the same one.
    const NominalTarget before = TrajectoryTarget(*trajectory_, c.s_before, robot);
    const NominalPoint neighbour = model.AtLengths(Lengths(c.s_before), before, damping);
    PlatformEquilibriumOptions options;
    options.external = Inertial(model.platform(), target);
    const PlatformEquilibrium far = SolvePlatformEquilibrium(model.platform(), L, neighbour.platform->state, options);
    EXPECT_LE(IndependentResidual(model.platform(), far.state, L, far.external), far.tolerance);
    EXPECT_LT((far.state.position - eq.state.position).norm(), 1e-9);
    EXPECT_LT((far.state.rotation - eq.state.rotation).cwiseAbs().maxCoeff(), 1e-9);
    std::printf("%s, s = %.4f s: %d iterations from the pose, %d from the neighbour's state\n", c.variant, c.s,
                eq.iterations, far.iterations);
    beyond_newton += far.iterations > PlatformEquilibriumOptions{}.max_iterations ? 1 : 0;
  }
  // Newton alone gives up after max_iterations: these starts need the continuation.
  EXPECT_GT(beyond_newton, 0);
}

// Lengths three times the chords on massless single-element cables: every cable is slack at the
// start and the tangent has no stiffness anywhere near it, so neither Newton nor the continuation
// can move (an elastic equilibrium exists only with the platform dropped until the cables are
// taut, metres below the floor): a one-line error naming the start pose.
TEST_F(CogiroVariantEquilibrium, NoReachableEquilibriumNamesThePose) {
  RobotDescription robot = Robot("same robot");
  robot.elements_per_cable = 1;
  const PlatformModel model(robot);
  const NominalTarget target = TrajectoryTarget(*trajectory_, 10.0, robot);
  const PlatformState start = model.StraightState(target.position, target.rotation);
  Eigen::VectorXd L(model.num_cables());
  for (int i = 0; i < model.num_cables(); ++i) L[i] = 3.0 * (model.anchor(i) - model.NodePosition(start, i, 1)).norm();
  try {
    SolvePlatformEquilibrium(model, L, start);
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    EXPECT_NE(what.find("static equilibrium (platform): no equilibrium found from the start pose p = ("),
              std::string::npos) << what;
    EXPECT_NE(what.find("Newton: singular tangent"), std::string::npos) << what;
    EXPECT_NE(what.find("continuation"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace cdpm

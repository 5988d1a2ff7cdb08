// Why validate's paper circle starts smoothly (docs/validate-command.md, "The circle's start"): on
// the seed's circle, which starts from rest at 0.63 m/s, the stored workspace schedule's residual
// in z is above its zero-gain run's. The residual over 5–10 s of the circle
// started from rest is the cable swing excited by the velocity jump at t = 0, the same for any
// gains, and without that jump the schedule beats the zero-gain run on every axis. Runs as
// validate does (n = 5, the schedules' β, sag IK), prints the table the docs quote.
#include <gtest/gtest.h>

#include <cstdio>
#include <set>
#include <string>

#include "cdpm/design/fe_model.h"
#include "cdpm/design/nominal_point.h"
#include "cdpm/design/simulation.h"
#include "cdpm/design/trajectory.h"
#include "cdpm/runtime/gain_schedule.h"
#include "cdpm/runtime/workspace_schedule.h"

namespace cdpm {
namespace {

const std::string kDir = std::string(CDPM_SOURCE_DIR) + "/schedules/";

// validate's residual (workspace_validation_runs.cc), written again here as an independent
// check: RMS over t >= from of the EE error minus its centred 1 s moving average [mm].
Eigen::Vector3d ResidualMm(const SimulationSeries& series, double from) {
  const long count = static_cast<long>(series.time.size());
  const Eigen::Matrix3Xd e = series.ee_position - series.ee_desired;
  const double dt = (series.time.back() - series.time.front()) / static_cast<double>(count - 1);
  const long half = std::lround(0.5 / dt);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int used = 0;
  for (long k = 0; k < count; ++k) {
    if (series.time[static_cast<std::size_t>(k)] < from) continue;
    const long lo = std::max(0L, k - half), hi = std::min(count - 1, k + half);
    const Eigen::Vector3d mean = e.middleCols(lo, hi - lo + 1).rowwise().mean();
    sum += (e.col(k) - mean).cwiseAbs2();
    ++used;
  }
  return 1e3 * (sum / used).cwiseSqrt();
}

struct Runner {
  const FeModel& model;
  Eigen::Vector3d operator()(const char* name, const Trajectory& trajectory, const SimulationController& controller,
                             double duration, double from, StartState start = StartState::kRest) const {
    SimulationOptions so;
    so.ik = IkMethod::kSag;
    so.record_series = true;
    so.twin_threads = 1;
    so.duration = duration;
    so.start = start;
    const SimulationResult run = Simulate(model, trajectory, controller, so);
    EXPECT_EQ(run.status, SimulationStatus::kCompleted) << name << ": " << run.message;
    const Eigen::Vector3d r = ResidualMm(run.series, from);
    std::printf("%-52s residual x / y / z %.3f / %.3f / %.3f mm\n", name, r[0], r[1], r[2]);
    return r;
  }
};

WorkspaceSchedule WithZeroGains(WorkspaceScheduleData data) {
  for (WorkspaceNode& node : data.nodes) {
    if (!node.feasible) continue;
    node.K_T.setZero();
    node.K_L.setZero();
  }
  return WorkspaceSchedule::FromData(std::move(data));
}

SimulationController Workspace(const WorkspaceSchedule& w) {
  SimulationController c;
  c.kind = ControllerKind::kSchedule;
  c.workspace = &w;
  return c;
}

SimulationController Time(const GainSchedule& g) { return SimulationController{ControllerKind::kSchedule, &g}; }

TEST(CircleStartTransient, SwingFromTheStartNotTheGains) {
  const WorkspaceSchedule w = LoadWorkspaceSchedule(kDir + "paper-workspace.json");
  const GainSchedule p = LoadGainSchedule(kDir + "paper-circle-max-damping.json");
  const WorkspaceSchedule w0 = WithZeroGains(w.data());
  const FeModel model(w.data().robot);
  const Runner run{model};
  const Trajectory circle = PaperCircle();
  // P's gains on W's nominal: the time schedule's samples with W's L_nom, T_ref at p(t_k), a(t_k).
  ScheduleData mixed = p.data(), halved = p.data();
  WorkspaceEvaluation at(w);
  for (ScheduleSample& sample : mixed.samples) {
    const TrajectoryPoint q = circle.Evaluate(sample.s);
    EvaluateWorkspace(w, q.position, q.acceleration, &at);
    sample.lengths = at.lengths;
    sample.tensions_ref = at.tensions_ref;
  }
  for (ScheduleSample& sample : halved.samples) {
    sample.K_T *= 0.5;
    sample.K_L *= 0.5;
  }
  const GainSchedule p_on_w = GainSchedule::FromData(mixed), p_half = GainSchedule::FromData(halved);

  const Eigen::Vector3d with = run("W, from rest, 5-10 s", circle, Workspace(w), 0, 5);
  const Eigen::Vector3d without = run("W zero gains, from rest, 5-10 s", circle, Workspace(w0), 0, 5);
  const Eigen::Vector3d time_schedule = run("P, from rest, 5-10 s", circle, Time(p), 0, 5);
  const Eigen::Vector3d p_gains = run("W's nominal, P's gains, from rest, 5-10 s", circle, Time(p_on_w), 0, 5);
  const Eigen::Vector3d half = run("P, gains halved, from rest, 5-10 s", circle, Time(p_half), 0, 5);
  // The start from rest fails the comparison whatever the gains: why validate's circle starts
  // smoothly (WorkspaceValidationOptions::circle_ramp_time, 2 s: the ramped run below).
  EXPECT_GT(with[2], without[2]);
  // The with-control z residual of that window hardly depends on the gains (within 5 %).
  for (const Eigen::Vector3d& other : {time_schedule, p_gains, half}) {
    EXPECT_NEAR(other[2], with[2], 0.05 * with[2]);
  }
  // Without the velocity jump at t = 0 the schedule beats the zero-gain run on every axis: a
  // 12 s circle whose speed ramps up over 2 s, from 6 s on; and the second period from rest.
  const Trajectory ramped = Trajectory::RampedCircle(Eigen::Vector3d::Zero(), 1.0, 10.0, 0.0, 2.0, "ramped-circle");
  const Eigen::Vector3d ramp_with = run("W, ramped circle, 6-12 s", ramped, Workspace(w), 12, 6);
  const Eigen::Vector3d ramp_without = run("W zero gains, ramped circle, 6-12 s", ramped, Workspace(w0), 12, 6);
  const Eigen::Vector3d late_with = run("W, from rest, 20 s, 10-20 s", circle, Workspace(w), 20, 10);
  const Eigen::Vector3d late_without = run("W zero gains, from rest, 20 s, 10-20 s", circle, Workspace(w0), 20, 10);
  run("W, moving start, 5-10 s", circle, Workspace(w), 0, 5, StartState::kMoving);
  run("W zero gains, moving start, 5-10 s", circle, Workspace(w0), 0, 5, StartState::kMoving);
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_LT(ramp_with[axis], ramp_without[axis]) << "axis " << axis;
    EXPECT_LT(late_with[axis], late_without[axis]) << "axis " << axis;
  }
}

}  // namespace
}  // namespace cdpm

// DesignSchedule: the phases of design_phases.h in order, timed; and the options' rules.
#include "cdpm/design/schedule_synthesis.h"

#include <chrono>
#include <cmath>
#include <type_traits>

#include "cdpm/design/number_format.h"
#include "cdpm/design/trajectory_target.h"
#include "cdpm/runtime/input_error.h"
#include "design_phases.h"

namespace cdpm {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

template <typename F>
void Timed(double* seconds, const F& f) {
  const Clock::time_point start = Clock::now();
  f();
  *seconds = SecondsSince(start);
}

template <typename T>
[[noreturn]] void FailOption(const char* field, T value, const std::string& rule) {
  std::string text;
  if constexpr (std::is_floating_point_v<T>) {
    text = FormatShortest(value);
  } else {
    text = std::to_string(value);
  }
  throw InputError(std::string("design.") + field + " = " + text + ": " + rule);
}

}  // namespace

void DesignOptions::Validate() const {
  if (samples < 2) FailOption("samples", samples, "must be >= 2");
  if (threads < 1) FailOption("threads", threads, "must be >= 1");
  if (!(std::isfinite(nominal_length_tolerance) && nominal_length_tolerance >= 0.0)) {
    FailOption("nominal_length_tolerance", nominal_length_tolerance, "must be a finite number >= 0");
  }
  if (structural_beta && !(std::isfinite(*structural_beta) && *structural_beta >= 0.0)) {
    FailOption("structural_beta", *structural_beta, "must be a finite number >= 0");
  }
  if (!(std::isfinite(reach_margin) && reach_margin >= 0.0 && reach_margin <= 1.0)) {
    FailOption("reach_margin", reach_margin, "must be in [0, 1]");
  }
  if (!(smoothing_threshold > 0.0)) FailOption("smoothing_threshold", smoothing_threshold, "must be > 0");
  if (!(smoothing_max_loss >= 0.0 && smoothing_max_loss < 1.0)) {
    FailOption("smoothing_max_loss", smoothing_max_loss, "must be in [0, 1)");
  }
  if (smoothing_passes < 0) FailOption("smoothing_passes", smoothing_passes, "must be >= 0");
  if (repair_rounds < 0) FailOption("repair_rounds", repair_rounds, "must be >= 0");
  if (!(jump_threshold > 0.0)) FailOption("jump_threshold", jump_threshold, "must be > 0");
  if (baseline && actuator.kind == ActuatorKind::kRate &&
      !(std::isfinite(baseline_leak) && baseline_leak > 0.0)) {
    FailOption("baseline_leak", baseline_leak, "must be > 0 for the rate actuator");
  }
  actuator.Validate();
  synthesis.Validate();
  if (synthesis.goal == SynthesisGoal::kMinVibration && synthesis.vibration.tension > 0.0 &&
      actuator.kind != ActuatorKind::kRate) {
    FailOption("synthesis.vibration.tension", synthesis.vibration.tension,
               "needs the rate actuator (with length the EE-end tensions depend on the gains)");
  }
}

ScheduleDesign DesignSchedule(const RobotDescription& robot, const Trajectory& trajectory,
                              const DesignOptions& options,
                              const DesignProgressCallback& progress) {
  options.Validate();
  CheckTrajectoryFitsRobot(trajectory, robot, "trajectory");
  // A platform's linearisation has no anchor-end tension rows (its EE velocity is the 6-dof
  // twist, first_order_plant.h).
  if (robot.platform && options.synthesis.sensors.anchor_tension) {
    throw InputError("design.sensors = " + options.synthesis.sensors.ListName() +
                     ": a rigid platform (robot version 2) has no anchor-tension sensor in this "
                     "version (use ee-tension or ee-tension,ee-velocity)");
  }
  const Clock::time_point start = Clock::now();
  detail::DesignState state(robot, trajectory, options, progress);
  ScheduleDesign& design = state.design;
  design.threads = options.threads;
  detail::ChooseStructuralDamping(&state);
  Timed(&design.wall_time_s.nominal, [&] {
    detail::ComputeNominals(&state);
    detail::RefineSamples(&state);
    detail::ChooseTargets(&state);
  });
  Timed(&design.wall_time_s.synthesis, [&] {
    options.baseline ? detail::RunBaseline(&state) : detail::RunChains(&state);
    if (!options.baseline && detail::CapTargetsAtReach(&state)) detail::RunChains(&state);
  });
  Timed(&design.wall_time_s.smoothing, [&] {
    const bool smooth = !options.baseline && state.plan.count >= 3;
    for (int pass = 0; pass < options.smoothing_passes && smooth; ++pass) {
      if (!detail::SmoothingPass(&state, pass)) break;
    }
  });
  Timed(&design.wall_time_s.validation, [&] {
    detail::FillSchedule(&state);
    detail::Check(&state);
    for (int round = 0; round < options.repair_rounds && !options.baseline; ++round) {
      if (!detail::RepairIntervals(&state, round)) break;
      detail::FillSchedule(&state);
      detail::Check(&state);
    }
  });
  detail::Judge(&state);
  detail::FillProvenance(&state);
  design.wall_time_s.total = SecondsSince(start);
  return std::move(design);
}

}  // namespace cdpm

// cdpm-design modes: the equilibrium at a point (or a pose, for a rigid platform) and the natural
// frequencies with their EE participation (docs/modes-command.md).
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "arg_parser.h"
#include "cdpm/design/fe_model.h"
#include "cdpm/design/inverse_kinematics.h"
#include "cdpm/design/linearization.h"
#include "cdpm/design/modal_analysis.h"
#include "cdpm/design/platform_linearization.h"
#include "cdpm/design/platform_sag_ik.h"
#include "cdpm/design/platform_statics.h"
#include "cdpm/design/schedule_validation.h"
#include "cdpm/design/trajectory_target.h"
#include "cdpm/runtime/input_error.h"
#include "cdpm/runtime/robot_description.h"
#include "cdpm/runtime/schedule_interpolator.h"
#include "command.h"
#include "enum_choices.h"
#include "option_limits.h"
#include "schedule_context_flags.h"

namespace cdpm::cli {
namespace {

std::vector<double> ToVector(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

void PrintTable(const FeModel& model, const Eigen::Vector3d& p, IkMethod method,
                const Equilibrium& eq, const IkCertificate& cert, const Modes& modes) {
  const RobotDescription& r = model.robot();
  const Eigen::Vector3d ee = eq.ee_position();
  std::printf("robot %s (%s): N = %d cables, n = %d elements, %s mass, ndof = %d\n",
              r.name.empty() ? "(unnamed)" : r.name.c_str(), RobotFingerprint(r).c_str(),
              model.num_cables(), model.elements_per_cable(), MassModelName(r.mass_model),
              model.num_dofs());
  std::printf("%s IK at p = (%.6g, %.6g, %.6g) m\n", IkMethodName(method), p.x(), p.y(), p.z());
  std::printf("equilibrium: EE at (%.9f, %.9f, %.9f) m, EE - p = (%.4f, %.4f, %.4f) mm, "
              "residual %.2e N\n",
              ee.x(), ee.y(), ee.z(), 1e3 * (ee.x() - p.x()), 1e3 * (ee.y() - p.y()),
              1e3 * (ee.z() - p.z()), eq.residual);
  std::string hanging = cert.hanging_cables.empty() ? "none" : "";
  for (int i : cert.hanging_cables) hanging += (hanging.empty() ? "" : ", ") + std::to_string(i);
  std::printf("IK certificate (%s): |EE - p| %.2e m, KKT residual %.2e (relative), "
              "hanging cables: %s\n\n", cert.method.c_str(), cert.ee_error_m, cert.kkt_residual_rel,
              hanging.c_str());
  std::printf("cable  unstressed L [m]  tension EE end [N]  tension anchor end [N]\n");
  for (int i = 0; i < model.num_cables(); ++i) {
    std::printf("%5d  %16.9f  %18.6f  %22.6f\n", i, eq.L[i], eq.tension_ee_end[i],
                eq.tension_anchor_end[i]);
  }
  std::printf("\nmode  frequency [Hz]  EE participation\n");
  for (int j = 0; j < modes.frequencies_hz.size(); ++j) {
    std::printf("%4d  %14.6f  %16.6f\n", j + 1, modes.frequencies_hz[j], modes.ee_participation[j]);
  }
}

std::vector<double> ToVector(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

// Where the modes are computed: the robot, the IK method and the desired motion (position, and a
// platform's orientation with the inertial terms), from the flags or from a schedule at --s.
struct ModesPoint {
  RobotDescription robot;
  IkMethod method = IkMethod::kMassless;
  NominalTarget target;
  Eigen::Vector3d orientation = Eigen::Vector3d::Zero();  // a platform's: the rotation vector of target.rotation
  nlohmann::json schedule;  // with --schedule: {"file", "s", "trajectory", "notes"}; else null
};

// --schedule F --s S (docs/modes-command.md): the schedule's robot at its trajectory's pose at s
// with the d'Alembert and inertial terms, the IK method of its design record (or --ik).
ModesPoint PointFromSchedule(const ArgParser& parser) {
  for (const char* flag : {"robot", "at", "orientation", "mass", "elements"}) {
    if (parser.Given(flag)) {
      throw InputError(std::string("modes: --") + flag + " is for a point without a schedule; the schedule "
                       "carries its robot and its trajectory gives the pose at --s");
    }
  }
  const std::string path = parser.String("schedule");
  const std::string text = ReadScheduleFile(path);
  const ValidationCheck fingerprint = CheckScheduleFingerprint(text, nullptr);
  if (!fingerprint.passed) throw InputError("modes: " + path + ": " + fingerprint.detail);
  const GainSchedule schedule = ParseGainSchedule(text, path);
  const RunContext context = ContextFromSchedule(parser, &schedule);
  const double s = parser.Number("s", -kOptionLimits.max_scheduling_value, kOptionLimits.max_scheduling_value, "s");
  ScheduleWorkspace workspace(schedule);
  ScheduleEvaluation evaluation(schedule);
  Evaluate(schedule, s, &workspace, &evaluation, kScheduleEePosition);
  if (evaluation.clamped) throw InputError("modes: --s " + parser.String("s") + " is outside the schedule's range");
  ModesPoint point;
  point.robot = schedule.data().robot;
  point.method = context.ik;
  point.target = TrajectoryTarget(context.trajectory, evaluation.s_used, point.robot);
  point.orientation = RotationVector(point.target.rotation);
  point.schedule = {{"file", path}, {"s", evaluation.s_used}, {"trajectory", DescribeTrajectory(context.trajectory)},
                    {"notes", context.notes}};
  return point;
}

// Without --schedule: the robot file (or the paper case) at --at (a platform at --orientation), at rest.
ModesPoint PointFromFlags(const ArgParser& parser) {
  if (parser.Given("s") || parser.Given("trajectory")) {
    throw InputError(std::string("modes: --") + (parser.Given("s") ? "s" : "trajectory") + " needs --schedule");
  }
  ModesPoint point;
  point.robot = parser.Has("robot") ? LoadRobotFile(parser.String("robot")) : PaperRobot();
  if (parser.Has("mass")) {
    point.robot.mass_model = parser.Choice("mass", {"lumped", "consistent"}) == "lumped" ? MassModel::kLumped
                                                                                         : MassModel::kConsistent;
  }
  if (parser.Has("elements")) {
    point.robot.elements_per_cable = parser.Integer("elements", 1, kOptionLimits.max_elements);
  }
  point.target.position = parser.Numbers("at", 3, kOptionLimits.max_position);
  if (parser.Has("ik")) point.method = kIkChoices.Parse(parser, "ik");
  if (!point.robot.platform) {
    if (parser.Has("orientation")) {
      throw InputError("modes: --orientation: the robot has a point-mass EE (robot file version 1), "
                       "no orientation");
    }
    return point;
  }
  point.orientation = parser.Has("orientation") ? Eigen::Vector3d(parser.Numbers("orientation", 3, M_PI))
                                                : point.robot.platform->orientation;
  if (!(point.orientation.norm() <= M_PI)) {
    throw InputError("modes: --orientation: expected a rotation vector of angle <= pi rad, got angle " +
                     std::to_string(point.orientation.norm()));
  }
  point.target.rotation = RotationFromVector(point.orientation);
  return point;
}

// The schedule's line of the table: where along it, from which context.
void PrintSchedulePoint(const ModesPoint& point) {
  if (point.schedule.is_null()) return;
  const NominalTarget& t = point.target;
  std::printf("schedule %s at s = %.6g s (trajectory %s): a = (%.4g, %.4g, %.4g) m/s^2",
              point.schedule["file"].get<std::string>().c_str(), point.schedule["s"].get<double>(),
              point.schedule["trajectory"].get<std::string>().c_str(), t.acceleration.x(), t.acceleration.y(),
              t.acceleration.z());
  if (point.robot.platform) {
    std::printf(", omega = (%.4g, %.4g, %.4g) rad/s, alpha = (%.4g, %.4g, %.4g) rad/s^2", t.angular_velocity.x(),
                t.angular_velocity.y(), t.angular_velocity.z(), t.angular_acceleration.x(),
                t.angular_acceleration.y(), t.angular_acceleration.z());
  }
  std::printf("\n");
  for (const auto& note : point.schedule["notes"]) std::printf("note: %s\n", note.get<std::string>().c_str());
}

// A version-2 robot (docs/model.md §9): massless or sag IK for the pose, FE equilibrium, modes.
int RunPlatformModes(const ArgParser& parser, const ModesPoint& point) {
  const RobotDescription& robot = point.robot;
  const Eigen::Vector3d& p = point.target.position;
  const Eigen::Vector3d& orientation = point.orientation;
  const IkMethod method = point.method;
  const Eigen::Matrix3d& R = point.target.rotation;
  const PlatformMotion motion{point.target.acceleration, point.target.angular_velocity,
                              point.target.angular_acceleration};
  const PlatformModel model(robot);
  const PlatformIkResult ik = method == IkMethod::kSag ? SolvePlatformSagIk(model, p, R, motion)
                                                       : SolvePlatformMasslessIk(model, p, R, motion);
  const PlatformEquilibrium& eq = ik.equilibrium;
  const PlatformIkCertificate& cert = ik.certificate;
  const Modes modes = ComputeModes(LinearizePlatform(model, eq));
  const Eigen::Vector3d g = eq.state.position, theta = RotationVector(eq.state.rotation);
  const Eigen::Vector3d turn = RotationVector(R.transpose() * eq.state.rotation);
  if (parser.Flag("json")) {
    nlohmann::json out = {
        {"robot", robot.name},
        {"fingerprint", RobotFingerprint(robot)},
        {"at", ToVector(p)},
        {"orientation", ToVector(orientation)},
        {"ik", IkMethodName(method)},
        {"mass_model", MassModelName(robot.mass_model)},
        {"elements_per_cable", robot.elements_per_cable},
        {"ee_equilibrium", ToVector(g)},
        {"ee_pose", {{"position", ToVector(g)}, {"rotation_vector", ToVector(theta)}}},
        {"lengths", ToVector(eq.L)},
        {"tensions_ee_end", ToVector(eq.tension_ee_end)},
        {"tensions_anchor_end", ToVector(eq.tension_anchor_end)},
        {"residual", eq.residual},
        {"ik_certificate",
         {{"method", cert.method},
          {"ee_error_m", cert.position_error_m},
          {"ee_rotation_error_rad", cert.rotation_error_rad},
          {"kkt_residual_rel", cert.kkt_residual_rel},
          {"length_to_chord", ToVector(cert.length_to_chord)},
          {"active_bounds", std::vector<int>(cert.active.data(), cert.active.data() + cert.active.size())},
          {"ik_tensions", ToVector(cert.ik_tensions)}}},
        {"frequencies_hz", ToVector(modes.frequencies_hz)},
        {"ee_participation", ToVector(modes.ee_participation)},
        {"ee_participation_rotational", ToVector(modes.ee_participation_rotational)}};
    if (!point.schedule.is_null()) out["schedule"] = point.schedule;
    if (method == IkMethod::kSag) {
      out["ik_certificate"].update({{"lower_bounds", ToVector(cert.lower_bounds)},
                                    {"raised_lower_bounds", cert.raised_lower_bounds},
                                    {"tension_slope_n_per_m", ToVector(cert.tension_slope)},
                                    {"newton_iterations", cert.newton_iterations},
                                    {"continuation_steps", cert.continuation_steps}});
    }
    std::printf("%s\n", out.dump(2).c_str());
    return 0;
  }
  PrintSchedulePoint(point);
  std::printf("robot %s (%s): N = %d cables, n = %d elements, %s mass, rigid platform "
              "m = %.6g kg, ndof = %d\n",
              robot.name.empty() ? "(unnamed)" : robot.name.c_str(), RobotFingerprint(robot).c_str(),
              model.num_cables(), model.elements_per_cable(), MassModelName(robot.mass_model),
              robot.ee_mass, model.num_dofs());
  std::printf("%s IK at p = (%.6g, %.6g, %.6g) m, orientation (%.6g, %.6g, %.6g) rad\n", IkMethodName(method), p.x(),
              p.y(), p.z(), orientation.x(), orientation.y(), orientation.z());
  std::printf("equilibrium: G at (%.9f, %.9f, %.9f) m, G - p = (%.4f, %.4f, %.4f) mm, rotation "
              "from the pose (%.4f, %.4f, %.4f) mrad, residual %.2e N\n",
              g.x(), g.y(), g.z(), 1e3 * (g.x() - p.x()), 1e3 * (g.y() - p.y()), 1e3 * (g.z() - p.z()),
              1e3 * turn.x(), 1e3 * turn.y(), 1e3 * turn.z(), eq.residual);
  std::printf("IK certificate (%s): |G - p| %.2e m, rotation %.2e rad, KKT residual %.2e (relative)\n\n",
              cert.method.c_str(), cert.position_error_m, cert.rotation_error_rad, cert.kkt_residual_rel);
  std::printf("cable  unstressed L [m]  tension EE end [N]  tension anchor end [N]\n");
  for (int i = 0; i < model.num_cables(); ++i) {
    std::printf("%5d  %16.9f  %18.6f  %22.6f\n", i, eq.L[i], eq.tension_ee_end[i],
                eq.tension_anchor_end[i]);
  }
  std::printf("\nmode  frequency [Hz]  EE participation  rotational\n");
  for (int j = 0; j < modes.frequencies_hz.size(); ++j) {
    std::printf("%4d  %14.6f  %16.6f  %10.6f\n", j + 1, modes.frequencies_hz[j],
                modes.ee_participation[j], modes.ee_participation_rotational[j]);
  }
  return 0;
}

int RunModes(const std::vector<std::string>& args) {
  ArgParser parser("modes",
                   "Solves the inverse kinematics at a point, the FE static equilibrium under the\n"
                   "lengths found, and the undamped modes of the linearisation there: prints the EE\n"
                   "position, the unstressed lengths, the tensions at both ends of every cable, and\n"
                   "every natural frequency with its EE participation. For a rigid platform (robot\n"
                   "file version 2) the pose is --at and --orientation, and the rotational share\n"
                   "of every mode is printed too.");
  parser.AddOption("robot", "FILE", "robot file (docs/robot-format.md); default: the paper case");
  parser.AddOption("at", "X,Y,Z", "desired EE position [m] (negative values: --at=-1,2,0)", "0,0,0");
  parser.AddOption("orientation", "RX,RY,RZ",
                   "rigid platform only: its orientation, a rotation vector [rad]; default: the "
                   "robot's nominal");
  parser.AddOption("ik", "METHOD",
                   "massless (the seed's) | sag (EE exactly at the point); default: massless, with\n"
                   "--schedule the schedule's design.ik");
  parser.AddOption("mass", "MODEL", "lumped | consistent; default: the robot's mass_model");
  parser.AddOption("elements", "n", "elements per cable; default: the robot's elements_per_cable");
  parser.AddOption("schedule", "FILE",
                   "a gain schedule: its robot at its trajectory's pose at --s, with the inertial terms");
  parser.AddOption("s", "S", "with --schedule: the scheduling value [s]", "0");
  parser.AddOption("trajectory", "FILE", "with --schedule: the trajectory (default the schedule's design.trajectory)");
  parser.AddFlag("json", "print one JSON object instead of the table");
  if (!parser.Parse(args)) return 0;

  const ModesPoint point = parser.Has("schedule") ? PointFromSchedule(parser) : PointFromFlags(parser);
  if (point.robot.platform) return RunPlatformModes(parser, point);
  const RobotDescription& robot = point.robot;
  const Eigen::Vector3d& p = point.target.position;
  const IkMethod method = point.method;
  const FeModel model(robot);  // validates (e.g. --elements with a weightless cable)
  const IkResult ik = SolveInverseKinematicsCertified(model, p, point.target.acceleration, method);
  const Equilibrium& eq = ik.equilibrium;
  const IkCertificate& cert = ik.certificate;
  const Modes modes = ComputeModes(Linearize(model, eq));
  for (int i : cert.anchor_end_below_min) {
    std::fprintf(stderr, "warning: cable %d carries %.9g N at its anchor end, below T_min = %g N (T_min "
                 "bounds the EE-end tensions, docs/modes-command.md)\n",
                 i, eq.tension_anchor_end[i], robot.tension_min);
  }
  if (!cert.taut_branch_infeasible.empty()) {
    std::string below;
    for (int i : cert.cables_below_ee_end) below += (below.empty() ? "" : ", ") + std::to_string(i);
    std::fprintf(stderr, "warning: cables %s hang below their EE end: %s (docs/modes-command.md)\n",
                 below.c_str(), cert.taut_branch_infeasible.c_str());
  }

  if (parser.Flag("json")) {
    nlohmann::json out = {
        {"robot", robot.name},
        {"fingerprint", RobotFingerprint(robot)},
        {"at", {p.x(), p.y(), p.z()}},
        {"ik", IkMethodName(method)},
        {"mass_model", MassModelName(robot.mass_model)},
        {"elements_per_cable", robot.elements_per_cable},
        {"ee_equilibrium", ToVector(eq.ee_position())},
        {"lengths", ToVector(eq.L)},
        {"tensions_ee_end", ToVector(eq.tension_ee_end)},
        {"tensions_anchor_end", ToVector(eq.tension_anchor_end)},
        {"residual", eq.residual},
        {"ik_certificate",
         {{"method", cert.method},
          {"ee_error_m", cert.ee_error_m},
          {"kkt_residual_rel", cert.kkt_residual_rel},
          {"length_to_chord", ToVector(cert.length_to_chord)},
          {"tension_slope_n_per_m", ToVector(cert.tension_slope)},
          {"hanging_cables", cert.hanging_cables},
          {"drop_below_ee_m", ToVector(cert.drop_below_ee_m)},
          {"cables_below_ee_end", cert.cables_below_ee_end},
          {"taut_branch_infeasible", cert.taut_branch_infeasible},
          {"taut_separation_direction", ToVector(cert.taut_separation_direction)},
          {"taut_separation_margin_n", cert.taut_separation_margin_n},
          {"anchor_end_min_n", cert.anchor_end_min_n},
          {"anchor_end_below_min", cert.anchor_end_below_min},
          {"lower_bounds", ToVector(cert.lower_bounds)},
          {"raised_lower_bounds", cert.raised_lower_bounds},
          {"active_bounds", std::vector<int>(cert.active.data(), cert.active.data() + cert.active.size())},
          {"newton_iterations", cert.newton_iterations},
          {"continuation_steps", cert.continuation_steps}}},
        {"frequencies_hz", ToVector(modes.frequencies_hz)},
        {"ee_participation", ToVector(modes.ee_participation)}};
    if (!point.schedule.is_null()) out["schedule"] = point.schedule;
    std::printf("%s\n", out.dump(2).c_str());
  } else {
    PrintSchedulePoint(point);
    PrintTable(model, p, method, eq, cert, modes);
  }
  return 0;
}

const Registration kModes{{"modes", "equilibrium and natural frequencies (with EE participation) at a point",
                           &RunModes}};

}  // namespace
}  // namespace cdpm::cli

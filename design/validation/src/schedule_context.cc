// ReadScheduleContext: what the schedule was designed for, from its design record, else from the
// provenance extras written before the record existed, else reconstructed with a note
// (docs/validate-command.md, "what the schedule's context is read from").
#include <algorithm>
#include <cmath>
#include <limits>

#include "cdpm/design/fe_model.h"
#include "cdpm/design/number_format.h"
#include "cdpm/design/schedule_validation.h"
#include "cdpm/runtime/input_error.h"

namespace cdpm {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

IkMethod IkFromName(const std::string& name, const std::string& where) {
  for (IkMethod method : {IkMethod::kMassless, IkMethod::kSag}) {
    if (name == IkMethodName(method)) return method;
  }
  throw InputError(where + ": expected one of \"massless\", \"sag\", got \"" + name + "\"");
}

std::string StructuralNote(const ScheduleContext& c) {
  return "structural damping: alpha = " + FormatSignificant(c.structural_alpha, 4) + " 1/s, beta = " +
         FormatSignificant(c.structural_beta, 4) + " s";
}

// Everything from the design record; the structural damping's figures are the provenance's.
void FromRecord(const ScheduleData& data, const ScheduleDesignRecord& record, ScheduleContext* c) {
  c->trajectory = ParseTrajectoryJson(record.trajectory_json, "schedule.design.trajectory");
  c->notes.push_back("trajectory: " + c->trajectory.name() + " (design.trajectory)");
  c->ik = IkFromName(record.ik, "schedule.design.ik");
  c->notes.push_back(std::string("IK: ") + IkMethodName(c->ik) + " (design.ik)");
  c->structural_alpha = data.provenance.structural_alpha;
  c->structural_beta = data.provenance.structural_beta;
  c->notes.push_back(StructuralNote(*c) + " (provenance; design.structural_damping: " +
                     record.structural_damping + ")");
  ScheduleTargets& t = c->targets;
  t.participation_min = record.participation_min;
  t.min_ee_damping = record.damping_target;
  t.damping_source = "design.damping_target";
  t.min_ee_decay = record.decay_min;
  t.decay_source = "design.decay_min";
}

// The value of a legacy extras key, or nullptr.
const std::string* Extra(const ScheduleProvenance& p, const std::string& key) {
  const auto it = p.extras.find(key);
  return it == p.extras.end() ? nullptr : &it->second;
}

double ExtraNumber(const std::string& key, const std::string& text) {
  try {
    std::size_t used = 0;
    const double v = std::stod(text, &used);
    if (used == text.size() && std::isfinite(v)) return v;
  } catch (const std::exception&) {
  }
  throw InputError("schedule.provenance." + key + ": expected a number, got \"" + text + "\"");
}

// Without a recorded trajectory: the paper circle for the paper robot's 10 s periodic schedule,
// else a C2 spline through the samples' EE positions.
void AssumeTrajectory(const ScheduleData& data, ScheduleContext* c) {
  if (RobotFingerprint(data.robot) == RobotFingerprint(PaperRobot()) && data.periodic &&
      std::abs(data.s_max - data.s_min - PaperCircle().duration()) < 1e-9) {
    c->trajectory = PaperCircle();
    c->notes.push_back("trajectory: not recorded; assuming the paper circle (the schedule is the paper "
                       "robot's, periodic over the circle's " + FormatSignificant(PaperCircle().duration(), 4) +
                       " s)");
    return;
  }
  std::vector<double> times;
  std::vector<Eigen::Vector3d> positions;
  for (const auto& sample : data.samples) {
    times.push_back(sample.s - data.samples.front().s);
    positions.push_back(sample.ee_position);
  }
  if (data.periodic) {
    times.push_back(data.s_max - data.s_min);
    positions.push_back(data.samples.front().ee_position);
  }
  const SplineEnd end = data.periodic ? SplineEnd::kPeriodic : SplineEnd::kClamped;
  c->trajectory = Trajectory::Waypoints(times, positions, end, "samples-spline", "schedule.samples");
  c->notes.push_back("trajectory: not recorded; assuming a C2 spline (" + std::string(SplineEndName(end)) +
                     " ends) through the " + std::to_string(data.samples.size()) +
                     " samples' EE positions at t = s - " + FormatSignificant(data.samples.front().s, 4) + " s");
}

// Without a recorded IK: the method whose lengths at the first sample are closest to the recorded.
void AssumeIk(const ScheduleData& data, ScheduleContext* c) {
  const FeModel model(data.robot);
  const ScheduleSample& first = data.samples.front();
  const TrajectoryPoint tp = c->trajectory.Evaluate(first.s);
  double best = kInf;
  std::string errors;
  for (IkMethod method : {IkMethod::kSag, IkMethod::kMassless}) {
    double err = kInf;
    try {
      err = (SolveInverseKinematics(model, tp.position, tp.acceleration, method).L - first.lengths)
                .cwiseAbs().maxCoeff();
    } catch (const InputError&) {
    }
    if (err < best) best = err, c->ik = method;
    errors += std::string(errors.empty() ? "" : ", ") + IkMethodName(method) + " " +
              (std::isfinite(err) ? FormatSignificant(err, 4) + " m" : std::string("unreachable"));
  }
  c->notes.push_back(std::string("IK: not recorded; assuming ") + IkMethodName(c->ik) +
                     ", the method closest to the first sample's recorded lengths (max |dL|: " + errors + ")");
}

// Files without a design record: the keys the synthesize command wrote into provenance.extras.
void FromLegacyExtras(const ScheduleData& data, ScheduleContext* c) {
  const ScheduleProvenance& p = data.provenance;
  if (const std::string* text = Extra(p, "trajectory_json")) {
    c->trajectory = ParseTrajectoryJson(*text, "schedule.provenance.trajectory_json");
    c->notes.push_back("trajectory: " + c->trajectory.name() + " (provenance.trajectory_json)");
  } else {
    AssumeTrajectory(data, c);
  }

  if (const std::string* text = Extra(p, "ik")) {
    c->ik = IkFromName(*text, "schedule.provenance.ik");
    c->notes.push_back(std::string("IK: ") + IkMethodName(c->ik) + " (provenance.ik)");
  } else {
    AssumeIk(data, c);
  }

  // Structural damping the design assumed (model.md §6): the provenance's figures.
  c->structural_alpha = p.structural_alpha;
  c->structural_beta = p.structural_beta;
  if (c->structural_alpha == 0 && c->structural_beta == 0) {
    c->structural_alpha = data.robot.rayleigh_alpha;
    c->structural_beta = data.robot.rayleigh_beta;
    c->notes.push_back(StructuralNote(*c) + " (not recorded: the provenance states alpha = beta = 0; "
                       "assuming the robot's own Rayleigh coefficients)");
  } else {
    c->notes.push_back(StructuralNote(*c));
  }

  ScheduleTargets& t = c->targets;
  if (const std::string* text = Extra(p, "participation_min")) {
    t.participation_min = ExtraNumber("participation_min", *text);
  } else {
    c->notes.push_back("participation_min: not recorded; assuming " + FormatSignificant(t.participation_min, 4));
  }
  if (const std::string* text = Extra(p, "damping_target")) {
    t.min_ee_damping = ExtraNumber("damping_target", *text);
    t.damping_source = "provenance.damping_target";
  } else {
    t.min_ee_damping = kInf;
    for (const auto& sample : data.samples) t.min_ee_damping = std::min(t.min_ee_damping, sample.min_ee_damping);
    t.damping_source = "min of the samples' recorded min_ee_damping (no target recorded)";
    c->notes.push_back("damping target: not recorded; assuming the least recorded min_ee_damping of the "
                       "samples, " + FormatSignificant(t.min_ee_damping, 4));
  }
  if (const std::string* text = Extra(p, "decay_min")) {
    t.min_ee_decay = ExtraNumber("decay_min", *text);
    t.decay_source = "provenance.decay_min";
  } else {
    t.min_ee_decay = 0.0;
    t.decay_source = "no decay target recorded: sigma > 0 only";
    c->notes.push_back("decay target: not recorded; assuming none (sigma > 0 only)");
  }
}

}  // namespace

ScheduleContext ReadScheduleContext(const GainSchedule& schedule) {
  const ScheduleData& data = schedule.data();
  ScheduleContext c;
  if (data.design) {
    FromRecord(data, *data.design, &c);
  } else {
    FromLegacyExtras(data, &c);
  }
  return c;
}

}  // namespace cdpm

// Reading a schedule file: ParseGainSchedule / LoadGainSchedule (docs/schedule-format.md). The
// reader checks types and shapes; GainSchedule::FromData checks the rules.
#include <cmath>
#include <optional>
#include <string>
#include <utility>

#include "cdpm/runtime/gain_schedule.h"
#include "robot_json.h"
#include "schedule_design_record.h"
#include "schedule_format.h"
#include "schedule_keys.h"
#include "schedule_provenance_json.h"
#include "schedule_sensors_json.h"
#include "gain_schedule_dom_reader.h"
#include "schedule_text_scanner.h"

namespace cdpm {
namespace {

using detail::JsonField;
using detail::ParseProvenance;
using detail::kScheduleRoot;

Interpolation ParseInterpolation(const JsonField& field) {
  Interpolation interpolation = Interpolation::kPchip;
  InterpolationFromName(field.OneOf(detail::EnumNames(detail::kInterpolations, InterpolationName)),
                        &interpolation);
  return interpolation;
}

ActuatorKind ParseActuatorKind(const JsonField& field) {
  ActuatorKind kind = ActuatorKind::kRate;
  ActuatorKindFromName(field.OneOf(detail::EnumNames(detail::kActuatorKinds, ActuatorKindName)), &kind);
  return kind;
}

// The samples are most of a schedule file. A well-formed field is read straight from the JSON
// value; anything else goes through JsonField, which builds the path of every entry it reads
// (one string per number: a quarter of the load time of 1000 samples) and names what is wrong.
bool ReadFiniteNumber(const nlohmann::json& value, double* out) {
  if (!value.is_number()) return false;
  *out = value.get<double>();
  return std::isfinite(*out);
}

template <typename Row>
bool ReadFiniteNumbers(const nlohmann::json& value, int size, Row&& out) {
  if (!value.is_array() || value.size() != static_cast<std::size_t>(size)) return false;
  for (int i = 0; i < size; ++i) {
    if (!ReadFiniteNumber(value[static_cast<std::size_t>(i)], &out[i])) return false;
  }
  return true;
}

const nlohmann::json* Find(const JsonField& object, const char* key) {
  const auto it = object.json().find(key);
  return it == object.json().end() ? nullptr : &*it;
}

double NumberField(const JsonField& f, const char* key) {
  double x = 0.0;
  const nlohmann::json* value = Find(f, key);
  return value && ReadFiniteNumber(*value, &x) ? x : f[key].Number();
}

Eigen::VectorXd VectorField(const JsonField& f, const char* key, int size) {
  Eigen::VectorXd v(size);
  const nlohmann::json* value = Find(f, key);
  return value && ReadFiniteNumbers(*value, size, v) ? v : f[key].Vector(static_cast<std::size_t>(size));
}

Eigen::MatrixXd MatrixField(const JsonField& f, const char* key, int n, int cols) {  // n rows of cols
  Eigen::MatrixXd m(n, cols);
  const nlohmann::json* value = Find(f, key);
  bool fast = value && value->is_array() && value->size() == static_cast<std::size_t>(n);
  for (int i = 0; i < n && fast; ++i) fast = ReadFiniteNumbers((*value)[static_cast<std::size_t>(i)], cols, m.row(i));
  if (fast) return m;
  const JsonField rows = f[key];
  rows.RequireArraySize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) m.row(i) = rows[static_cast<std::size_t>(i)].Vector(cols).transpose();
  return m;
}

Eigen::MatrixXd MatrixField(const JsonField& f, const char* key, int n) { return MatrixField(f, key, n, n); }

// The blocks of the extended sensor sets: read when the set has them; present otherwise, they
// are kept so that FromData names them (a block without its sensor is an error, not ignored).
void ParseSensorBlocks(const JsonField& f, int n, const ScheduleSensors& sensors, bool platform,
                       ScheduleSample* x) {
  if (sensors.anchor_tension) {
    x->K_A = MatrixField(f, "K_A", n);
    x->anchor_tensions_ref = VectorField(f, "anchor_tensions_ref", n);
  } else {
    if (f.Has("K_A")) x->K_A = Eigen::MatrixXd::Zero(n, n);
    if (f.Has("anchor_tensions_ref")) x->anchor_tensions_ref = Eigen::VectorXd::Zero(n);
  }
  const int e = EeVelocitySize(platform);
  if (sensors.ee_velocity) {
    x->K_V = MatrixField(f, "K_V", n, e);
    x->ee_velocity_ref = VectorField(f, "ee_velocity_ref", e);
  } else {
    if (f.Has("K_V")) x->K_V = Eigen::MatrixXd::Zero(n, e);
    if (f.Has("ee_velocity_ref")) x->ee_velocity_ref = Eigen::VectorXd::Zero(e);
  }
}

ScheduleSample ParseSample(const JsonField& f, int n, ActuatorKind actuator, const ScheduleSensors& sensors,
                           bool platform) {
  f.RequireObject();
  ScheduleSample x;
  x.s = NumberField(f, "s");
  x.ee_position = VectorField(f, "ee_position", 3);
  // Read wherever present: FromData requires it exactly for a rigid platform's schedule.
  if (f.Has("ee_orientation")) x.ee_orientation = VectorField(f, "ee_orientation", 3);
  x.lengths = VectorField(f, "lengths", n);
  x.tensions_ref = VectorField(f, "tensions_ref", n);
  x.K_T = MatrixField(f, "K_T", n);
  if (actuator == ActuatorKind::kRate) {
    x.K_L = VectorField(f, "K_L", n);
  } else if (auto k_l = f.Optional("K_L")) {
    x.K_L = k_l->Vector(n);
  }
  ParseSensorBlocks(f, n, sensors, platform, &x);
  x.min_ee_damping = NumberField(f, "min_ee_damping");
  x.spectral_abscissa = NumberField(f, "spectral_abscissa");
  return x;
}

// Types only: GainSchedule::FromData checks the rules (schedule_design_record.h).
ScheduleDesignRecord ParseDesignRecord(const JsonField& f) {
  f.RequireObject();
  ScheduleDesignRecord r;
  const JsonField trajectory = f["trajectory"];
  detail::RequireTrajectoryObject(trajectory.json(), trajectory.path());
  r.trajectory_json = trajectory.json().dump();
  r.ik = f["ik"].String();
  r.goal = f["goal"].String();
  r.structure = f["structure"].String();
  r.samples = f["samples"].Integer(2);
  r.damping_target = f["damping_target"].Number();
  r.decay_min = f["decay_min"].NonNegativeNumber();
  r.participation_min = f["participation_min"].Number();
  r.gain_bound = f["gain_bound"].PositiveNumber();
  r.structural_damping = f["structural_damping"].String();
  if (const std::optional<JsonField> v = f.Optional("vibration")) {
    v->RequireObject();
    ScheduleVibrationWeights w;
    w.rate_weight = (*v)["rate_weight"].Number();
    w.offset_weight = (*v)["offset_weight"].Number();
    const Eigen::VectorXd impulse = (*v)["impulse_weights"].Vector(3);
    for (int i = 0; i < 3; ++i) w.impulse_weights[i] = impulse(i);
    w.start_weight = (*v)["start_weight"].Number();
    if (const std::optional<JsonField> t = v->Optional("tension_weight")) w.tension_weight = t->Number();
    if (const std::optional<JsonField> c = v->Optional("continuity")) w.continuity = c->Number();
    if (const std::optional<JsonField> m = v->Optional("repair_damping_margin_max")) {
      w.repair_damping_margin_max = m->Number();
    }
    r.vibration = w;
  }
  if (const std::optional<JsonField> caps = f.Optional("reach_caps")) {
    for (std::size_t i = 0; i < caps->ArraySize(1); ++i) {
      const JsonField c = (*caps)[i];
      c.RequireObject();
      ScheduleTargetCap cap;
      cap.target = c["target"].String();
      cap.requested = c["requested"].NonNegativeNumber();
      cap.reached = c["reached"].NonNegativeNumber();
      cap.margin = c["margin"].PositiveNumber();
      cap.s = c["s"].Number();
      cap.mode_frequency_hz = c["mode_frequency_hz"].NonNegativeNumber();
      cap.mode_participation = c["mode_participation"].NonNegativeNumber();
      cap.samples_missed = c["samples_missed"].Integer(1);
      r.reach_caps.push_back(cap);
    }
  }
  return r;
}

// Everything but the samples, from the document's root (the DOM path and the fast path alike).
ScheduleData ParseScheduleHeader(const nlohmann::json& document, const std::string& where) {
  const JsonField root(document, where);
  root.RequireObject();
  if (root["format"].String() != detail::kScheduleFormatName) {
    root["format"].FailExpected(std::string("\"") + detail::kScheduleFormatName + "\"");
  }
  const JsonField version = root["version"];
  if (version.Integer(1) != detail::kScheduleFormatVersion) {
    version.Fail("unsupported major version " + std::to_string(version.Integer(1)) +
                 " (this library reads version " + std::to_string(detail::kScheduleFormatVersion) + ")");
  }
  detail::RejectUnknownScheduleKeys(document, where);  // a misspelt key is an error (schedule_keys.h)

  ScheduleData data;
  const JsonField robot = root["robot"];
  robot.RequireObject();
  data.robot = detail::ParseRobotJsonValue(robot.json(), robot.path(), /*reject_unknown_keys=*/true,
                                           /*allow_platform=*/true);
  const JsonField fingerprint = root["robot_fingerprint"];
  const std::string expected_fingerprint = RobotFingerprint(data.robot);
  if (fingerprint.String() != expected_fingerprint) {
    fingerprint.FailExpected("\"" + expected_fingerprint + "\" (the embedded robot's)");
  }

  const JsonField actuator = root["actuator"];
  actuator.RequireObject();
  data.actuator = ParseActuatorKind(actuator["model"]);
  if (auto lag = actuator.Optional("winch_lag")) data.winch_lag = lag->NonNegativeNumber();

  const JsonField scheduling = root["scheduling"];
  scheduling.RequireObject();
  data.variable = scheduling["variable"].OneOf({"time"});
  data.s_min = scheduling["s_min"].Number();
  data.s_max = scheduling["s_max"].Number();
  data.periodic = scheduling["periodic"].Bool();
  data.interpolation = ParseInterpolation(scheduling["interpolation"]);
  const auto nominal = scheduling.Optional("nominal_interpolation");
  data.nominal_interpolation = nominal ? ParseInterpolation(*nominal) : data.interpolation;
  if (auto sensors = root.Optional("sensors")) {
    data.sensors = detail::ParseScheduleSensors(*sensors, {"ee-tension", "anchor-tension", "ee-velocity"});
  }
  data.provenance = ParseProvenance(root["provenance"]);
  if (auto design = root.Optional("design")) data.design = ParseDesignRecord(*design);
  return data;
}

// The fast path (schedule_text_scanner.h): the samples read from the text, the rest from a DOM of
// the other keys. Nothing when the text is not a well-formed schedule of the common form (the
// tension-only sensor set, every sample complete with the sizes N gives): the DOM path then
// reads it again and names what is wrong, so no message depends on this path.
std::optional<GainSchedule> ReadWellFormedSchedule(const std::string& json_text, const std::string& where) {
  detail::ScannedSchedule scanned;
  if (!detail::ScanWellFormedSchedule(json_text, where, &scanned) || scanned.samples.size() < 2) {
    return std::nullopt;
  }
  try {
    ScheduleData data = ParseScheduleHeader(scanned.root, where);
    if (data.sensors.extended()) return std::nullopt;
    const Eigen::Index n = data.robot.num_cables();
    const bool rate = data.actuator == ActuatorKind::kRate;
    const unsigned required = detail::kScannedS | detail::kScannedEePosition | detail::kScannedLengths |
                              detail::kScannedTensionsRef | detail::kScannedKT | detail::kScannedMinEeDamping |
                              detail::kScannedSpectralAbscissa | (rate ? detail::kScannedKL : 0u);
    data.samples.reserve(scanned.samples.size());
    for (detail::ScannedSample& scanned_sample : scanned.samples) {
      const ScheduleSample& x = scanned_sample.sample;
      if ((scanned_sample.present & required) != required || x.lengths.size() != n ||
          x.tensions_ref.size() != n || x.K_T.rows() != n || x.K_T.cols() != n ||
          ((scanned_sample.present & detail::kScannedKL) != 0 && x.K_L.size() != n)) {
        return std::nullopt;
      }
      data.samples.push_back(std::move(scanned_sample.sample));
    }
    return GainSchedule::FromData(std::move(data));
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

}  // namespace

GainSchedule ParseGainSchedule(const std::string& json_text, const std::string& where) {
  if (std::optional<GainSchedule> schedule = ReadWellFormedSchedule(json_text, where)) return std::move(*schedule);
  return detail::ParseGainScheduleThroughDom(json_text, where);
}

GainSchedule detail::ParseGainScheduleThroughDom(const std::string& json_text, const std::string& where) {
  const nlohmann::json document = detail::ParseJsonText(json_text, where);
  ScheduleData data = ParseScheduleHeader(document, where);
  const JsonField samples = JsonField(document, where)["samples"];
  const std::size_t count = samples.ArraySize();
  if (count < 2) samples.FailExpected("an array of at least 2 samples");
  const int n = data.robot.num_cables();
  data.samples.reserve(count);
  for (std::size_t k = 0; k < count; ++k) data.samples.push_back(ParseSample(samples[k], n, data.actuator, data.sensors,
                                                                         data.robot.platform.has_value()));
  try {
    return GainSchedule::FromData(std::move(data));
  } catch (const InputError& e) {
    // FromData names paths from "schedule"; re-root them under `where`.
    const std::string message = e.what();
    if (where != kScheduleRoot && message.compare(0, std::string(kScheduleRoot).size(), kScheduleRoot) == 0) {
      throw InputError(where + message.substr(std::string(kScheduleRoot).size()));
    }
    throw;
  }
}

GainSchedule LoadGainSchedule(const std::string& path) {
  const std::string text = detail::ReadTextFile(path);
  try {
    return ParseGainSchedule(text);
  } catch (const InputError& e) {
    throw InputError(path + ": " + e.what());
  }
}

}  // namespace cdpm

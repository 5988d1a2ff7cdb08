// GainSchedule::FromData: the validation of a ScheduleData (docs/schedule-format.md), and the
// names of the format's enumerations.
#include "cdpm/runtime/gain_schedule.h"

#include <cmath>
#include <utility>

#include "schedule_design_record.h"
#include "schedule_format.h"
#include "schedule_tables.h"

namespace cdpm {
namespace {

using detail::Fail;
using detail::Num;
using detail::SamplePath;

// Every entry finite and satisfying `rule` ("a positive number" ...); names the first offender.
template <typename Derived, typename Rule>
void RequireEntries(const Eigen::DenseBase<Derived>& m, const std::string& path, const char* what,
                    Rule rule) {
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    for (Eigen::Index j = 0; j < m.cols(); ++j) {
      const double x = m(i, j);
      if (std::isfinite(x) && rule(x)) continue;
      std::string at = path + "[" + std::to_string(i) + "]";
      if (m.cols() > 1) at += "[" + std::to_string(j) + "]";
      Fail(at, std::string("expected ") + what + ", got " + Num(x));
    }
  }
}

void RequireVectorSize(const Eigen::VectorXd& v, int n, const std::string& path) {
  if (v.size() != n) {
    Fail(path, "expected " + std::to_string(n) + " entries (N), got " + std::to_string(v.size()));
  }
}

void RequireMatrixSize(const Eigen::MatrixXd& m, int rows, int cols, const std::string& path) {
  if (m.rows() != rows || m.cols() != cols) {
    Fail(path, "expected " + std::to_string(rows) + " × " + std::to_string(cols) + ", got " +
                   std::to_string(m.rows()) + " × " + std::to_string(m.cols()));
  }
}

// The blocks of the extended sensor sets: present and valid exactly when the set has them.
void ValidateSensorBlocks(const ScheduleSample& x, int n, const ScheduleSensors& sensors, bool platform,
                          const std::string& path) {
  const auto any = [](double) { return true; };
  const auto absent = [&](bool present, const char* key, const char* sensor) {
    if (present) {
      Fail(path + "." + key, std::string("present, but the schedule's sensors (") + sensors.ListName() +
                                 ") do not include " + sensor);
    }
  };
  if (sensors.anchor_tension) {
    RequireMatrixSize(x.K_A, n, n, path + ".K_A");
    RequireEntries(x.K_A, path + ".K_A", "a finite number", any);
    RequireVectorSize(x.anchor_tensions_ref, n, path + ".anchor_tensions_ref");
    RequireEntries(x.anchor_tensions_ref, path + ".anchor_tensions_ref", "a non-negative number",
                   [](double v) { return v >= 0; });
  } else {
    absent(x.K_A.size() != 0, "K_A", "anchor-tension");
    absent(x.anchor_tensions_ref.size() != 0, "anchor_tensions_ref", "anchor-tension");
  }
  if (sensors.ee_velocity) {
    // A point mass's velocity x y z, or a rigid platform's twist [v_G; ω] (6).
    const int e = EeVelocitySize(platform);
    const char* what = platform ? " (the platform's twist v_G x y z, ω x y z)" : " (x y z)";
    if (x.K_V.rows() != n || x.K_V.cols() != e) {
      Fail(path + ".K_V", "expected " + std::to_string(n) + " × " + std::to_string(e) + (platform ? what : "") +
                              ", got " + std::to_string(x.K_V.rows()) + " × " + std::to_string(x.K_V.cols()));
    }
    RequireEntries(x.K_V, path + ".K_V", "a finite number", any);
    if (x.ee_velocity_ref.size() != e) {
      Fail(path + ".ee_velocity_ref", "expected " + std::to_string(e) + " entries" + what + ", got " +
                                          std::to_string(x.ee_velocity_ref.size()));
    }
    RequireEntries(x.ee_velocity_ref, path + ".ee_velocity_ref", "a finite number", any);
  } else {
    absent(x.K_V.size() != 0, "K_V", "ee-velocity");
    absent(x.ee_velocity_ref.size() != 0, "ee_velocity_ref", "ee-velocity");
  }
}

// A rigid platform's nominal orientation: present exactly when the robot has a platform.
void ValidateOrientation(const ScheduleSample& x, bool platform, const std::string& path) {
  const std::string at = path + ".ee_orientation";
  if (!platform) {
    if (x.ee_orientation.size() != 0) {
      Fail(at, "present, but the robot has a point-mass EE (version 1): only a rigid platform's "
               "schedule has an orientation");
    }
    return;
  }
  if (x.ee_orientation.size() != 3) {
    Fail(at, "expected 3 entries (the rotation vector of the platform's nominal orientation, "
             "required for a rigid platform), got " + std::to_string(x.ee_orientation.size()));
  }
  RequireEntries(x.ee_orientation, at, "a finite number", [](double) { return true; });
  if (!(x.ee_orientation.norm() <= M_PI)) {
    Fail(at, "expected a rotation vector of norm <= pi, got norm " + Num(x.ee_orientation.norm()));
  }
}

void ValidateSample(const ScheduleSample& x, int n, ActuatorKind actuator, const std::string& path) {
  const auto any = [](double) { return true; };
  if (!std::isfinite(x.s)) Fail(path + ".s", "expected a finite number, got " + Num(x.s));
  RequireEntries(x.ee_position, path + ".ee_position", "a finite number", any);
  RequireVectorSize(x.lengths, n, path + ".lengths");
  RequireEntries(x.lengths, path + ".lengths", "a positive number", [](double v) { return v > 0; });
  RequireVectorSize(x.tensions_ref, n, path + ".tensions_ref");
  RequireEntries(x.tensions_ref, path + ".tensions_ref", "a non-negative number",
                 [](double v) { return v >= 0; });
  if (x.K_T.rows() != n || x.K_T.cols() != n) {
    Fail(path + ".K_T", "expected " + std::to_string(n) + " × " + std::to_string(n) + ", got " +
                            std::to_string(x.K_T.rows()) + " × " + std::to_string(x.K_T.cols()));
  }
  RequireEntries(x.K_T, path + ".K_T", "a finite number", any);
  if (actuator == ActuatorKind::kRate) {
    RequireVectorSize(x.K_L, n, path + ".K_L");
    RequireEntries(x.K_L, path + ".K_L", "a non-negative number (the leak)",
                   [](double v) { return v >= 0; });
  } else if (x.K_L.size() != 0) {
    RequireVectorSize(x.K_L, n, path + ".K_L");
    RequireEntries(x.K_L, path + ".K_L", "0 (the length actuator has no leak)",
                   [](double v) { return v == 0; });
  }
  if (!std::isfinite(x.min_ee_damping)) {
    Fail(path + ".min_ee_damping", "expected a finite number, got " + Num(x.min_ee_damping));
  }
  if (!std::isfinite(x.spectral_abscissa)) {
    Fail(path + ".spectral_abscissa", "expected a finite number, got " + Num(x.spectral_abscissa));
  }
}

bool SameValues(const ScheduleSample& a, const ScheduleSample& b) {
  const auto same = [](const Eigen::MatrixXd& x, const Eigen::MatrixXd& y) {
    return x.rows() == y.rows() && x.cols() == y.cols() && x == y;
  };
  return a.ee_position == b.ee_position && same(a.ee_orientation, b.ee_orientation) && a.lengths == b.lengths &&
         a.tensions_ref == b.tensions_ref && a.K_T == b.K_T && a.K_L == b.K_L && same(a.K_A, b.K_A) &&
         same(a.anchor_tensions_ref, b.anchor_tensions_ref) && same(a.K_V, b.K_V) &&
         same(a.ee_velocity_ref, b.ee_velocity_ref);
}

}  // namespace

std::string ScheduleSensors::ListName() const {
  std::string name = "ee-tension";
  if (anchor_tension) name += ",anchor-tension";
  if (ee_velocity) name += ",ee-velocity";
  return name;
}

const char* ActuatorKindName(ActuatorKind kind) {
  return kind == ActuatorKind::kRate ? "rate" : "length";
}

const char* InterpolationName(Interpolation interpolation) {
  switch (interpolation) {
    case Interpolation::kLinear: return "linear";
    case Interpolation::kPchip: return "pchip";
    case Interpolation::kSpline: return "spline";
  }
  return "unknown";
}

namespace {

// The inverse of `name` over `values`; *out untouched when no value has that name.
template <typename Enum, std::size_t kCount>
bool FromName(const std::string& text, const Enum (&values)[kCount], const char* (*name)(Enum),
              Enum* out) {
  for (const Enum value : values) {
    if (text == name(value)) {
      *out = value;
      return true;
    }
  }
  return false;
}

}  // namespace

bool ActuatorKindFromName(const std::string& name, ActuatorKind* out) {
  return FromName(name, detail::kActuatorKinds, ActuatorKindName, out);
}

bool InterpolationFromName(const std::string& name, Interpolation* out) {
  return FromName(name, detail::kInterpolations, InterpolationName, out);
}

GainSchedule GainSchedule::FromData(ScheduleData data) {
  const std::string root = detail::kScheduleRoot;
  ValidateRobot(data.robot, root + ".robot");
  const int n = data.robot.num_cables();
  const std::string lag_path = root + ".actuator.winch_lag";
  if (!std::isfinite(data.winch_lag) || data.winch_lag < 0) {
    Fail(lag_path, "expected a non-negative number, got " + Num(data.winch_lag));
  }
  if (data.actuator == ActuatorKind::kLength && data.winch_lag != 0) {
    Fail(lag_path, "expected 0 (only the rate actuator has a winch lag), got " + Num(data.winch_lag));
  }
  if (data.variable != "time") {
    Fail(root + ".scheduling.variable", "expected \"time\" (the only variable of version 1), got \"" +
                                            data.variable + "\"");
  }
  const std::string range = root + ".scheduling";
  if (!std::isfinite(data.s_min)) Fail(range + ".s_min", "expected a finite number, got " + Num(data.s_min));
  if (!std::isfinite(data.s_max) || !(data.s_max > data.s_min)) {
    Fail(range + ".s_max", "expected a finite number greater than s_min = " + Num(data.s_min) +
                               ", got " + Num(data.s_max));
  }
  if (!std::isfinite(data.s_max - data.s_min)) {
    Fail(range + ".s_max", "s_max − s_min overflows (s_min = " + Num(data.s_min) + ", s_max = " +
                               Num(data.s_max) + ")");
  }
  const ScheduleProvenance& p = data.provenance;
  const std::string prov = root + ".provenance";
  if (!std::isfinite(p.structural_alpha) || p.structural_alpha < 0) {
    Fail(prov + ".structural_damping.alpha", "expected a non-negative number, got " + Num(p.structural_alpha));
  }
  if (!std::isfinite(p.structural_beta) || p.structural_beta < 0) {
    Fail(prov + ".structural_damping.beta", "expected a non-negative number, got " + Num(p.structural_beta));
  }
  if (p.elements_per_cable < 0) {
    Fail(prov + ".elements_per_cable",
         "expected an integer >= 0, got " + std::to_string(p.elements_per_cable));
  }
  if (data.design) detail::ValidateDesignRecord(root + ".design", &*data.design);

  auto& samples = data.samples;
  if (samples.size() < 2) {
    Fail(root + ".samples", "expected at least 2 samples, got " + std::to_string(samples.size()));
  }
  for (std::size_t k = 0; k < samples.size(); ++k) {
    ValidateSample(samples[k], n, data.actuator, SamplePath(k));
    ValidateSensorBlocks(samples[k], n, data.sensors, data.robot.platform.has_value(), SamplePath(k));
    ValidateOrientation(samples[k], data.robot.platform.has_value(), SamplePath(k));
    if (samples[k].K_L.size() == 0) samples[k].K_L = Eigen::VectorXd::Zero(n);
    if (k > 0 && !(samples[k].s > samples[k - 1].s)) {
      Fail(SamplePath(k) + ".s", "expected s strictly increasing (greater than samples[" +
                                     std::to_string(k - 1) + "].s = " + Num(samples[k - 1].s) +
                                     "), got " + Num(samples[k].s));
    }
  }
  if (samples.front().s != data.s_min) {
    Fail(SamplePath(0) + ".s", "expected s_min = " + Num(data.s_min) + " (the first sample starts the range), got " +
                                   Num(samples.front().s));
  }
  const std::string last = SamplePath(samples.size() - 1);
  if (!data.periodic && samples.back().s != data.s_max) {
    Fail(last + ".s", "expected s_max = " + Num(data.s_max) +
                          " (the last sample ends a non-periodic range), got " + Num(samples.back().s));
  }
  if (data.periodic && samples.back().s > data.s_max) {
    Fail(last + ".s", "expected a number <= s_max = " + Num(data.s_max) +
                          " (periodic: period = s_max − s_min), got " + Num(samples.back().s));
  }
  if (data.periodic && samples.back().s == data.s_max && !SameValues(samples.back(), samples.front())) {
    Fail(last, std::string("a periodic schedule's sample at s = s_max repeats samples[0] and must equal it "
                           "(ee_position, lengths, tensions_ref, K_T, K_L") +
                   (data.sensors.extended() ? " and the sensor blocks)" : ")"));
  }

  GainSchedule schedule;
  schedule.fingerprint_ = RobotFingerprint(data.robot);
  schedule.tables_ = detail::BuildScheduleTables(data);
  detail::RequireFiniteInterpolation(schedule.tables_, data);
  schedule.data_ = std::move(data);
  return schedule;
}

}  // namespace cdpm

// ParseDisturbance (disturbance.h): the spec strings of `simulate --disturbance`.
#include "cdpm/design/disturbance.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <vector>

#include "cdpm/runtime/input_error.h"
#include "json/json_field.h"

namespace cdpm {
namespace {

std::string Num(double x) { return detail::ShortestDouble(x); }

std::vector<std::string> SplitFields(const std::string& text) {
  std::vector<std::string> fields;
  std::size_t begin = 0;
  for (;;) {
    const std::size_t comma = text.find(',', begin);
    fields.push_back(text.substr(begin, comma == std::string::npos ? std::string::npos : comma - begin));
    if (comma == std::string::npos) return fields;
    begin = comma + 1;
  }
}

// The whole field as a finite number within [min, max] (unit for the message).
double Number(const std::string& field, const std::string& text, double min, double max, const std::string& unit) {
  const std::string range = "expected a number in [" + Num(min) + ", " + Num(max) + "]" + (unit.empty() ? "" : " " + unit);
  if (text.empty()) throw InputError(field + " (empty): " + range);
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0' || errno == ERANGE || !std::isfinite(value) || text.find_first_of("nNiI") != std::string::npos) {
    throw InputError(field + " '" + text + "': " + range);
  }
  if (!(value >= min && value <= max)) throw InputError(field + " " + Num(value) + ": " + range);
  return value;
}

void RequireFieldCount(const std::string& kind, const std::vector<std::string>& fields, std::size_t min,
                       std::size_t max, const std::string& form) {
  if (fields.size() < min || fields.size() > max) {
    throw InputError(kind + ": expected " + form + ", got " + std::to_string(fields.size()) + " field" +
                     (fields.size() == 1 ? "" : "s"));
  }
}

}  // namespace

Disturbance ParseDisturbance(const std::string& spec) {
  const DisturbanceLimits& lim = kDisturbanceLimits;
  const std::size_t colon = spec.find(':');
  const std::string kind = spec.substr(0, colon);
  if (colon == std::string::npos || (kind != "impulse" && kind != "payload" && kind != "gust")) {
    throw InputError("kind '" + kind + "': must be impulse:J,axis,t0[,duration], payload:dm,t0 or gust:rms,fc,seed");
  }
  const std::vector<std::string> f = SplitFields(spec.substr(colon + 1));
  Disturbance d;
  d.spec = spec;
  if (kind == "impulse") {
    d.kind = DisturbanceKind::kImpulse;
    RequireFieldCount(kind, f, 3, 4, "J,axis,t0[,duration]");
    d.impulse = Number("J", f[0], -lim.max_impulse, lim.max_impulse, "N*s");
    if (f[1] == "x" || f[1] == "y" || f[1] == "z") {
      d.axis = f[1][0] - 'x';
    } else {
      throw InputError("axis '" + f[1] + "': must be x, y or z");
    }
    d.start = Number("t0", f[2], 0.0, lim.max_start, "s");
    if (f.size() == 4) {
      d.pulse_duration = Number("duration", f[3], lim.min_pulse_duration, lim.max_pulse_duration, "s");
    }
  } else if (kind == "payload") {
    d.kind = DisturbanceKind::kPayload;
    RequireFieldCount(kind, f, 2, 2, "dm,t0");
    d.mass_change = Number("dm", f[0], -lim.max_mass_change, lim.max_mass_change, "kg");
    d.start = Number("t0", f[1], 0.0, lim.max_start, "s");
  } else {
    d.kind = DisturbanceKind::kGust;
    RequireFieldCount(kind, f, 3, 3, "rms,fc,seed");
    d.rms = Number("rms", f[0], 0.0, lim.max_rms, "N");
    d.corner_hz = Number("fc", f[1], lim.min_corner_hz, lim.max_corner_hz, "Hz");
    const double seed = Number("seed", f[2], 0.0, lim.max_seed, "");
    if (seed != std::floor(seed)) throw InputError("seed " + Num(seed) + ": must be an integer");
    d.seed = static_cast<std::uint64_t>(seed);
  }
  return d;
}

}  // namespace cdpm

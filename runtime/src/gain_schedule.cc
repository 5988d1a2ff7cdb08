#include "cdpm/runtime/gain_schedule.h"

#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "cdpm/runtime/demand.h"
#include "cdpm/runtime/input_error.h"
#include "json/json_field.h"
#include "robot_json.h"

namespace cdpm {
namespace {

using detail::JsonField;

constexpr int kFormatVersion = 1;
constexpr const char* kFormatName = "cdpm-gain-schedule";
constexpr const char* kRoot = "schedule";

std::string Num(double x) { return detail::ShortestDouble(x); }

[[noreturn]] void Fail(const std::string& path, const std::string& message) {
  throw InputError(path + ": " + message);
}

std::string SamplePath(std::size_t k) { return std::string(kRoot) + ".samples[" + std::to_string(k) + "]"; }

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
  return a.ee_position == b.ee_position && a.lengths == b.lengths &&
         a.tensions_ref == b.tensions_ref && a.K_T == b.K_T && a.K_L == b.K_L;
}

void Pack(const ScheduleSample& x, int n, Eigen::Ref<Eigen::VectorXd> column) {
  int at = 0;
  column.segment(at, n * n) = Eigen::Map<const Eigen::VectorXd>(x.K_T.data(), n * n);
  at += n * n;
  column.segment(at, n) = x.K_L;
  at += n;
  column.segment(at, n) = x.lengths;
  at += n;
  column.segment(at, n) = x.tensions_ref;
  at += n;
  column.segment(at, 3) = x.ee_position;
}

bool SameSign(double a, double b) { return (a > 0 && b > 0) || (a < 0 && b < 0); }

// Fritsch–Carlson slopes as in Moler's pchip (Numerical Computing with MATLAB, §3.4):
// the weighted harmonic mean of the neighbouring secants, zero at a local extremum.
double InteriorSlope(double h0, double delta0, double h1, double delta1) {
  if (!SameSign(delta0, delta1)) return 0.0;
  const double w1 = 2 * h1 + h0, w2 = h1 + 2 * h0;
  return (w1 + w2) / (w1 / delta0 + w2 / delta1);
}

// Moler's one-sided three-point end slope, kept shape preserving.
double EndSlope(double h0, double delta0, double h1, double delta1) {
  double d = ((2 * h0 + h1) * delta0 - h0 * delta1) / (h0 + h1);
  if (!SameSign(d, delta0)) {
    d = 0.0;
  } else if (!SameSign(delta0, delta1) && std::fabs(d) > std::fabs(3 * delta0)) {
    d = 3 * delta0;
  }
  return d;
}

Eigen::MatrixXd PchipSlopes(const std::vector<double>& knots, const Eigen::MatrixXd& values,
                            bool periodic) {
  const Eigen::Index m = static_cast<Eigen::Index>(knots.size());
  const Eigen::Index intervals = m - 1;
  Eigen::VectorXd h(intervals);
  for (Eigen::Index k = 0; k < intervals; ++k) h[k] = knots[k + 1] - knots[k];
  Eigen::MatrixXd delta(values.rows(), intervals);
  for (Eigen::Index k = 0; k < intervals; ++k) {
    delta.col(k) = (values.col(k + 1) - values.col(k)) / h[k];
  }
  Eigen::MatrixXd slopes(values.rows(), m);
  for (Eigen::Index r = 0; r < values.rows(); ++r) {
    for (Eigen::Index k = 1; k < intervals; ++k) {
      slopes(r, k) = InteriorSlope(h[k - 1], delta(r, k - 1), h[k], delta(r, k));
    }
    if (periodic) {
      // The seam is an interior knot: its left neighbour is the last interval.
      slopes(r, 0) = InteriorSlope(h[intervals - 1], delta(r, intervals - 1), h[0], delta(r, 0));
      slopes(r, m - 1) = slopes(r, 0);
    } else if (intervals == 1) {
      slopes(r, 0) = slopes(r, 1) = delta(r, 0);
    } else {
      slopes(r, 0) = EndSlope(h[0], delta(r, 0), h[1], delta(r, 1));
      slopes(r, m - 1) = EndSlope(h[intervals - 1], delta(r, intervals - 1), h[intervals - 2],
                                  delta(r, intervals - 2));
    }
  }
  return slopes;
}

// Slopes of the C2 cubic spline (de Boor, A Practical Guide to Splines, ch. IV): at every knot k,
//   h_k m_{k−1} + 2 (h_{k−1} + h_k) m_k + h_{k−1} m_{k+1} = 3 (h_k δ_{k−1} + h_{k−1} δ_k),
// cyclic for a periodic table (its last knot repeats the first), natural ends (f'' = 0) otherwise.
// One sparse LU for all rows: load time stays linear in the number of samples.
Eigen::MatrixXd SplineSlopes(const std::vector<double>& knots, const Eigen::MatrixXd& values,
                             bool periodic) {
  const Eigen::Index m = static_cast<Eigen::Index>(knots.size());
  const Eigen::Index unknowns = periodic ? m - 1 : m;
  std::vector<Eigen::Triplet<double>> entries;
  Eigen::MatrixXd rhs(unknowns, values.rows());
  const auto h = [&](Eigen::Index k) { return knots[k + 1] - knots[k]; };
  const auto delta = [&](Eigen::Index k) -> Eigen::VectorXd {
    return (values.col(k + 1) - values.col(k)) / h(k);
  };
  for (Eigen::Index k = 0; k < unknowns; ++k) {
    if (!periodic && (k == 0 || k == m - 1)) {
      const Eigen::Index interval = k == 0 ? 0 : m - 2, other = k == 0 ? 1 : m - 2;
      entries.emplace_back(k, k, 2.0);
      entries.emplace_back(k, other, 1.0);
      rhs.row(k) = 3.0 * delta(interval).transpose();
      continue;
    }
    // The interval ending at knot k starts at the previous knot (cyclically for a periodic table).
    const Eigen::Index before = k == 0 ? unknowns - 1 : k - 1, next = (k + 1) % unknowns;
    const double h0 = h(before), h1 = h(k);
    entries.emplace_back(k, before, h1);
    entries.emplace_back(k, k, 2.0 * (h0 + h1));
    entries.emplace_back(k, next, h0);  // duplicates (two distinct knots) add up, as they should
    rhs.row(k) = 3.0 * (h1 * delta(before) + h0 * delta(k)).transpose();
  }
  Eigen::SparseMatrix<double> system(unknowns, unknowns);
  system.setFromTriplets(entries.begin(), entries.end());
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu(system);
  CDPM_DEMAND(lu.info() == Eigen::Success);  // strictly diagonally dominant for h > 0
  const Eigen::MatrixXd solution = lu.solve(rhs);
  Eigen::MatrixXd slopes(values.rows(), m);
  slopes.leftCols(unknowns) = solution.transpose();
  if (periodic) slopes.col(m - 1) = slopes.col(0);
  return slopes;
}

// The slopes of the rows [first, first + count) for a cubic method; linear rows keep zeros.
void FillSlopes(Interpolation method, const ScheduleTables& tables, bool periodic, Eigen::Index first,
                Eigen::Index count, Eigen::MatrixXd* slopes) {
  if (method == Interpolation::kLinear || count == 0) return;
  const Eigen::MatrixXd rows = tables.values.middleRows(first, count);
  slopes->middleRows(first, count) = method == Interpolation::kPchip
                                         ? PchipSlopes(tables.knots, rows, periodic)
                                         : SplineSlopes(tables.knots, rows, periodic);
}

ScheduleTables BuildTables(const ScheduleData& data) {
  const int n = data.robot.num_cables();
  const std::size_t count = data.samples.size();
  const bool extra_knot = data.periodic && data.samples.back().s < data.s_max;
  ScheduleTables tables;
  tables.knots.reserve(count + 1);
  for (const auto& x : data.samples) tables.knots.push_back(x.s);
  if (extra_knot) tables.knots.push_back(data.s_max);
  tables.values.resize(PackedSize(n), static_cast<Eigen::Index>(tables.knots.size()));
  for (std::size_t k = 0; k < count; ++k) {
    Pack(data.samples[k], n, tables.values.col(static_cast<Eigen::Index>(k)));
  }
  if (extra_knot) tables.values.col(static_cast<Eigen::Index>(count)) = tables.values.col(0);
  if (data.interpolation != Interpolation::kLinear ||
      data.nominal_interpolation != Interpolation::kLinear) {
    const Eigen::Index gains = GainRows(n);
    tables.slopes.setZero(tables.values.rows(), tables.values.cols());
    FillSlopes(data.interpolation, tables, data.periodic, 0, gains, &tables.slopes);
    FillSlopes(data.nominal_interpolation, tables, data.periodic, gains,
               tables.values.rows() - gains, &tables.slopes);
  }
  return tables;
}

// Finite inputs can still overflow in differences (s from −1e308 to 1e308, gains of ±1e308);
// the evaluation must stay finite, so the tables are checked term by term.
void RequireFiniteInterpolation(const ScheduleTables& t, const ScheduleData& data) {
  const Eigen::Index intervals = static_cast<Eigen::Index>(t.knots.size()) - 1;
  for (Eigen::Index k = 0; k < intervals; ++k) {
    const double h = t.knots[k + 1] - t.knots[k];
    const std::size_t sample = std::min<std::size_t>(k + 1, data.samples.size() - 1);
    bool finite = std::isfinite(h) && h > 0 &&
                  ((t.values.col(k).cwiseAbs() + t.values.col(k + 1).cwiseAbs()).allFinite());
    if (finite && t.slopes.size() != 0) {
      finite = (h * (t.slopes.col(k).cwiseAbs() + t.slopes.col(k + 1).cwiseAbs())).allFinite();
    }
    if (!finite) {
      Fail(SamplePath(sample), "values too large to interpolate from s = " + Num(t.knots[k]) +
                                   " to s = " + Num(t.knots[k + 1]) + " (overflow)");
    }
  }
}

}  // namespace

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

bool InterpolationFromName(const std::string& name, Interpolation* out) {
  for (const Interpolation method : {Interpolation::kLinear, Interpolation::kPchip, Interpolation::kSpline}) {
    if (name == InterpolationName(method)) {
      *out = method;
      return true;
    }
  }
  return false;
}

GainSchedule GainSchedule::FromData(ScheduleData data) {
  const std::string root = kRoot;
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

  auto& samples = data.samples;
  if (samples.size() < 2) {
    Fail(root + ".samples", "expected at least 2 samples, got " + std::to_string(samples.size()));
  }
  for (std::size_t k = 0; k < samples.size(); ++k) {
    ValidateSample(samples[k], n, data.actuator, SamplePath(k));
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
    Fail(last, "a periodic schedule's sample at s = s_max repeats samples[0] and must equal it "
               "(ee_position, lengths, tensions_ref, K_T, K_L)");
  }

  GainSchedule schedule;
  schedule.fingerprint_ = RobotFingerprint(data.robot);
  schedule.tables_ = BuildTables(data);
  RequireFiniteInterpolation(schedule.tables_, data);
  schedule.data_ = std::move(data);
  return schedule;
}

namespace {

Interpolation ParseInterpolation(const JsonField& field) {
  Interpolation interpolation = Interpolation::kPchip;
  InterpolationFromName(field.OneOf({"linear", "pchip", "spline"}), &interpolation);
  return interpolation;
}


ScheduleSample ParseSample(const JsonField& f, int n, ActuatorKind actuator) {
  f.RequireObject();
  ScheduleSample x;
  x.s = f["s"].Number();
  x.ee_position = f["ee_position"].Vector(3);
  x.lengths = f["lengths"].Vector(n);
  x.tensions_ref = f["tensions_ref"].Vector(n);
  const JsonField k_t = f["K_T"];
  k_t.RequireArraySize(static_cast<std::size_t>(n));
  x.K_T.resize(n, n);
  for (int i = 0; i < n; ++i) x.K_T.row(i) = k_t[static_cast<std::size_t>(i)].Vector(n).transpose();
  if (actuator == ActuatorKind::kRate) {
    x.K_L = f["K_L"].Vector(n);
  } else if (auto k_l = f.Optional("K_L")) {
    x.K_L = k_l->Vector(n);
  }
  x.min_ee_damping = f["min_ee_damping"].Number();
  x.spectral_abscissa = f["spectral_abscissa"].Number();
  return x;
}

ScheduleProvenance ParseProvenance(const JsonField& f) {
  f.RequireObject();
  ScheduleProvenance p;
  if (auto goal = f.Optional("goal")) p.goal = goal->String();
  if (auto solver = f.Optional("solver")) p.solver = solver->String();
  if (auto version = f.Optional("tool_version")) p.tool_version = version->String();
  if (auto date = f.Optional("date")) p.date = date->String();
  if (auto damping = f.Optional("structural_damping")) {
    damping->RequireObject();
    if (auto alpha = damping->Optional("alpha")) p.structural_alpha = alpha->NonNegativeNumber();
    if (auto beta = damping->Optional("beta")) p.structural_beta = beta->NonNegativeNumber();
  }
  if (auto elements = f.Optional("elements_per_cable")) p.elements_per_cable = elements->Integer(0);
  if (auto extras = f.Optional("extras")) {
    extras->RequireObject();
    for (const auto& item : extras->json().items()) {
      p.extras[item.key()] = JsonField(item.value(), extras->path() + "." + item.key()).String();
    }
  }
  return p;
}

}  // namespace

GainSchedule ParseGainSchedule(const std::string& json_text, const std::string& where) {
  const nlohmann::json document = detail::ParseJsonText(json_text, where);
  const JsonField root(document, where);
  root.RequireObject();
  if (root["format"].String() != kFormatName) {
    root["format"].FailExpected(std::string("\"") + kFormatName + "\"");
  }
  const JsonField version = root["version"];
  if (version.Integer(1) != kFormatVersion) {
    version.Fail("unsupported major version " + std::to_string(version.Integer(1)) +
                 " (this library reads version " + std::to_string(kFormatVersion) + ")");
  }

  ScheduleData data;
  const JsonField robot = root["robot"];
  robot.RequireObject();
  data.robot = detail::ParseRobotJsonValue(robot.json(), robot.path());
  const JsonField fingerprint = root["robot_fingerprint"];
  const std::string expected_fingerprint = RobotFingerprint(data.robot);
  if (fingerprint.String() != expected_fingerprint) {
    fingerprint.FailExpected("\"" + expected_fingerprint + "\" (the embedded robot's)");
  }

  const JsonField actuator = root["actuator"];
  actuator.RequireObject();
  data.actuator = actuator["model"].OneOf({"rate", "length"}) == "rate" ? ActuatorKind::kRate
                                                                         : ActuatorKind::kLength;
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
  data.provenance = ParseProvenance(root["provenance"]);

  const JsonField samples = root["samples"];
  const std::size_t count = samples.ArraySize();
  if (count < 2) samples.FailExpected("an array of at least 2 samples");
  const int n = data.robot.num_cables();
  data.samples.reserve(count);
  for (std::size_t k = 0; k < count; ++k) data.samples.push_back(ParseSample(samples[k], n, data.actuator));
  try {
    return GainSchedule::FromData(std::move(data));
  } catch (const InputError& e) {
    // FromData names paths from "schedule"; re-root them under `where`.
    const std::string message = e.what();
    if (where != kRoot && message.compare(0, std::string(kRoot).size(), kRoot) == 0) {
      throw InputError(where + message.substr(std::string(kRoot).size()));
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

namespace {

using OrderedJson = nlohmann::ordered_json;

OrderedJson VectorJson(const Eigen::VectorXd& v) {
  OrderedJson out = OrderedJson::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(v[i]);
  return out;
}

OrderedJson SampleJson(const ScheduleSample& x, ActuatorKind actuator) {
  OrderedJson k_t = OrderedJson::array();
  for (Eigen::Index i = 0; i < x.K_T.rows(); ++i) k_t.push_back(VectorJson(x.K_T.row(i).transpose()));
  OrderedJson out = {{"s", x.s},
                     {"ee_position", VectorJson(x.ee_position)},
                     {"lengths", VectorJson(x.lengths)},
                     {"tensions_ref", VectorJson(x.tensions_ref)},
                     {"K_T", k_t}};
  if (actuator == ActuatorKind::kRate) out["K_L"] = VectorJson(x.K_L);
  out["min_ee_damping"] = x.min_ee_damping;
  out["spectral_abscissa"] = x.spectral_abscissa;
  return out;
}

// Objects one key per line; arrays of numbers (or of arrays of numbers) on one line; arrays of
// objects one compact element per line: readable, and diff-friendly for 1000 samples.
std::string PrettyJson(const OrderedJson& value, int indent) {
  const std::string pad(indent + 2, ' '), close(indent, ' ');
  if (value.is_object() && !value.empty()) {
    std::string text = "{\n";
    std::size_t i = 0;
    for (const auto& item : value.items()) {
      text += pad + OrderedJson(item.key()).dump() + ": " + PrettyJson(item.value(), indent + 2);
      text += ++i < value.size() ? ",\n" : "\n";
    }
    return text + close + "}";
  }
  const bool has_objects =
      value.is_array() && std::any_of(value.begin(), value.end(), [](const OrderedJson& e) { return e.is_object(); });
  if (!has_objects) return value.dump();
  std::string text = "[\n";
  for (std::size_t i = 0; i < value.size(); ++i) {
    text += pad + value[i].dump() + (i + 1 < value.size() ? ",\n" : "\n");
  }
  return text + close + "]";
}

}  // namespace

std::string GainScheduleToJson(const GainSchedule& schedule) {
  const ScheduleData& d = schedule.data();
  const ScheduleProvenance& p = d.provenance;
  OrderedJson extras = OrderedJson::object();
  for (const auto& [key, value] : p.extras) extras[key] = value;
  OrderedJson document = {
      {"format", kFormatName},
      {"version", kFormatVersion},
      {"robot", OrderedJson::parse(RobotToJson(d.robot))},
      {"robot_fingerprint", schedule.fingerprint()},
      {"actuator", {{"model", ActuatorKindName(d.actuator)}, {"winch_lag", d.winch_lag}}},
      {"scheduling",
       {{"variable", d.variable},
        {"s_min", d.s_min},
        {"s_max", d.s_max},
        {"periodic", d.periodic},
        {"interpolation", InterpolationName(d.interpolation)},
        {"nominal_interpolation", InterpolationName(d.nominal_interpolation)}}},
      {"provenance",
       {{"goal", p.goal},
        {"solver", p.solver},
        {"structural_damping", {{"alpha", p.structural_alpha}, {"beta", p.structural_beta}}},
        {"elements_per_cable", p.elements_per_cable},
        {"tool_version", p.tool_version},
        {"date", p.date},
        {"extras", extras}}},
      {"samples", OrderedJson::array()}};
  for (const auto& x : d.samples) document["samples"].push_back(SampleJson(x, d.actuator));
  return PrettyJson(document, 0) + "\n";
}

void SaveGainSchedule(const GainSchedule& schedule, const std::string& path) {
  detail::WriteFileAtomically(path, GainScheduleToJson(schedule));
}

}  // namespace cdpm

// Writing a schedule file: GainScheduleToJson / SaveGainSchedule (docs/schedule-format.md, "Writing").
#include <algorithm>
#include <string>

#include "cdpm/runtime/gain_schedule.h"
#include "schedule_format.h"
#include "schedule_pretty_json.h"
#include "schedule_sensors_json.h"

namespace cdpm {
namespace {

using detail::PrettyJson;
using OrderedJson = nlohmann::ordered_json;

OrderedJson VectorJson(const Eigen::VectorXd& v) {
  OrderedJson out = OrderedJson::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(v[i]);
  return out;
}

OrderedJson MatrixJson(const Eigen::MatrixXd& m) {  // row by row
  OrderedJson out = OrderedJson::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) out.push_back(VectorJson(m.row(i).transpose()));
  return out;
}

OrderedJson SampleJson(const ScheduleSample& x, ActuatorKind actuator, const ScheduleSensors& sensors) {
  OrderedJson k_t = MatrixJson(x.K_T);
  OrderedJson out = {{"s", x.s},
                     {"ee_position", VectorJson(x.ee_position)}};
  if (x.ee_orientation.size() != 0) out["ee_orientation"] = VectorJson(x.ee_orientation);
  out["lengths"] = VectorJson(x.lengths);
  out["tensions_ref"] = VectorJson(x.tensions_ref);
  out["K_T"] = k_t;
  if (actuator == ActuatorKind::kRate) out["K_L"] = VectorJson(x.K_L);
  if (sensors.anchor_tension) {
    out["K_A"] = MatrixJson(x.K_A);
    out["anchor_tensions_ref"] = VectorJson(x.anchor_tensions_ref);
  }
  if (sensors.ee_velocity) {
    out["K_V"] = MatrixJson(x.K_V);
    out["ee_velocity_ref"] = VectorJson(x.ee_velocity_ref);
  }
  out["min_ee_damping"] = x.min_ee_damping;
  out["spectral_abscissa"] = x.spectral_abscissa;
  return out;
}

OrderedJson DesignJson(const ScheduleDesignRecord& r) {
  OrderedJson out = {{"trajectory", OrderedJson::parse(r.trajectory_json)},
          {"ik", r.ik},
          {"goal", r.goal},
          {"structure", r.structure},
          {"samples", r.samples},
          {"damping_target", r.damping_target},
          {"decay_min", r.decay_min},
          {"participation_min", r.participation_min},
          {"gain_bound", r.gain_bound},
          {"structural_damping", r.structural_damping}};
  if (r.vibration) {
    const ScheduleVibrationWeights& w = *r.vibration;
    out["vibration"] = {{"rate_weight", w.rate_weight},
                        {"offset_weight", w.offset_weight},
                        {"impulse_weights",
                         {w.impulse_weights[0], w.impulse_weights[1], w.impulse_weights[2]}},
                        {"start_weight", w.start_weight}};
    // Written only when set, so that a file from before these keys reads back as it was.
    if (w.tension_weight != 0.0) out["vibration"]["tension_weight"] = w.tension_weight;
    if (w.continuity) out["vibration"]["continuity"] = *w.continuity;
    if (w.repair_damping_margin_max) {
      out["vibration"]["repair_damping_margin_max"] = *w.repair_damping_margin_max;
    }
  }
  if (!r.reach_caps.empty()) {  // written only when a target was capped (older files unchanged)
    OrderedJson caps = OrderedJson::array();
    for (const ScheduleTargetCap& c : r.reach_caps) {
      caps.push_back({{"target", c.target},
                      {"requested", c.requested},
                      {"reached", c.reached},
                      {"margin", c.margin},
                      {"s", c.s},
                      {"mode_frequency_hz", c.mode_frequency_hz},
                      {"mode_participation", c.mode_participation},
                      {"samples_missed", c.samples_missed}});
    }
    out["reach_caps"] = caps;
  }
  return out;
}

}  // namespace

std::string GainScheduleToJson(const GainSchedule& schedule) {
  const ScheduleData& d = schedule.data();
  const ScheduleProvenance& p = d.provenance;
  OrderedJson extras = OrderedJson::object();
  for (const auto& [key, value] : p.extras) extras[key] = value;
  OrderedJson document = {
      {"format", detail::kScheduleFormatName},
      {"version", detail::kScheduleFormatVersion},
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
        {"extras", extras}}}};
  if (d.sensors.extended()) {  // absent: the EE-end tensions alone (files stay as they were)
    document["sensors"] = detail::ScheduleSensorsJson(d.sensors);
  }
  if (d.design) document["design"] = DesignJson(*d.design);
  OrderedJson& samples = document["samples"] = OrderedJson::array();
  for (const auto& x : d.samples) samples.push_back(SampleJson(x, d.actuator, d.sensors));
  return PrettyJson(document, 0) + "\n";
}

void SaveGainSchedule(const GainSchedule& schedule, const std::string& path) {
  detail::WriteFileAtomically(path, GainScheduleToJson(schedule));
}

}  // namespace cdpm

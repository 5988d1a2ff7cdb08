#pragma once
// Schedules built in code for the runtime tests (and the stored examples, see gain_schedule_test).
#include <Eigen/Dense>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "cdpm/runtime/gain_schedule.h"
#include "cdpm/runtime/input_error.h"
#include "cdpm/runtime/robot_description.h"

namespace cdpm::testing {

// A schedule on the paper robot (N = 4) whose packed entry r (ScheduleTables order: K_T
// column-major, K_L, lengths, tensions_ref, ee_position) at sample s is value(r, s).
inline ScheduleData MakeSchedule(const std::vector<double>& s,
                                 const std::function<double(int, double)>& value,
                                 Interpolation interpolation, bool periodic, double s_max,
                                 ActuatorKind actuator = ActuatorKind::kRate) {
  ScheduleData data;
  data.robot = PaperRobot();
  data.actuator = actuator;
  data.s_min = s.front();
  data.s_max = s_max;
  data.periodic = periodic;
  data.interpolation = interpolation;
  data.nominal_interpolation = interpolation;
  data.provenance.goal = "test";
  const int n = data.robot.num_cables();
  for (const double sk : s) {
    Eigen::VectorXd packed(PackedSize(n));
    for (int r = 0; r < packed.size(); ++r) packed[r] = value(r, sk);
    ScheduleSample x;
    x.s = sk;
    x.K_T = Eigen::Map<const Eigen::MatrixXd>(packed.data(), n, n);
    x.K_L = packed.segment(n * n, n);
    x.lengths = packed.segment(n * n + n, n);
    x.tensions_ref = packed.segment(n * n + 2 * n, n);
    x.ee_position = packed.segment<3>(n * n + 3 * n);
    if (actuator == ActuatorKind::kLength) x.K_L.setZero();
    data.samples.push_back(x);
  }
  return data;
}

// The example of examples/schedules/: the paper robot on the paper circle (model.md §1:
// R = 1 m, T = 10 s, centred 10 m below the anchors), `count` samples over one period.
// Illustrative values only, not a design: straight-chord lengths |A_i − p|, the minimum-norm
// massless tension distribution Σ T_i u_i = m g e_z, decentralised gains K_T = −g(s)·I with a
// small asymmetric coupling, constant leak. The closed-loop figures are not computed (written as 0).
inline ScheduleData CircleExample(int count, ActuatorKind actuator, Interpolation interpolation) {
  constexpr double kPi = 3.14159265358979323846;
  constexpr double kRadius = 1.0, kPeriod = 10.0;
  ScheduleData data;
  data.robot = PaperRobot();
  data.actuator = actuator;
  data.winch_lag = actuator == ActuatorKind::kRate ? 0.05 : 0.0;
  data.s_min = 0.0;
  data.s_max = kPeriod;
  data.periodic = true;
  data.interpolation = interpolation;
  data.nominal_interpolation = interpolation;
  data.provenance.goal = "example";
  data.provenance.solver = "none";
  data.provenance.tool_version = "cdpm 0.1.0";
  data.provenance.date = "2026-12-12T00:00:00Z";
  data.provenance.elements_per_cable = 5;
  data.provenance.extras["note"] =
      "illustrative values for docs/schedule-format.md, not a design: chord lengths, massless "
      "tensions, hand-set gains; figures not computed";
  const int n = data.robot.num_cables();
  const double omega = 2 * kPi / kPeriod;
  const double weight = data.robot.ee_mass * data.robot.gravity;
  for (int k = 0; k < count; ++k) {
    ScheduleSample x;
    x.s = kPeriod * k / count;
    x.ee_position = Eigen::Vector3d(kRadius * std::cos(omega * x.s), kRadius * std::sin(omega * x.s), 0);
    Eigen::MatrixXd u(3, n);
    x.lengths.resize(n);
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d d = data.robot.anchors[i] - x.ee_position;
      x.lengths[i] = d.norm();
      u.col(i) = d / d.norm();
    }
    x.tensions_ref = u.transpose() * (u * u.transpose()).ldlt().solve(Eigen::Vector3d(0, 0, weight));
    // Integral force feedback pays cable out when its tension rises: K_T = −g·I, g > 0.
    const double g = actuator == ActuatorKind::kRate ? 2e-4 : 2e-5;  // (m/s)/N or m/N
    x.K_T = -g * (1 + 0.1 * std::sin(omega * x.s)) * Eigen::MatrixXd::Identity(n, n);
    x.K_T(0, 1) = -0.05 * g * std::cos(omega * x.s);  // asymmetric: rows and columns differ
    x.K_T(1, 0) = -0.03 * g;
    x.K_L = Eigen::VectorXd::Constant(n, actuator == ActuatorKind::kRate ? 0.5 : 0.0);
    data.samples.push_back(x);
  }
  return data;
}

// The InputError message that `call` throws, or "accepted" when it throws none.
inline std::string RejectionMessage(const std::function<void()>& call) {
  try {
    call();
  } catch (const InputError& e) {
    return e.what();
  }
  return "accepted";
}

// A valid design record; its trajectory's keys are not in the order of nlohmann's dump().
inline ScheduleDesignRecord DesignRecordExample() {
  ScheduleDesignRecord r;
  r.trajectory_json = R"({"type": "circle", "name": "ü \" ", "center": [0.0, -0.0, 1e-300],
                          "radius": 1, "period": 10.000000000000002})";
  r.ik = "sag";
  r.goal = "max-damping";
  r.structure = "full";
  r.samples = 40;
  r.damping_target = 0.7;
  r.decay_min = 0.5;
  r.participation_min = 0.2;
  r.gain_bound = 10.0;
  r.structural_damping = "assumed";
  return r;
}

// Gives `data` the blocks of the extended sensor sets (docs/schedule-format.md, "Sensors"),
// smooth in s: K_A = a(s)·(−I + coupling), T_a,ref = T_ref + 5 N, K_V with every entry set,
// v_ref = a velocity of the order of the circle's. Illustrative values, not a design.
inline void AddSensorBlocks(ScheduleData* data, bool anchor_tension, bool ee_velocity) {
  data->sensors.anchor_tension = anchor_tension;
  data->sensors.ee_velocity = ee_velocity;
  const int n = data->robot.num_cables();
  for (ScheduleSample& x : data->samples) {
    const double a = 1.0 + 0.2 * std::sin(0.6 * x.s);
    if (anchor_tension) {
      x.K_A = -3e-5 * a * Eigen::MatrixXd::Identity(n, n);
      x.K_A(0, n - 1) = 2e-6 * a;
      x.anchor_tensions_ref = x.tensions_ref + Eigen::VectorXd::Constant(n, 5.0);
    }
    if (ee_velocity) {
      x.K_V.resize(n, 3);
      for (int i = 0; i < n; ++i)
        for (int c = 0; c < 3; ++c) x.K_V(i, c) = 0.05 * a * ((i + 2 * c) % 3 - 1);
      x.ee_velocity_ref = Eigen::Vector3d(-0.6 * std::sin(0.6 * x.s), 0.6 * std::cos(0.6 * x.s), 0.0);
    }
  }
  if (data->periodic && data->samples.back().s == data->s_max) {  // the repeat equals samples[0]
    const double s_max = data->samples.back().s;
    data->samples.back() = data->samples.front();
    data->samples.back().s = s_max;
  }
}

}  // namespace cdpm::testing

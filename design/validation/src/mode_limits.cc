#include "cdpm/design/mode_limits.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include <Eigen/Eigenvalues>
#include <nlohmann/json.hpp>
#include <unsupported/Eigen/MatrixFunctions>

#include "cdpm/design/closed_loop.h"
#include "cdpm/design/lqr.h"
#include "cdpm/design/lqr_reference.h"
#include "cdpm/design/modal_analysis.h"
#include "cdpm/runtime/demand.h"
#include "cdpm/runtime/input_error.h"

namespace cdpm {
namespace detail {
namespace {

using Complex = std::complex<double>;

double Damping(Complex lambda) {
  const double magnitude = std::abs(lambda);
  return magnitude > 0.0 ? -lambda.real() / magnitude : 0.0;
}

// The mode's own controlled subsystem (see AnalyzeModeLimits): state [q, q̇] (length) or
// [q, q̇, ℓ] (rate) or [q, q̇, ℓ, ν] (rate with lag τ), u the actuator command.
struct ModalSubsystem {
  Eigen::MatrixXd A, B, Q;
};

ModalSubsystem MakeSubsystem(double omega, double modal_damping, const Eigen::RowVectorXd& b,
                             const ActuatorModel& actuator, double winch_weight) {
  const int N = static_cast<int>(b.size());
  const bool length = actuator.kind == ActuatorKind::kLength;
  const bool lag = !length && actuator.winch_lag > 0.0;
  const int n = 2 + (length ? 0 : N) + (lag ? N : 0);
  ModalSubsystem s;
  s.A = Eigen::MatrixXd::Zero(n, n);
  s.B = Eigen::MatrixXd::Zero(n, N);
  s.Q = Eigen::MatrixXd::Zero(n, n);
  s.A(0, 1) = 1.0;
  s.A(1, 0) = -omega * omega;
  s.A(1, 1) = -modal_damping;
  s.Q(0, 0) = omega * omega;  // 2 × the modal energy: ω² q² + q̇²
  s.Q(1, 1) = 1.0;
  if (length) {
    s.B.row(1) = b;
    return s;
  }
  s.A.block(1, 2, 1, N) = b;
  s.Q.block(2, 2, N, N).diagonal().setConstant(winch_weight);
  if (lag) {  // ℓ̇ = ν, τ ν̇ = −ν + u
    s.A.block(2, 2 + N, N, N).setIdentity();
    s.A.block(2 + N, 2 + N, N, N).diagonal().setConstant(-1.0 / actuator.winch_lag);
    s.B.block(2 + N, 0, N, N).diagonal().setConstant(1.0 / actuator.winch_lag);
  } else {
    s.B.block(2, 0, N, N).setIdentity();
  }
  return s;
}

// Largest node displacement of a mode shape [m per unit of q].
double MaxNodeDisplacement(const Eigen::VectorXd& phi) {
  double largest = 0.0;
  for (int k = 0; k + 2 < phi.size(); k += 3) largest = std::max(largest, phi.segment<3>(k).norm());
  return largest;
}

struct MatchedMode {
  double damping = NAN, frequency_hz = NAN, share = NAN;
};

// For each mode of `below`, the eigenvalue of the closed-loop matrix `a_cl` (state starting with
// Δx, ndof) whose eigenvector's displacement part x has the largest mass-weighted share
// |φᵀ M x|² / (xᴴ M x) of the mode, assigned one-to-one greedily by share (Im λ >= 0 only).
std::vector<MatchedMode> MatchModes(const Eigen::MatrixXd& a_cl, const LinearModel& linear, const Modes& modes,
                                    const std::vector<ModeLimit>& below) {
  const int ndof = linear.num_dofs();
  const Eigen::EigenSolver<Eigen::MatrixXd> eigen(a_cl, /*computeEigenvectors=*/true);
  CDPM_DEMAND(eigen.info() == Eigen::Success);
  const Eigen::VectorXcd lambda = eigen.eigenvalues();
  std::vector<int> candidates;
  for (int k = 0; k < lambda.size(); ++k) {
    if (lambda(k).imag() >= 0.0) candidates.push_back(k);
  }
  const int nm = static_cast<int>(below.size()), nc = static_cast<int>(candidates.size());
  Eigen::MatrixXd share(nm, nc);
  const Eigen::MatrixXcd mass = linear.mass.cast<Complex>();
  for (int c = 0; c < nc; ++c) {
    const Eigen::VectorXcd x = eigen.eigenvectors().col(candidates[c]).head(ndof);
    const Eigen::VectorXcd Mx = mass * x;
    const double norm = x.dot(Mx).real();
    for (int i = 0; i < nm; ++i) {
      const Complex p = modes.shapes.col(below[i].index - 1).cast<Complex>().dot(Mx);
      share(i, c) = norm > 0.0 ? std::norm(p) / norm : 0.0;
    }
  }
  std::vector<MatchedMode> out(nm);
  std::vector<bool> mode_done(nm, false), candidate_used(nc, false);
  for (int assigned = 0; assigned < std::min(nm, nc); ++assigned) {
    double best = -1.0;
    int bi = -1, bc = -1;
    for (int i = 0; i < nm; ++i) {
      if (mode_done[i]) continue;
      for (int c = 0; c < nc; ++c) {
        if (!candidate_used[c] && share(i, c) > best) best = share(i, c), bi = i, bc = c;
      }
    }
    if (bi < 0) break;
    mode_done[bi] = candidate_used[bc] = true;
    const Complex l = lambda(candidates[bc]);
    out[bi] = {Damping(l), l.imag() / (2.0 * M_PI), best};
  }
  return out;
}

// Peak winch command max_t max_i |u_i(t)| of ṡ = F s, u = −K s from s₀, sampled exactly
// (e^{F h} once) at 64 points per period of the mode over 6 periods (the peak comes first).
double PeakCommand(const Eigen::MatrixXd& F, const Eigen::MatrixXd& K, const Eigen::VectorXd& s0,
                   double omega) {
  const double period = 2.0 * M_PI / omega, h = period / 64.0;
  const Eigen::MatrixXd step = (F * h).exp();
  Eigen::VectorXd s = s0;
  double peak = 0.0;
  for (int k = 0; k <= 6 * 64; ++k) {
    peak = std::max(peak, (K * s).cwiseAbs().maxCoeff());
    s = step * s;
  }
  return peak;
}

std::string Format(double v, const char* format) {
  if (std::isnan(v)) return "-";
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), format, v);
  return buffer;
}

nlohmann::json Number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

}  // namespace
}  // namespace detail

void ModeLimitsOptions::Validate() const {
  auto fail = [](const std::string& field, double value, const std::string& rule) {
    std::ostringstream out;
    out << "limits." << field << " = " << value << ": " << rule;
    throw InputError(out.str());
  };
  if (!(max_frequency_hz > 0.0) || !std::isfinite(max_frequency_hz)) fail("max_frequency_hz", max_frequency_hz, "must be > 0 [Hz]");
  if (!(participation_min >= 0.0 && participation_min <= 1.0)) fail("participation_min", participation_min, "must be in [0, 1]");
  if (!std::isfinite(decade_min) || !std::isfinite(decade_max) || decade_min > decade_max) {
    fail("decade_min", decade_min, "must be finite and <= decade_max");
  }
  if (decade_max - decade_min > 40.0) fail("decade_max", decade_max, "the sweep spans at most 40 decades");
  if (steps_per_decade < 1 || steps_per_decade > 20) fail("steps_per_decade", steps_per_decade, "must be in [1, 20]");
  if (!(winch_offset_weight > 0.0) || !std::isfinite(winch_offset_weight)) fail("winch_offset_weight", winch_offset_weight, "must be > 0");
  if (!(reference_amplitude > 0.0) || !std::isfinite(reference_amplitude)) fail("reference_amplitude", reference_amplitude, "must be > 0 [m]");
  if (!(max_effort > 0.0)) fail("max_effort", max_effort, "must be > 0");
}

namespace {

// The measured rows of every sensor block: EE-end tensions (N × ndof), anchor-end tensions
// (N × ndof; zero where the model has none) and the EE velocity (3 × ndof).
struct SensorRows {
  Eigen::MatrixXd ee, anchor, velocity;
};

ModeLimitsReport Analyze(const LinearModel& linear, const SensorRows& rows, const ActuatorModel& actuator,
                         const Gains* gains, const ModeLimitsOptions& options) {
  options.Validate();
  actuator.Validate();
  const int N = linear.num_cables(), ndof = linear.num_dofs();
  if (gains) gains->Validate(N, "gains");

  ModeLimitsReport report;
  report.with_gains = gains != nullptr;
  for (const SensorSet& set : options.sensor_sets) report.sensor_set_names.push_back(set.Name());

  const Modes modes = ComputeModes(linear);
  std::vector<int> below;
  for (int j = 0; j < modes.frequencies_hz.size(); ++j) {
    if (modes.frequencies_hz[j] > 0.0 && modes.frequencies_hz[j] < options.max_frequency_hz) below.push_back(j);
  }
  const double mean_d = linear.feedthrough.cwiseAbs().mean();
  const Eigen::MatrixXd& C_ee = rows.ee;
  const Eigen::MatrixXd& C_anchor = rows.anchor;
  const Eigen::MatrixXd& C_vel = rows.velocity;

  // Per-mode figures that need no feedback.
  enum Block { kEeTension, kAnchorTension, kEeVelocity };
  std::vector<std::array<double, 3>> visibility;
  for (int j : below) {
    ModeLimit m;
    m.index = j + 1;
    m.frequency_hz = modes.frequencies_hz[j];
    m.ee_participation = modes.ee_participation[j];
    m.is_ee_mode = m.ee_participation >= options.participation_min;
    const Eigen::VectorXd phi = modes.shapes.col(j);
    const double omega = 2.0 * M_PI * m.frequency_hz;
    m.open_loop_damping = phi.dot(linear.damping * phi) / (2.0 * omega);
    const Eigen::RowVectorXd b = phi.transpose() * linear.input;
    m.controllability = b.squaredNorm() / (omega * omega * mean_d);
    visibility.push_back({(C_ee * phi).norm() / omega, (C_anchor * phi).norm() / omega, (C_vel * phi).norm()});
    report.modes.push_back(m);
  }
  // Observability relative to the most visible EE mode of each block (all modes if none is below).
  std::array<double, 3> reference{0.0, 0.0, 0.0};
  bool any_ee = false;
  for (const ModeLimit& m : report.modes) any_ee = any_ee || m.is_ee_mode;
  if (!any_ee && !report.modes.empty()) {
    report.notes.push_back("no EE mode below the cap: observability is relative to the most visible mode");
  }
  for (std::size_t k = 0; k < report.modes.size(); ++k) {
    if (any_ee && !report.modes[k].is_ee_mode) continue;
    for (int b = 0; b < 3; ++b) reference[b] = std::max(reference[b], visibility[k][b]);
  }
  for (std::size_t k = 0; k < report.modes.size(); ++k) {
    std::array<double, 3> relative;
    for (int b = 0; b < 3; ++b) relative[b] = reference[b] > 0.0 ? visibility[k][b] / reference[b] : 0.0;
    for (const SensorSet& set : options.sensor_sets) {
      double o = 0.0;
      if (set.ee_tension) o = std::max(o, relative[kEeTension]);
      if (set.anchor_tension) o = std::max(o, relative[kAnchorTension]);
      if (set.ee_velocity) o = std::max(o, relative[kEeVelocity]);
      report.modes[k].observability.push_back(o);
    }
  }

  // With the gains, and with the vibration LQR: the closed-loop eigenvalue that each mode became.
  if (gains && !report.modes.empty()) {
    const std::vector<detail::MatchedMode> matched =
        detail::MatchModes(ClosedLoopMatrix(linear, actuator, *gains), linear, modes, report.modes);
    for (std::size_t i = 0; i < matched.size(); ++i) {
      report.modes[i].scheduled_damping = matched[i].damping;
      report.modes[i].scheduled_frequency_hz = matched[i].frequency_hz;
      report.modes[i].scheduled_shape_share = matched[i].share;
    }
  }
  const int plant_states = ClosedLoopStateCount(ndof, N, actuator);
  if (plant_states <= options.max_vibration_lqr_states) {
    report.vibration = ComputeVibrationLqr(linear, actuator, options.vibration);
  } else {
    report.vibration.lqr.message = "not solved: " + std::to_string(plant_states) + " states > " +
                                   std::to_string(options.max_vibration_lqr_states);
    report.vibration.h2_cost = NAN;
    report.vibration.impulse_cost = {NAN, NAN, NAN};
    report.notes.push_back("the vibration LQR reference was skipped: " + report.vibration.lqr.message);
  }
  if (report.vibration.lqr.solved() && !report.modes.empty()) {
    Eigen::MatrixXd A, B;
    OpenLoopPlant(linear, actuator, &A, &B);
    const std::vector<detail::MatchedMode> matched =
        detail::MatchModes(A - B * report.vibration.lqr.K, linear, modes, report.modes);
    for (std::size_t i = 0; i < matched.size(); ++i) report.modes[i].vibration_lqr_damping = matched[i].damping;
  }

  // Full-state LQR aimed at each mode alone, effort swept.
  std::vector<double> weights;
  const int steps = static_cast<int>(std::round((options.decade_max - options.decade_min) * options.steps_per_decade));
  for (int k = 0; k <= steps; ++k) weights.push_back(std::pow(10.0, options.decade_min + double(k) / options.steps_per_decade));
  int undamped = 0;
  for (ModeLimit& m : report.modes) {
    const Eigen::VectorXd phi = modes.shapes.col(m.index - 1);
    const double omega = 2.0 * M_PI * m.frequency_hz;
    const Eigen::RowVectorXd b = phi.transpose() * linear.input;
    if (!(m.open_loop_damping > 0.0)) ++undamped;
    const double winch_weight = options.winch_offset_weight *
                                std::max(b.squaredNorm() / (omega * omega), 1e-12 * mean_d);
    const detail::ModalSubsystem sub =
        detail::MakeSubsystem(omega, 2.0 * omega * m.open_loop_damping, b, actuator, winch_weight);
    Eigen::VectorXd s0 = Eigen::VectorXd::Zero(sub.A.rows());
    s0(0) = options.reference_amplitude / detail::MaxNodeDisplacement(phi);
    for (double r : weights) {
      ++report.lqr_solves;
      const LqrSolution lqr = SolveLqr(sub.A, sub.B, sub.Q, r * Eigen::MatrixXd::Identity(N, N));
      if (!lqr.solved()) {
        ++report.lqr_failures;
        continue;
      }
      const Eigen::VectorXcd poles =
          Eigen::EigenSolver<Eigen::MatrixXd>(sub.A - sub.B * lqr.K, false).eigenvalues();
      double zeta = 1.0;  // the least damped pole of the mode's controlled subsystem
      for (int k = 0; k < poles.size(); ++k) zeta = std::min(zeta, detail::Damping(poles(k)));
      const double effort = detail::PeakCommand(sub.A - sub.B * lqr.K, lqr.K, s0, omega);
      if (std::isnan(m.lqr_max_effort_damping)) m.lqr_max_effort_damping = zeta;  // smallest r solved
      if (effort <= options.max_effort && !(zeta <= m.lqr_best_damping)) {
        m.lqr_best_damping = zeta;
        m.lqr_best_effort_weight = r;
        m.lqr_best_effort = effort;
      }
    }
  }
  if (undamped > 0) {
    report.notes.push_back(std::to_string(undamped) + " mode(s) below the cap have no structural damping: "
                           "their LQR needs a damped or controllable plant (give the damping the design assumes)");
  }
  if (report.lqr_failures > 0) {
    report.notes.push_back(std::to_string(report.lqr_failures) + " of " + std::to_string(report.lqr_solves) +
                           " Riccati solves had no stabilising solution; those weights are skipped");
  }
  return report;
}

}  // namespace

ModeLimitsReport AnalyzeModeLimits(const FeModel& model, const Equilibrium& equilibrium,
                                   const LinearModel& linear, const ActuatorModel& actuator,
                                   const Gains* gains, const ModeLimitsOptions& options) {
  const int N = linear.num_cables();
  CDPM_DEMAND(model.num_dofs() == linear.num_dofs() && model.num_cables() == N);
  const SensorOutputs sensors = ComputeSensorOutputs(model, equilibrium, SensorSet{true, true, true});
  return Analyze(linear, {sensors.position.topRows(N), sensors.position.middleRows(N, N), sensors.velocity.bottomRows(3)},
                 actuator, gains, options);
}

ModeLimitsReport AnalyzePlatformModeLimits(const LinearModel& linear, const ActuatorModel& actuator,
                                           const Gains* gains, const ModeLimitsOptions& options) {
  const int N = linear.num_cables(), ndof = linear.num_dofs();
  CDPM_DEMAND(linear.ee_num_dofs == 6 && linear.ee_dof >= 0 && linear.ee_dof + 6 <= ndof);
  SensorRows rows{linear.output, Eigen::MatrixXd::Zero(N, ndof), Eigen::MatrixXd::Zero(3, ndof)};
  rows.velocity.middleCols(linear.ee_dof, 3).setIdentity();  // the velocity of G
  ModeLimitsReport report = Analyze(linear, rows, actuator, gains, options);
  report.notes.push_back("rigid platform: no anchor-end tension rows in its linearisation (their observability "
                         "is shown as 0); the EE velocity is that of the centre of mass");
  return report;
}

std::string ModeLimitsTable(const ModeLimitsReport& report) {
  using detail::Format;
  std::ostringstream out;
  out << "mode  f [Hz]    pi      EE  zeta open  ";
  if (report.with_gains) out << "zeta sched  (f [Hz], shape)  ";
  out << "zeta LQR best  (r, effort)         zeta LQR r_min  zeta vib-LQR  controllab.";
  for (std::size_t k = 0; k < report.sensor_set_names.size(); ++k) out << "  observ. S" << k + 1;
  out << "\n";
  for (const ModeLimit& m : report.modes) {
    char head[96];
    std::snprintf(head, sizeof(head), "%4d  %8.4f  %.4f  %s  %9.2e  ", m.index, m.frequency_hz, m.ee_participation,
                  m.is_ee_mode ? "EE" : "  ", m.open_loop_damping);
    out << head;
    if (report.with_gains) {
      char s[96];
      std::snprintf(s, sizeof(s), "%10s  (%7s, %5s)     ", Format(m.scheduled_damping, "%.4f").c_str(),
                    Format(m.scheduled_frequency_hz, "%.3f").c_str(), Format(m.scheduled_shape_share, "%.2f").c_str());
      out << s;
    }
    char l[128];
    std::snprintf(l, sizeof(l), "%13s  (%8s, %8s)  %14s  %12s  %11.3e", Format(m.lqr_best_damping, "%.4f").c_str(),
                  Format(m.lqr_best_effort_weight, "%.0e").c_str(), Format(m.lqr_best_effort, "%.2e").c_str(),
                  Format(m.lqr_max_effort_damping, "%.4f").c_str(), Format(m.vibration_lqr_damping, "%.4f").c_str(),
                  m.controllability);
    out << l;
    for (double o : m.observability) {
      char s[32];
      std::snprintf(s, sizeof(s), "  %11.2e", o);
      out << s;
    }
    out << "\n";
  }
  for (std::size_t k = 0; k < report.sensor_set_names.size(); ++k) {
    out << "S" << k + 1 << ": " << report.sensor_set_names[k] << "\n";
  }
  return out.str();
}

std::string ModeLimitsJson(const ModeLimitsReport& report) {
  using detail::Number;
  nlohmann::json modes = nlohmann::json::array();
  for (const ModeLimit& m : report.modes) {
    nlohmann::json j = {{"index", m.index},
                        {"frequency_hz", m.frequency_hz},
                        {"ee_participation", m.ee_participation},
                        {"is_ee_mode", m.is_ee_mode},
                        {"open_loop_damping", m.open_loop_damping},
                        {"lqr_best_damping", Number(m.lqr_best_damping)},
                        {"lqr_best_effort_weight", Number(m.lqr_best_effort_weight)},
                        {"lqr_best_effort", Number(m.lqr_best_effort)},
                        {"lqr_max_effort_damping", Number(m.lqr_max_effort_damping)},
                        {"vibration_lqr_damping", Number(m.vibration_lqr_damping)},
                        {"controllability", m.controllability},
                        {"observability", m.observability}};
    if (report.with_gains) {
      j["scheduled_damping"] = Number(m.scheduled_damping);
      j["scheduled_frequency_hz"] = Number(m.scheduled_frequency_hz);
      j["scheduled_shape_share"] = Number(m.scheduled_shape_share);
    }
    modes.push_back(j);
  }
  const nlohmann::json out = {{"modes", modes},
                              {"sensor_sets", report.sensor_set_names},
                              {"with_schedule", report.with_gains},
                              {"lqr_solves", report.lqr_solves},
                              {"lqr_failures", report.lqr_failures},
                              {"notes", report.notes}};
  return out.dump(2) + "\n";
}

}  // namespace cdpm

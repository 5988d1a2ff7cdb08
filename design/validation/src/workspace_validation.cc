#include "cdpm/design/workspace_validation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <thread>
#include <utility>

#include "cdpm/design/actuator_model.h"
#include "cdpm/design/closed_loop.h"
#include "cdpm/design/closed_loop_criteria.h"
#include "cdpm/design/fe_model.h"
#include "cdpm/design/gains.h"
#include "cdpm/design/inverse_kinematics.h"
#include "cdpm/design/nominal_point.h"
#include "cdpm/design/number_format.h"
#include "cdpm/design/parallel_for.h"
#include "cdpm/runtime/input_error.h"
#include "validation_check.h"

namespace cdpm {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// docs/model.md §10: the interpolated nominal lengths match a fresh sag IK within 0.1 mm anywhere
// in the region (the error is EE tracking error).
constexpr double kWorkspaceLengthLimit = 1e-4;
// At the nodes the runtime reproduces the stored L₀ bit for bit; the fresh IK agrees to its
// solver tolerance (as nominal.lengths_at_samples of a time schedule).
constexpr double kNodeLengthLimit = 1e-6;
// The recorded figures at the nodes are reproduced to this (closed_loop_scan.cc's tolerance).
constexpr double kReproductionTolerance = 1e-4;
// The moving-average window that separates vibration from the quasi-static tracking error [s]:
// longer than the EE modes' periods (docs/model.md §7).
constexpr double kVibrationWindow = 1.0;
// Between the nodes the EE damping may fall this much below the design's target (the targets of
// docs/model.md §10 as the issue states them: ζ ≥ 0.7 at every node, ≥ 0.6 everywhere in the
// region); at the nodes the target itself holds.
constexpr double kBetweenNodesDampingMargin = 0.1;

enum class PointKind { kNode, kCellCentre, kFaceCentre, kRandom };
const char* PointKindName(PointKind kind) {
  switch (kind) {
    case PointKind::kNode: return "node";
    case PointKind::kCellCentre: return "cell centre";
    case PointKind::kFaceCentre: return "face centre";
    case PointKind::kRandom: return "random point";
  }
  return "?";
}

struct EvalPoint {
  Eigen::Vector3d p;
  PointKind kind;
  int node = -1;  // kNode: its index
};

std::string At(const Eigen::Vector3d& p) {
  return "(" + FormatSignificant(p.x(), 4) + ", " + FormatSignificant(p.y(), 4) + ", " + FormatSignificant(p.z(), 4) +
         ") m";
}

// Uniform in [0, 1) from the 32-bit Mersenne twister (the same on every standard library).
double Uniform(std::mt19937& rng) { return (static_cast<double>(rng()) + 0.5) / 4294967296.0; }

double Mid(const std::vector<double>& axis, int i) { return 0.5 * (axis[i] + axis[i + 1]); }

std::vector<EvalPoint> EvaluationPoints(const WorkspaceSchedule& schedule, int random_points, std::uint32_t seed,
                                        int* skipped_nodes) {
  const auto& x = schedule.axis(0);
  const auto& y = schedule.axis(1);
  const auto& z = schedule.axis(2);
  const int nx = schedule.axis_size(0), ny = schedule.axis_size(1), nz = schedule.axis_size(2);
  std::vector<EvalPoint> points;
  *skipped_nodes = 0;
  for (int n = 0; n < schedule.num_nodes(); ++n) {
    if (!schedule.data().nodes[n].feasible) {
      ++*skipped_nodes;
      continue;
    }
    points.push_back({schedule.data().nodes[n].ee_position, PointKind::kNode, n});
  }
  for (int k = 0; k + 1 < nz; ++k)
    for (int j = 0; j + 1 < ny; ++j)
      for (int i = 0; i + 1 < nx; ++i) points.push_back({{Mid(x, i), Mid(y, j), Mid(z, k)}, PointKind::kCellCentre});
  // Faces normal to x, y, z: on every grid plane, centred in the cells of the two other axes.
  for (int k = 0; k + 1 < nz; ++k)
    for (int j = 0; j + 1 < ny; ++j)
      for (int i = 0; i < nx; ++i) points.push_back({{x[i], Mid(y, j), Mid(z, k)}, PointKind::kFaceCentre});
  for (int k = 0; k + 1 < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i + 1 < nx; ++i) points.push_back({{Mid(x, i), y[j], Mid(z, k)}, PointKind::kFaceCentre});
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j + 1 < ny; ++j)
      for (int i = 0; i + 1 < nx; ++i) points.push_back({{Mid(x, i), Mid(y, j), z[k]}, PointKind::kFaceCentre});
  std::mt19937 rng(seed);
  const Eigen::Vector3d lo = schedule.box_min(), hi = schedule.box_max();
  for (int r = 0; r < random_points; ++r) {
    Eigen::Vector3d p;
    for (int d = 0; d < 3; ++d) p[d] = lo[d] + Uniform(rng) * (hi[d] - lo[d]);
    points.push_back({p, PointKind::kRandom});
  }
  return points;
}

struct PointFigures {
  ClosedLoopFigures figures;
  double length_error = 0.0;  // max |L_interp − L_IK| [m]
  bool skipped = false;       // no feasible corner around it
  bool infeasible_cell = false;
  std::string error;          // the IK failed here
};

struct WorstFigure {
  double value;
  int index = -1;
};

// The residual vibration of a run, per axis [mm]: the RMS over t >= from of the EE error
// e = x_EE − p(t) minus its centred moving average over `window` seconds (the quasi-static
// tracking error, which on a coarse grid is the interpolation error of L₀ and no vibration).
Eigen::Vector3d VibrationRmsMm(const SimulationSeries& series, double from, double window) {
  const std::size_t count = series.time.size();
  if (count < 2) return Eigen::Vector3d::Constant(std::nan(""));
  Eigen::Matrix3Xd e = series.ee_position - series.ee_desired;
  // Prefix sums for the moving average.
  Eigen::Matrix3Xd prefix = Eigen::Matrix3Xd::Zero(3, static_cast<Eigen::Index>(count) + 1);
  for (std::size_t k = 0; k < count; ++k) prefix.col(k + 1) = prefix.col(k) + e.col(k);
  const double dt = (series.time.back() - series.time.front()) / static_cast<double>(count - 1);
  const long half = std::max(1L, std::lround(0.5 * window / dt));
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int used = 0;
  for (std::size_t k = 0; k < count; ++k) {
    if (series.time[k] < from) continue;
    const long lo = std::max(0L, static_cast<long>(k) - half), hi = std::min(static_cast<long>(count) - 1, static_cast<long>(k) + half);
    const Eigen::Vector3d mean = (prefix.col(hi + 1) - prefix.col(lo)) / static_cast<double>(hi - lo + 1);
    sum += (e.col(k) - mean).cwiseAbs2();
    ++used;
  }
  if (used == 0) return Eigen::Vector3d::Constant(std::nan(""));
  return 1e3 * (sum / used).cwiseSqrt();
}

// Every sampled p(t), 1 ms apart, inside the box.
bool InsideBox(const WorkspaceSchedule& schedule, const Trajectory& trajectory) {
  const Eigen::Vector3d lo = schedule.box_min(), hi = schedule.box_max();
  const double slack = 1e-9 * std::max(1.0, (hi - lo).maxCoeff());
  const long samples = std::max(1L, static_cast<long>(std::ceil(trajectory.duration() / 1e-3)));
  for (long j = 0; j <= samples; ++j) {
    const Eigen::Vector3d p = trajectory.Evaluate(trajectory.duration() * j / samples).position;
    if ((p.array() < lo.array() - slack).any() || (p.array() > hi.array() + slack).any()) return false;
  }
  return true;
}

// The largest |L_nom(p) − L_IK(p)| over the cell centres of the nominal grid (where its
// interpolant is least accurate): the sag IK alone, no closed loop. Cells that touch an infeasible
// nominal node are skipped (the gain grid's L₀ serves there). Returns the error and the point.
std::pair<double, Eigen::Vector3d> NominalGridLengthError(const WorkspaceSchedule& schedule, IkMethod ik,
                                                          int threads, int* evaluated) {
  const auto& x = schedule.nominal_axis(0);
  const auto& y = schedule.nominal_axis(1);
  const auto& z = schedule.nominal_axis(2);
  const int cx = static_cast<int>(x.size()) - 1, cy = static_cast<int>(y.size()) - 1,
            cz = static_cast<int>(z.size()) - 1;
  const FeModel model(schedule.data().robot);
  std::vector<double> errors(static_cast<std::size_t>(cx) * cy * cz, -1.0);
  detail::ParallelFor(cx * cy * cz, threads, [&](int index) {
    if ((schedule.nominal_cell_flags()[static_cast<std::size_t>(index)] & WorkspaceSchedule::kCellCornersFeasible) == 0) {
      return;
    }
    const int i = index % cx, j = (index / cx) % cy, k = index / (cx * cy);
    const Eigen::Vector3d p(Mid(x, i), Mid(y, j), Mid(z, k));
    WorkspaceEvaluation evaluation(schedule);
    EvaluateWorkspace(schedule, p, Eigen::Vector3d::Zero(), &evaluation, kWorkspaceLengths);
    try {
      const Equilibrium eq = SolveInverseKinematics(model, p, Eigen::Vector3d::Zero(), ik);
      errors[static_cast<std::size_t>(index)] = (evaluation.lengths - eq.L).cwiseAbs().maxCoeff();
    } catch (const InputError&) {
      errors[static_cast<std::size_t>(index)] = kInf;
    }
  });
  double worst = 0.0;
  Eigen::Vector3d at = Eigen::Vector3d::Zero();
  *evaluated = 0;
  for (std::size_t index = 0; index < errors.size(); ++index) {
    if (errors[index] < 0) continue;
    ++*evaluated;
    if (errors[index] > worst) {
      const int c = static_cast<int>(index);
      worst = errors[index];
      at = Eigen::Vector3d(Mid(x, c % cx), Mid(y, (c / cx) % cy), Mid(z, c / (cx * cy)));
    }
  }
  return {worst, at};
}

void CheckPoints(const WorkspaceSchedule& schedule, const WorkspaceValidationOptions& options, int threads,
                 WorkspaceValidationReport* report) {
  const WorkspaceScheduleData& data = schedule.data();
  int skipped_nodes = 0;
  const std::vector<EvalPoint> points = EvaluationPoints(schedule, options.random_points, options.seed, &skipped_nodes);
  report->points = static_cast<int>(points.size());
  IkMethod ik = IkMethod::kSag;
  double participation_min = 0.2, damping_target = 0.0, decay_min = 0.0;
  std::string damping_source = "not recorded: 0", decay_source = "not recorded: 0";
  if (data.design) {
    if (!IkMethodFromName(data.design->ik, &ik)) throw InputError("workspace_schedule.design.ik: unknown method");
    participation_min = data.design->participation_min;
    damping_target = data.design->damping_target;
    decay_min = data.design->decay_min;
    damping_source = "design.damping_target";
    decay_source = "design.decay_min";
  } else {
    report->notes.push_back("no design record: sag IK, participation 0.2, targets 0 assumed");
  }
  const FeModel model(data.robot);
  const StructuralDamping damping{data.provenance.structural_alpha, data.provenance.structural_beta};
  const ActuatorModel actuator{data.actuator, data.winch_lag};
  std::vector<PointFigures> results(points.size());
  detail::ParallelFor(static_cast<int>(points.size()), threads, [&](int index) {
    const EvalPoint& point = points[index];
    PointFigures& r = results[index];
    WorkspaceEvaluation evaluation(schedule);
    EvaluateWorkspace(schedule, point.p, Eigen::Vector3d::Zero(), &evaluation);
    if ((evaluation.status & kWorkspaceNoFeasibleCorner) != 0) {
      r.skipped = true;
      return;
    }
    r.infeasible_cell = evaluation.infeasible_cell();
    try {
      const NominalPoint nominal = ComputeNominalPoint(model, point.p, Eigen::Vector3d::Zero(), ik, damping,
                                                       std::string(PointKindName(point.kind)) + " " + At(point.p));
      r.length_error = (evaluation.lengths - nominal.equilibrium.L).cwiseAbs().maxCoeff();
      r.figures = AnalyzeClosedLoop(nominal.linear, actuator, Gains{evaluation.K_T, evaluation.K_L}, participation_min);
    } catch (const std::exception& e) {
      r.error = e.what();
    }
  });

  // The worst figures over the evaluated points.
  double abscissa = -kInf, zeta = kInf, sigma = kInf, length_error = 0.0, node_length_error = 0.0;
  double zeta_diff = 0.0, abscissa_diff = 0.0, zeta_nodes = kInf;
  int i_zeta_nodes = -1;
  int i_abscissa = -1, i_zeta = -1, i_sigma = -1, i_length = -1, i_node_length = -1, i_zeta_diff = -1, i_abs_diff = -1;
  int failures = 0, skipped = 0, infeasible_cells = 0;
  std::string first_error;
  int counts[4] = {0, 0, 0, 0};
  for (std::size_t k = 0; k < points.size(); ++k) {
    const PointFigures& r = results[k];
    const int index = static_cast<int>(k);
    if (r.skipped) {
      ++skipped;
      continue;
    }
    ++counts[static_cast<int>(points[k].kind)];
    infeasible_cells += r.infeasible_cell;
    if (!r.error.empty()) {
      if (failures++ == 0) first_error = r.error;
      continue;
    }
    const ClosedLoopFigures& f = r.figures;
    if (f.spectral_abscissa > abscissa) abscissa = f.spectral_abscissa, i_abscissa = index;
    if (f.min_ee_damping < zeta) zeta = f.min_ee_damping, i_zeta = index;
    if (f.min_ee_decay < sigma) sigma = f.min_ee_decay, i_sigma = index;
    if (r.length_error > length_error) length_error = r.length_error, i_length = index;
    if (points[k].kind != PointKind::kNode) continue;
    if (f.min_ee_damping < zeta_nodes) zeta_nodes = f.min_ee_damping, i_zeta_nodes = index;
    const WorkspaceNode& node = data.nodes[points[k].node];
    if (r.length_error > node_length_error) node_length_error = r.length_error, i_node_length = index;
    const double dz = std::abs(f.min_ee_damping - node.min_ee_damping);
    if (dz > zeta_diff) zeta_diff = dz, i_zeta_diff = index;
    const double da = std::abs(f.spectral_abscissa - node.spectral_abscissa) / std::max(1.0, std::abs(node.spectral_abscissa));
    if (da > abscissa_diff) abscissa_diff = da, i_abs_diff = index;
  }
  if (failures > 0) abscissa = kInf, zeta = zeta_nodes = sigma = -kInf, length_error = kInf;
  auto where = [&](int index) {
    if (failures > 0) return std::to_string(failures) + " point(s) failed, first: " + first_error;
    if (index < 0) return std::string("-");
    return std::string("worst at the ") + PointKindName(points[index].kind) + " " + At(points[index].p);
  };
  const std::string over = std::to_string(report->points - skipped) + " points (" + std::to_string(counts[0]) +
                           " nodes, " + std::to_string(counts[1]) + " cell centres, " + std::to_string(counts[2]) +
                           " face centres, " + std::to_string(counts[3]) + " random, seed " +
                           std::to_string(options.seed) + ")";
  report->notes.push_back("closed loop over " + over);
  if (skipped_nodes > 0) {
    report->notes.push_back(std::to_string(skipped_nodes) + " infeasible node(s) not evaluated");
  }
  if (skipped > 0) report->notes.push_back(std::to_string(skipped) + " point(s) without a feasible corner skipped");
  if (infeasible_cells > 0) {
    report->notes.push_back(std::to_string(infeasible_cells) + " point(s) in cells that touch an infeasible node");
  }
  std::string length_where = where(i_length);
  if (schedule.has_nominal_grid() && failures == 0) {
    int evaluated = 0;
    const auto [error, at] = NominalGridLengthError(schedule, ik, threads, &evaluated);
    report->notes.push_back("L0 also at the " + std::to_string(evaluated) + " cell centres of the nominal grid");
    if (error > length_error) {
      length_error = error;
      length_where = "worst at the nominal grid's cell centre " + At(at);
    }
  }
  using R = CheckRelation;
  auto& checks = report->checks;
  checks.push_back(detail::MakeCheck("workspace.lengths_at_nodes", node_length_error, R::kLessEqual, kNodeLengthLimit, "m",
                                     std::string("fresh ") + IkMethodName(ik) + " IK vs recorded L0, " + where(i_node_length)));
  checks.push_back(detail::MakeCheck("workspace.lengths_interpolated", length_error, R::kLessEqual, kWorkspaceLengthLimit, "m",
                                     "runtime's L_nom(p) vs fresh IK, " + length_where));
  const ClosedLoopTargets limits{damping_target, decay_min};
  ValidationCheck stable = detail::MakeCheck("workspace.spectral_abscissa", abscissa, R::kLess, 0.0, "1/s",
                                             "strict stability, " + where(i_abscissa));
  stable.passed = MeetsStability(abscissa);
  ValidationCheck zeta_nodes_check =
      detail::MakeCheck("workspace.min_ee_damping_at_nodes", zeta_nodes, R::kGreaterEqual, damping_target, "",
                        "limit: " + damping_source + "; " + where(i_zeta_nodes));
  zeta_nodes_check.passed = MeetsDamping(zeta_nodes, limits);
  const double between_target = std::max(0.0, damping_target - kBetweenNodesDampingMargin);
  ValidationCheck zeta_check =
      detail::MakeCheck("workspace.min_ee_damping", zeta, R::kGreaterEqual, between_target, "",
                        "limit: " + damping_source + " - " + FormatShortest(kBetweenNodesDampingMargin) +
                            " between the nodes; " + where(i_zeta));
  zeta_check.passed = MeetsDamping(zeta, ClosedLoopTargets{between_target, decay_min});
  ValidationCheck sigma_check = detail::MakeCheck("workspace.min_ee_decay", sigma, decay_min > 0 ? R::kGreaterEqual : R::kGreater,
                                                  decay_min, "1/s", "limit: " + decay_source + "; " + where(i_sigma));
  sigma_check.passed = MeetsDecay(sigma, limits);
  checks.push_back(std::move(stable));
  checks.push_back(std::move(zeta_nodes_check));
  checks.push_back(std::move(zeta_check));
  checks.push_back(std::move(sigma_check));
  checks.push_back(detail::MakeCheck("workspace.recorded_damping_reproduced", failures > 0 ? kInf : zeta_diff, R::kLessEqual,
                                     kReproductionTolerance, "", "max |zeta fresh - recorded| at the nodes, " + where(i_zeta_diff)));
  checks.push_back(detail::MakeCheck("workspace.recorded_abscissa_reproduced", failures > 0 ? kInf : abscissa_diff,
                                     R::kLessEqual, kReproductionTolerance, "",
                                     "max |a fresh - recorded| / max(1, |a|) at the nodes, " + where(i_abs_diff)));
}

void CheckSimulations(const WorkspaceSchedule& schedule, const WorkspaceValidationOptions& options, int threads,
                      WorkspaceValidationReport* report) {
  const WorkspaceScheduleData& data = schedule.data();
  std::vector<WorkspaceSimulationRun>& runs = report->runs;
  const Trajectory circle = PaperCircle();
  if (InsideBox(schedule, circle)) {
    runs.push_back({"paper-circle", circle, {}, {}});
  } else {
    report->notes.push_back("simulation: the paper circle leaves the region; not simulated");
  }
  runs.push_back({"diagonal-line", WorkspaceDiagonalLine(schedule, options.speed), {}, {}});
  runs.push_back({"random-spline", WorkspaceRandomSpline(schedule, options.spline_waypoints, options.speed, options.seed), {}, {}});
  IkMethod ik = IkMethod::kSag;
  if (data.design) IkMethodFromName(data.design->ik, &ik);
  const FeModel model(data.robot);
  // "Without control": the same machine, nominal lengths L_nom(p(t), p̈(t)) of the schedule, with
  // every gain zero (ΔL ≡ 0 from rest). The interpolation error of L₀ (docs/model.md §10) is then
  // common to both runs, and the difference is the controller's.
  WorkspaceScheduleData zero_data = data;
  for (WorkspaceNode& node : zero_data.nodes) {
    if (!node.feasible) continue;
    node.K_T.setZero();
    if (node.K_L.size()) node.K_L.setZero();
  }
  const WorkspaceSchedule zero_gains = WorkspaceSchedule::FromData(std::move(zero_data));
  const int count = static_cast<int>(runs.size());
  detail::ParallelFor(2 * count, threads, [&](int job) {
    WorkspaceSimulationRun& run = runs[job / 2];
    SimulationOptions so;
    so.ik = ik;
    so.record_series = true;
    so.twin_threads = 1;
    SimulationController controller;
    controller.kind = ControllerKind::kSchedule;
    controller.workspace = job % 2 == 0 ? &schedule : &zero_gains;
    (job % 2 == 0 ? run.scheduled : run.uncontrolled) = Simulate(model, run.trajectory, controller, so);
  });
  const char* axes[] = {"x", "y", "z"};
  auto& checks = report->checks;
  for (const WorkspaceSimulationRun& run : runs) {
    const std::string prefix = "simulation." + run.name + ".";
    const SimulationResult& a = run.scheduled;
    const SimulationResult& b = run.uncontrolled;
    const double duration = run.trajectory.duration();
    checks.push_back(detail::MakeCheck(prefix + "completed", a.time_reached, CheckRelation::kGreaterEqual,
                                       a.summary.duration_s - 1e-9, "s",
                                       a.status == SimulationStatus::kCompleted ? "with the schedule" : a.message));
    checks.push_back(detail::MakeCheck(prefix + "slack_events", a.summary.slack_events, CheckRelation::kEqual, 0, "",
                                       "min tension " + FormatSignificant(a.summary.min_tension_n, 4) + " N"));
    const double from = options.residual_from_fraction * duration;
    const Eigen::Vector3d with = VibrationRmsMm(a.series, from, kVibrationWindow),
                          without = VibrationRmsMm(b.series, from, kVibrationWindow);
    for (int i = 0; i < 3; ++i) {
      checks.push_back(detail::MakeCheck(prefix + "residual_vibration_rms_" + axes[i], with[i], CheckRelation::kLess,
                                         without[i], "mm",
                                         "RMS of the EE error minus its 1 s moving average from t = " +
                                             FormatSignificant(from, 4) + " s; limit: the same run with zero gains"));
    }
    std::string note = "simulation " + run.name + " (" + FormatSignificant(duration, 4) + " s): max |e| x, y, z";
    for (int i = 0; i < 3; ++i) {
      note += std::string(i ? "," : "") + " " + FormatSignificant(a.summary.ee_error_max_mm[i], 4) + " (zero gains " +
              FormatSignificant(b.summary.ee_error_max_mm[i], 4) + ")";
    }
    report->notes.push_back(note + " mm");
  }
}

}  // namespace

void WorkspaceValidationOptions::Validate() const {
  auto fail = [](const std::string& field, double value, const std::string& rule) {
    throw InputError("workspace_validation." + field + " = " + FormatSignificant(value, 6) + ": " + rule);
  };
  if (random_points < 0) fail("random_points", random_points, "must be >= 0");
  if (spline_waypoints < 2) fail("spline_waypoints", spline_waypoints, "must be >= 2");
  if (!(speed > 0 && std::isfinite(speed))) fail("speed", speed, "must be > 0 [m/s]");
  if (!(residual_from_fraction >= 0 && residual_from_fraction < 1)) {
    fail("residual_from_fraction", residual_from_fraction, "must be in [0, 1)");
  }
  if (threads < 0) fail("threads", threads, "must be >= 0");
}

bool WorkspaceValidationReport::passed() const {
  return !checks.empty() &&
         std::all_of(checks.begin(), checks.end(), [](const ValidationCheck& c) { return c.passed; });
}

Trajectory WorkspaceDiagonalLine(const WorkspaceSchedule& schedule, double speed) {
  const Eigen::Vector3d lo = schedule.box_min(), hi = schedule.box_max(), span = hi - lo;
  const Eigen::Vector3d start = lo + 0.1 * span, end = hi - 0.1 * span;
  const double duration = std::max(4.0, std::ceil(10.0 * (end - start).norm() / speed) / 10.0);  // whole 0.1 s
  return Trajectory::Line(start, end, duration, "diagonal-line");
}

Trajectory WorkspaceRandomSpline(const WorkspaceSchedule& schedule, int waypoints, double speed, std::uint32_t seed) {
  const Eigen::Vector3d lo = schedule.box_min(), hi = schedule.box_max(), span = hi - lo;
  const Eigen::Vector3d centre = 0.5 * (lo + hi);
  std::mt19937 rng(seed + 1);  // not the random points' stream
  std::vector<Eigen::Vector3d> raw(static_cast<std::size_t>(waypoints));
  for (Eigen::Vector3d& p : raw) {
    for (int d = 0; d < 3; ++d) p[d] = lo[d] + span[d] * (0.2 + 0.6 * Uniform(rng));
  }
  double scale = 1.0;
  for (int attempt = 0;; ++attempt, scale *= 0.8) {
    std::vector<Eigen::Vector3d> points;
    std::vector<double> times{0.0};
    for (const Eigen::Vector3d& p : raw) points.push_back(centre + scale * (p - centre));
    for (std::size_t k = 1; k < points.size(); ++k) {
      times.push_back(times.back() + std::max(1.0, std::ceil(10.0 * (points[k] - points[k - 1]).norm() / speed) / 10.0));
    }
    Trajectory spline = Trajectory::Waypoints(times, points, SplineEnd::kClamped, "random-spline");
    if (InsideBox(schedule, spline) || attempt == 8) return spline;
  }
}

WorkspaceValidationReport ValidateWorkspaceSchedule(const WorkspaceSchedule& schedule,
                                                    const WorkspaceValidationOptions& options) {
  options.Validate();
  const auto start = std::chrono::steady_clock::now();
  const int threads = options.threads > 0 ? options.threads
                                          : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  WorkspaceValidationReport report;
  auto phase = start;
  auto lap = [&phase] {
    const auto now = std::chrono::steady_clock::now();
    const double seconds = std::chrono::duration<double>(now - phase).count();
    phase = now;
    return seconds;
  };
  CheckPoints(schedule, options, threads, &report);
  report.scan_time_s = lap();
  if (options.simulate) CheckSimulations(schedule, options, threads, &report);
  report.simulation_time_s = lap();
  report.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

}  // namespace cdpm

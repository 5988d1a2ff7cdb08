#include "cdpm/design/workspace_validation.h"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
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
#include "cdpm/design/scheduled_gains.h"
#include "cdpm/design/synthesis_bytes.h"
#include "cdpm/runtime/input_error.h"
#include "validation_check.h"
#include "workspace_validation_parts.h"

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
// Evaluation points per job of a distributed run: ≈ 40 ms of work (an IK, a linearisation and a
// 106-state eigen-decomposition each, paper case), so that handing a job out costs little. The
// nominal grid's cells, an IK alone each, go 64 to a job.
constexpr int kPointsPerJob = 4;
constexpr int kNominalCellsPerJob = 64;
// Between the nodes the EE damping may fall kWorkspaceBetweenNodesDampingMargin below the
// design's target (closed_loop_criteria.h); at the nodes the target itself holds.
constexpr double kBetweenNodesDampingMargin = kWorkspaceBetweenNodesDampingMargin;

// The commanded acceleration at which the anchor reference's interpolation (anchor_tensions_ref +
// anchor_tensions_acc·a) is compared with the sag IK under that acceleration: 1 m/s² along
// (1, 1, 1)/√3, 2.5× the paper circle's centripetal 0.39 m/s².
const Eigen::Vector3d kAnchorProbeAcceleration = Eigen::Vector3d::Constant(1.0 / std::sqrt(3.0));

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

// Items 0 .. count − 1 as jobs of `group` consecutive items on `distribution`: put(i, &out)
// on whichever process runs item i's job, then get(i, &in) for every item on every process.
template <typename Put, typename Get>
void RunGrouped(JobDistribution* distribution, int count, int group, const Put& put, const Get& get) {
  const int jobs = (count + group - 1) / group;
  std::vector<ByteBuffer> results;
  distribution->RunJobs(
      jobs,
      [&](int job) {
        ByteWriter out;
        for (int i = job * group; i < std::min(count, (job + 1) * group); ++i) put(i, &out);
        return std::move(out.buffer());
      },
      nullptr, &results);
  for (int job = 0; job < jobs; ++job) {
    ByteReader in(results[static_cast<std::size_t>(job)]);
    for (int i = job * group; i < std::min(count, (job + 1) * group); ++i) get(i, &in);
    if (!in.at_end()) throw std::logic_error("byte stream: a job's results longer than their contents");
  }
}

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
    for (int d = 0; d < 3; ++d) p[d] = lo[d] + detail::UniformDraw(rng) * (hi[d] - lo[d]);
    points.push_back({p, PointKind::kRandom});
  }
  return points;
}

struct PointFigures {
  ClosedLoopFigures figures;
  double length_error = 0.0;  // max |L_interp − L_IK| [m]
  double tension_error = 0.0;  // max |T_ref interpolated − T_IK| [N] (T₀'s own error, a = 0)
  double tension_scale = 0.0;  // max T_IK there [N]
  // Anchor-tension schedules: the anchor reference's own error, |T_A,ref(p, a) − T_A fresh IK|, at
  // a = 0 and at kAnchorProbeAcceleration (where anchor_tensions_acc·a enters) [N], and the largest
  // anchor tension there [N].
  double anchor_error = 0.0, anchor_scale = 0.0, anchor_acc_error = 0.0, anchor_acc_scale = 0.0;
  bool skipped = false;       // no feasible corner around it
  bool infeasible_cell = false;
  std::string error;          // the IK failed here
};

struct WorstFigure {
  double value;
  int index = -1;
};

// The largest |L_nom(p) − L_IK(p)| over the cell centres of the nominal grid (where its
// interpolant is least accurate): the sag IK alone, no closed loop. Cells that touch an infeasible
// nominal node are skipped (the gain grid's L₀ serves there). Returns the error and the point.
std::pair<double, Eigen::Vector3d> NominalGridLengthError(const WorkspaceSchedule& schedule, IkMethod ik,
                                                          JobDistribution* distribution, int* evaluated) {
  const auto& x = schedule.nominal_axis(0);
  const auto& y = schedule.nominal_axis(1);
  const auto& z = schedule.nominal_axis(2);
  const int cx = static_cast<int>(x.size()) - 1, cy = static_cast<int>(y.size()) - 1,
            cz = static_cast<int>(z.size()) - 1;
  const FeModel model(schedule.data().robot);
  std::vector<double> errors(static_cast<std::size_t>(cx) * cy * cz, -1.0);
  const auto cell_error = [&](int index) {
    if ((schedule.nominal_cell_flags()[static_cast<std::size_t>(index)] & WorkspaceSchedule::kCellCornersFeasible) == 0) {
      return -1.0;
    }
    const int i = index % cx, j = (index / cx) % cy, k = index / (cx * cy);
    const Eigen::Vector3d p(Mid(x, i), Mid(y, j), Mid(z, k));
    WorkspaceEvaluation evaluation(schedule);
    EvaluateWorkspace(schedule, p, Eigen::Vector3d::Zero(), &evaluation, kWorkspaceLengths);
    try {
      const Equilibrium eq = SolveInverseKinematics(model, p, Eigen::Vector3d::Zero(), ik);
      return (evaluation.lengths - eq.L).cwiseAbs().maxCoeff();
    } catch (const InputError&) {
      return kInf;
    }
  };
  RunGrouped(
      distribution, cx * cy * cz, kNominalCellsPerJob, [&](int index, ByteWriter* out) { out->Put(cell_error(index)); },
      [&](int index, ByteReader* in) { errors[static_cast<std::size_t>(index)] = in->Get<double>(); });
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

void CheckPoints(const WorkspaceSchedule& schedule, const WorkspaceValidationOptions& options,
                 JobDistribution* distribution, WorkspaceValidationReport* report) {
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
  const std::string rank =
      distribution->processes() > 1 ? "rank " + std::to_string(distribution->process()) + ", " : "";
  const auto evaluate = [&](int index) {
    const EvalPoint& point = points[static_cast<std::size_t>(index)];
    PointFigures r;
    WorkspaceEvaluation evaluation(schedule);
    EvaluateWorkspace(schedule, point.p, Eigen::Vector3d::Zero(), &evaluation);
    if ((evaluation.status & kWorkspaceNoFeasibleCorner) != 0) {
      r.skipped = true;
      return r;
    }
    r.infeasible_cell = evaluation.infeasible_cell();
    try {
      const NominalPoint nominal = ComputeNominalPoint(model, point.p, Eigen::Vector3d::Zero(), ik, damping,
                                                       std::string(PointKindName(point.kind)) + " " + At(point.p));
      r.length_error = (evaluation.lengths - nominal.equilibrium.L).cwiseAbs().maxCoeff();
      r.tension_error = (evaluation.tensions_ref - nominal.equilibrium.tension_ee_end).cwiseAbs().maxCoeff();
      r.tension_scale = nominal.equilibrium.tension_ee_end.cwiseAbs().maxCoeff();
      r.figures = AnalyzeClosedLoop(nominal.linear, actuator, GainsOf(evaluation), participation_min);
      if (data.sensors.anchor_tension) {
        const Eigen::VectorXd& fresh = nominal.equilibrium.tension_anchor_end;
        r.anchor_error = (evaluation.anchor_tensions_ref - fresh).cwiseAbs().maxCoeff();
        r.anchor_scale = fresh.cwiseAbs().maxCoeff();
        EvaluateWorkspace(schedule, point.p, kAnchorProbeAcceleration, &evaluation, kWorkspaceTensions);
        const Equilibrium accelerated =
            SolveInverseKinematics(model, point.p, kAnchorProbeAcceleration, ik, &nominal.equilibrium);
        r.anchor_acc_error = (evaluation.anchor_tensions_ref - accelerated.tension_anchor_end).cwiseAbs().maxCoeff();
        r.anchor_acc_scale = accelerated.tension_anchor_end.cwiseAbs().maxCoeff();
      }
    } catch (const std::exception& e) {
      r.error = rank + e.what();
    }
    return r;
  };
  RunGrouped(
      distribution, static_cast<int>(points.size()), kPointsPerJob,
      [&](int index, ByteWriter* out) {
        const PointFigures r = evaluate(index);
        out->Put<std::int32_t>(r.skipped ? 1 : 0);
        out->Put<std::int32_t>(r.infeasible_cell ? 1 : 0);
        out->PutString(r.error);
        out->Put(r.length_error);
        out->Put(r.tension_error);
        out->Put(r.tension_scale);
        for (double v : {r.anchor_error, r.anchor_scale, r.anchor_acc_error, r.anchor_acc_scale}) out->Put(v);
        PutClosedLoopFigures(r.figures, out);
      },
      [&](int index, ByteReader* in) {
        PointFigures& r = results[static_cast<std::size_t>(index)];
        r.skipped = in->Get<std::int32_t>() != 0;
        r.infeasible_cell = in->Get<std::int32_t>() != 0;
        r.error = in->GetString();
        r.length_error = in->Get<double>();
        r.tension_error = in->Get<double>();
        r.tension_scale = in->Get<double>();
        for (double* v : {&r.anchor_error, &r.anchor_scale, &r.anchor_acc_error, &r.anchor_acc_scale}) {
          *v = in->Get<double>();
        }
        r.figures = GetClosedLoopFigures(in);
      });

  // The worst figures over the evaluated points.
  double abscissa = -kInf, zeta = kInf, sigma = kInf, length_error = 0.0, node_length_error = 0.0, tension_error = 0.0;
  int i_tension = -1, i_anchor = -1, i_anchor_acc = -1;
  double anchor_error = 0.0, anchor_acc_error = 0.0;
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
    if (r.tension_error > tension_error) tension_error = r.tension_error, i_tension = index;
    if (r.anchor_error > anchor_error) anchor_error = r.anchor_error, i_anchor = index;
    if (r.anchor_acc_error > anchor_acc_error) anchor_acc_error = r.anchor_acc_error, i_anchor_acc = index;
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
  // Reported, not checked (docs/validate-command.md): the runtime feeds T_ref back through K_T (and
  // T_A,ref through K_A), so these errors move the winches quasi-statically; no target bounds them.
  const auto error_note = [&](const std::string& what, double error, double scale, int index) {
    return what + FormatSignificant(error, 3) + " N (" + FormatSignificant(100.0 * error / std::max(scale, 1e-300), 3) +
           " % of the largest tension there), " + where(index);
  };
  if (failures == 0 && i_tension >= 0) {
    report->notes.push_back(error_note("T0 interpolation error (a = 0): max |T_ref(p) - T fresh IK| ", tension_error,
                                       results[static_cast<std::size_t>(i_tension)].tension_scale, i_tension));
  }
  if (failures == 0 && data.sensors.anchor_tension && i_anchor >= 0 && i_anchor_acc >= 0) {
    report->notes.push_back(error_note("anchor reference interpolation error (a = 0): max |T_A,ref(p) - T_A fresh IK| ",
                                       anchor_error, results[static_cast<std::size_t>(i_anchor)].anchor_scale,
                                       i_anchor));
    report->notes.push_back(error_note("anchor reference interpolation error (a = (1, 1, 1)/sqrt(3) m/s^2): max "
                                       "|T_A,ref(p) + T_A,acc(p) a - T_A fresh IK at a| ",
                                       anchor_acc_error, results[static_cast<std::size_t>(i_anchor_acc)].anchor_acc_scale,
                                       i_anchor_acc));
  }
  std::string length_where = where(i_length);
  if (schedule.has_nominal_grid() && failures == 0) {
    int evaluated = 0;
    const auto [error, at] = NominalGridLengthError(schedule, ik, distribution, &evaluated);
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
  if (!(circle_ramp_time >= 0 && circle_ramp_time <= 3600)) {
    fail("circle_ramp_time", circle_ramp_time, "must be in [0, 3600] s");
  }
}

bool WorkspaceValidationReport::passed() const {
  return !checks.empty() &&
         std::all_of(checks.begin(), checks.end(), [](const ValidationCheck& c) { return c.passed; });
}

WorkspaceValidationReport ValidateWorkspaceSchedule(const WorkspaceSchedule& schedule,
                                                    const WorkspaceValidationOptions& options,
                                                    JobDistribution* distribution) {
  options.Validate();
  const auto start = std::chrono::steady_clock::now();
  const int threads = options.threads > 0 ? options.threads
                                          : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  ThreadedJobDistribution threaded(threads);
  if (distribution == nullptr) distribution = &threaded;
  WorkspaceValidationReport report;
  auto phase = start;
  auto lap = [&phase] {
    const auto now = std::chrono::steady_clock::now();
    const double seconds = std::chrono::duration<double>(now - phase).count();
    phase = now;
    return seconds;
  };
  CheckPoints(schedule, options, distribution, &report);
  report.scan_time_s = lap();
  if (options.simulate) detail::CheckWorkspaceSimulations(schedule, options, distribution, &report);
  report.simulation_time_s = lap();
  report.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

}  // namespace cdpm

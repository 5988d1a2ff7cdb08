#include "closed_loop_scan.h"

#include <algorithm>
#include <cmath>

#include "cdpm/design/closed_loop_criteria.h"
#include "cdpm/design/inverse_kinematics.h"
#include "cdpm/design/nominal_model.h"
#include "cdpm/design/number_format.h"
#include "cdpm/design/parallel_for.h"
#include "cdpm/design/scheduled_gains.h"
#include "cdpm/design/static_equilibrium.h"
#include "cdpm/design/trajectory_target.h"
#include "cdpm/runtime/input_error.h"
#include "cdpm/runtime/schedule_interpolator.h"
#include "validation_check.h"

namespace cdpm::detail {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Recorded figures must be reproduced at the samples to this (ζ is dimensionless; the spectral
// abscissa relative to max(1, |a|)): the same IK and the same analysis, so only the solvers'
// tolerances separate them.
constexpr double kReproductionTolerance = 1e-4;
// The runtime's interpolated nominal lengths must stay this close to the recomputed IK between
// samples [m]: a length error moves the EE by about as much.
constexpr double kLengthInterpolationLimit = 1e-3;

// The variant's equilibrium under the schedule's lengths, from the neighbour's when there is one.
// SolveEquilibrium's own fallback, the cold start with the EE below the anchors' centroid, can
// fail where a very slack cable's chain does not converge there (redundant-eight, whose anchors
// surround the EE; the sag IK of a ±20 % EE mass fails there for the same reason). It is then
// started from the schedule's own robot's IK configuration at the desired point, near the
// solution (only a start: the lengths solved for are the schedule's, the robot the variant's).
NominalPoint VariantAtLengths(const NominalModel& model, const RobotDescription& design_robot,
                              const Eigen::VectorXd& lengths, const NominalTarget& target,
                              const StructuralDamping& damping, IkMethod ik, const NominalPoint* warm) {
  try {
    return model.AtLengths(lengths, target, damping, warm);
  } catch (const InputError&) {
    if (model.is_platform() || design_robot.platform) throw;
    const FeModel design_model(design_robot);
    if (design_model.num_dofs() != model.point_mass().num_dofs()) throw;
    NominalPoint start;
    start.equilibrium = SolveInverseKinematics(design_model, target.position, target.acceleration, ik);
    return model.AtLengths(lengths, target, damping, &start);
  }
}

}  // namespace

EvaluationPoints SamplesAndBetween(const GainSchedule& schedule, int between) {
  const ScheduleData& data = schedule.data();
  EvaluationPoints points;
  const int K = schedule.num_samples();
  for (int k = 0; k < K; ++k) {
    const double s0 = data.samples[k].s;
    const double s1 = k + 1 < K ? data.samples[k + 1].s : (data.periodic ? data.s_max + data.samples[0].s - data.s_min : s0);
    points.s.push_back(s0);
    points.at_sample.push_back(true);
    for (double s : PointsBetween(s0, s1, between)) {  // the design's points (closed_loop_criteria.h)
      points.s.push_back(s);
      points.at_sample.push_back(false);
    }
  }
  return points;
}

std::vector<PointResult> ScanVariant(const GainSchedule& schedule, const ScheduleContext& context,
                                     const Variant& variant, const std::vector<double>& points,
                                     int threads) {
  const NominalModel model(variant.robot);  // a point mass's FE model or a platform's
  std::vector<PointResult> results(points.size());
  auto work = [&](std::size_t begin, std::size_t end) {
    ScheduleWorkspace workspace(schedule);
    ScheduleEvaluation evaluation(schedule);
    NominalPoint previous;
    bool have_previous = false;
    for (std::size_t k = begin; k < end; ++k) {
      PointResult& r = results[k];
      const NominalTarget target = TrajectoryTarget(context.trajectory, points[k], variant.robot);
      Evaluate(schedule, points[k], &workspace, &evaluation);
      try {
        const StructuralDamping damping{context.structural_alpha, context.structural_beta};
        const NominalPoint* warm = have_previous ? &previous : nullptr;
        // recompute_ik: the design's nominal point (IK, tension limits, linearisation, assumed
        // damping); else the equilibrium under the schedule's lengths.
        NominalPoint nominal =
            variant.recompute_ik
                ? model.Compute(target, context.ik, damping, "recomputed nominal configuration", warm)
                : VariantAtLengths(model, schedule.data().robot, evaluation.lengths, target, damping,
                                   context.ik, warm);
        const Equilibrium& eq = nominal.equilibrium;
        const LinearModel& linear = nominal.linear;
        have_previous = true;
        r.length_error = (evaluation.lengths - eq.L).cwiseAbs().maxCoeff();
        r.figures = AnalyzeClosedLoop(linear, variant.actuator, GainsOf(evaluation),
                                      context.targets.participation_min);
        previous = std::move(nominal);
        if (r.figures.num_ee_modes == 0) {  // ζ = 1, σ = inf would pass every target emptily
          r.error = "no EE mode: no closed-loop mode has an EE participation >= participation_min " +
                    FormatSignificant(context.targets.participation_min, 4);
        }
      } catch (const std::exception& e) {
        r.error = e.what();
        have_previous = false;
      }
    }
  };
  const std::size_t n = points.size();
  const int chunks = std::max(1, std::min<int>(threads, static_cast<int>(n)));
  ParallelFor(chunks, chunks, [&](int t) { work(n * t / chunks, n * (t + 1) / chunks); });
  return results;
}

Worst WorstOf(const std::vector<PointResult>& results, const std::vector<double>& points) {
  Worst w;
  for (std::size_t k = 0; k < results.size(); ++k) {
    const PointResult& r = results[k];
    if (!r.error.empty()) {
      if (w.failures++ == 0) w.first_error = AtS(points[k]) + ": " + r.error;
      continue;
    }
    const ClosedLoopFigures& f = r.figures;
    if (f.spectral_abscissa > w.abscissa) w.abscissa = f.spectral_abscissa, w.s_abscissa = points[k];
    if (f.min_ee_damping < w.damping) w.damping = f.min_ee_damping, w.s_damping = points[k];
    if (f.min_ee_decay < w.decay) w.decay = f.min_ee_decay, w.s_decay = points[k];
    if (r.length_error > w.length_error) w.length_error = r.length_error, w.s_length = points[k];
  }
  if (w.failures > 0) {  // a point without figures fails every figure check
    w.abscissa = kInf;
    w.damping = w.decay = -kInf;
  }
  return w;
}

std::string Where(const Worst& w, double s) {
  return w.failures > 0 ? std::to_string(w.failures) + " point(s) failed, first " + w.first_error
                        : AtS(s);
}

void CheckNominalClosedLoop(const GainSchedule& schedule, const EvaluationPoints& points,
                            int between, int threads, ValidationReport* report) {
  const ScheduleData& data = schedule.data();
  const ScheduleContext& context = report->context;
  const Variant nominal{"nominal", data.robot, ActuatorModel{data.actuator, data.winch_lag}, true};
  const std::vector<double>& s = points.s;
  const std::vector<PointResult> scan = ScanVariant(schedule, context, nominal, s, threads);
  const Worst w = WorstOf(scan, s);
  for (std::size_t k = 0; k < s.size(); ++k) {
    const PointResult& r = scan[k];
    const bool ok = r.error.empty();
    report->scan.s.push_back(s[k]);
    report->scan.at_sample.push_back(points.at_sample[k]);
    report->scan.min_ee_damping.push_back(ok ? r.figures.min_ee_damping : NAN);
    report->scan.min_ee_decay.push_back(ok ? r.figures.min_ee_decay : NAN);
    report->scan.spectral_abscissa.push_back(ok ? r.figures.spectral_abscissa : NAN);
    report->scan.length_error.push_back(ok ? r.length_error : NAN);
  }
  // Reproduction of the recorded nominal lengths and figures at the samples.
  double sample_length_error = 0, damping_diff = 0, abscissa_diff = 0, s_len = 0, s_damp = 0, s_abs = 0;
  int sample_index = 0;
  for (std::size_t k = 0; k < s.size(); ++k) {
    if (!points.at_sample[k]) continue;
    const ScheduleSample& sample = data.samples[sample_index++];
    const PointResult& r = scan[k];
    if (!r.error.empty()) {
      sample_length_error = damping_diff = abscissa_diff = kInf;
      continue;
    }
    if (r.length_error > sample_length_error) sample_length_error = r.length_error, s_len = sample.s;
    const double dz = std::abs(r.figures.min_ee_damping - sample.min_ee_damping);
    if (dz > damping_diff) damping_diff = dz, s_damp = sample.s;
    const double da = std::abs(r.figures.spectral_abscissa - sample.spectral_abscissa) /
                      std::max(1.0, std::abs(sample.spectral_abscissa));
    if (da > abscissa_diff) abscissa_diff = da, s_abs = sample.s;
  }
  const std::string over = std::to_string(s.size()) + " points (" + std::to_string(schedule.num_samples()) +
                           " samples + " + std::to_string(between) + " between neighbours)";
  const ScheduleTargets& targets = context.targets;
  using R = CheckRelation;
  auto& checks = report->checks;
  checks.push_back(MakeCheck("nominal.lengths_at_samples", sample_length_error, R::kLessEqual, 1e-6, "m",
                             std::string("recomputed ") + IkMethodName(context.ik) + " IK vs recorded, worst " + AtS(s_len)));
  checks.push_back(MakeCheck("nominal.lengths_interpolated", w.length_error, R::kLessEqual, kLengthInterpolationLimit, "m",
                             "runtime's L(s) vs recomputed IK over " + over + ", worst " + Where(w, w.s_length)));
  // The criteria the design applied before writing the schedule (closed_loop_criteria.h), on the
  // worst figures: each is a threshold, so the worst passes exactly when every point does.
  const ClosedLoopTargets limits{targets.min_ee_damping, targets.min_ee_decay};
  ValidationCheck abscissa = MakeCheck("closed_loop.spectral_abscissa", w.abscissa, R::kLess, 0.0, "1/s",
                                       "strict stability over " + over + ", worst " + Where(w, w.s_abscissa));
  abscissa.passed = MeetsStability(w.abscissa);
  ValidationCheck damping = MakeCheck("closed_loop.min_ee_damping", w.damping, R::kGreaterEqual, targets.min_ee_damping, "",
                                      "limit: " + targets.damping_source + "; worst " + Where(w, w.s_damping));
  damping.passed = MeetsDamping(w.damping, limits);
  ValidationCheck decay = MakeCheck("closed_loop.min_ee_decay", w.decay,
                                    targets.min_ee_decay > 0 ? R::kGreaterEqual : R::kGreater, targets.min_ee_decay, "1/s",
                                    "limit: " + targets.decay_source + "; worst " + Where(w, w.s_decay));
  decay.passed = MeetsDecay(w.decay, limits);
  checks.push_back(std::move(abscissa));
  checks.push_back(std::move(damping));
  checks.push_back(std::move(decay));
  checks.push_back(MakeCheck("closed_loop.recorded_damping_reproduced", damping_diff, R::kLessEqual, kReproductionTolerance, "",
                             "max |zeta recomputed - recorded| at the samples, worst " + AtS(s_damp)));
  checks.push_back(MakeCheck("closed_loop.recorded_abscissa_reproduced", abscissa_diff, R::kLessEqual, kReproductionTolerance, "",
                             "max |a recomputed - recorded| / max(1, |a|) at the samples, worst " + AtS(s_abs)));
}

}  // namespace cdpm::detail

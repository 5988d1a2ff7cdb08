// The decentralised gain scan (decentralized_scan.h).
#include "decentralized_scan.h"

#include <algorithm>
#include <cmath>

namespace cdpm::detail {

ScanOutcome ScanDecentralized(const Setup& setup, Spectrum* spectrum, EnergyEvaluator* energy, double leak) {
  const SynthesisOptions& o = setup.options;
  const int N = setup.model.num_cables();
  const Eigen::VectorXd K_L = Eigen::VectorXd::Constant(
      N, setup.actuator.kind == ActuatorKind::kRate ? leak : 0.0);
  ScanOutcome best;
  int evaluations = 0;
  auto merit = [&](double g, bool* feasible) {
    ++evaluations;
    *feasible = false;
    if (!spectrum->Decompose(Decentralized(setup.layout, g), K_L)) {
      return -std::numeric_limits<double>::infinity();
    }
    double damping = 1.0, decay = 1e4;
    for (const detail::SpectrumMode& mode : spectrum->modes()) {
      if (mode.participation < o.participation_min) continue;
      damping = std::min(damping, mode.damping);
      decay = std::min(decay, mode.decay);
    }
    double violation = std::max(0.0, spectrum->spectral_abscissa() + o.stability_margin);
    if (o.goal == SynthesisGoal::kMaxDamping || o.goal == SynthesisGoal::kMinVibration) {
      violation += std::max(0.0, o.decay_min - decay);
    }
    if (o.goal != SynthesisGoal::kMaxDamping) {
      violation += std::max(0.0, o.damping_target - damping);
    }
    *feasible = violation == 0.0;
    double j = std::numeric_limits<double>::infinity();
    if (o.goal == SynthesisGoal::kMinVibration && *feasible &&
        !energy->Evaluate(Decentralized(setup.layout, g), K_L, &j, nullptr, nullptr)) {
      j = std::numeric_limits<double>::infinity();
    }
    switch (o.goal) {
      case SynthesisGoal::kMaxDamping: return *feasible ? damping : -1.0 - violation;
      case SynthesisGoal::kMaxDecay: return *feasible ? decay : -1e4 - violation;
      case SynthesisGoal::kMinEffort: return *feasible ? -std::abs(g) : -1e6 - violation;
      // −log J: finite for any stable point, below it only the infeasible ones.
      case SynthesisGoal::kMinVibration:
        return *feasible ? (j > 0.0 ? -std::log(j) : 1e6) : -1e6 - violation;
    }
    return 0.0;
  };
  // Log-spaced grid over both signs, |g| in [1e-3, 1] · gain_bound.
  constexpr int kGrid = 24;
  auto grid = [&](int sign, int i) {
    return sign * o.gain_bound * std::pow(10.0, -3.0 + 3.0 * i / (kGrid - 1));
  };
  int best_sign = -1, best_i = 0;
  for (int sign : {-1, 1}) {
    for (int i = 0; i < kGrid; ++i) {
      bool feasible = false;
      const double m = merit(grid(sign, i), &feasible);
      if (m > best.merit) {
        best = {grid(sign, i), m, feasible, 0};
        best_sign = sign;
        best_i = i;
      }
    }
  }
  // Refine in log|g| between the best point's neighbours.
  double lo = std::log(std::abs(grid(best_sign, std::max(best_i - 1, 0))));
  double hi = std::log(std::abs(grid(best_sign, std::min(best_i + 1, kGrid - 1))));
  auto at = [&](double log_g, bool* feasible) { return merit(best_sign * std::exp(log_g), feasible); };
  auto keep = [&](double log_g, double m, bool feasible) {
    if (m > best.merit) best = {best_sign * std::exp(log_g), m, feasible, 0};
  };
  if (o.goal == SynthesisGoal::kMinEffort && best.feasible) {
    // Bisection on the feasibility boundary: the smallest |g| that meets ζ_target.
    hi = std::log(std::abs(best.g));
    for (int it = 0; it < 40; ++it) {
      const double mid = 0.5 * (lo + hi);
      bool feasible = false;
      const double m = at(mid, &feasible);
      if (feasible) {
        keep(mid, m, feasible);
        hi = mid;
      } else {
        lo = mid;
      }
    }
  } else {
    const double r = 0.5 * (std::sqrt(5.0) - 1.0);
    double a = hi - r * (hi - lo), b = lo + r * (hi - lo);
    bool fa = false, fb = false;
    double ma = at(a, &fa), mb = at(b, &fb);
    for (int it = 0; it < 40; ++it) {
      if (ma >= mb) {
        keep(a, ma, fa);
        hi = b; b = a; mb = ma; fb = fa;
        a = hi - r * (hi - lo);
        ma = at(a, &fa);
      } else {
        keep(b, mb, fb);
        lo = a; a = b; ma = mb; fa = fb;
        b = lo + r * (hi - lo);
        mb = at(b, &fb);
      }
    }
    keep(a, ma, fa);
    keep(b, mb, fb);
  }
  best.evaluations = evaluations;
  return best;
}

}  // namespace cdpm::detail

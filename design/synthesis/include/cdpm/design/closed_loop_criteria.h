#pragma once
// What a schedule's closed loop must satisfy at every point it is checked at, and where those
// points lie between two samples (docs/model.md §7). One definition for the design, which checks
// a schedule before writing it, and for the validation, which checks it again from the file: a
// schedule the design accepts then passes the validation's closed-loop scan at the same points.
#include <string>
#include <vector>

#include "cdpm/design/closed_loop.h"

namespace cdpm {

// The evaluation points strictly between two neighbouring samples, unless stated otherwise (the
// validation's default, ValidationOptions::points_between_samples).
constexpr int kPointsBetweenSamples = 4;

// The `between` points strictly inside (s0, s1): s0 + (s1 − s0)·j/(between + 1), j = 1..between
// (none when s1 == s0). Demands between >= 0.
std::vector<double> PointsBetween(double s0, double s1, int between);

// The targets every point must meet: ζ >= min_ee_damping on the EE modes, and σ >= min_ee_decay
// (σ > 0 when min_ee_decay is 0: no EE mode may be undamped).
struct ClosedLoopTargets {
  double min_ee_damping = 0.0;  // [-]
  double min_ee_decay = 0.0;    // [1/s]
};

// A damping or decay target is met within this relative tolerance: the optimiser holds a target as
// an active constraint with its own tolerance (1e-8 on the normalised constraints), so a design
// that sits on its target reads 0.69999999... for 0.7. The same tolerance everywhere (design and
// validation; docs/synthesis.md). Stability never has one.
constexpr double kTargetRelativeTolerance = 1e-6;

// Between the nodes of a workspace schedule the EE damping may fall this much below the design's
// target (docs/model.md §10: ζ ≥ 0.7 at every node, ≥ 0.6 everywhere in the region); the design's
// between-node pass and the validation use it alike.
constexpr double kWorkspaceBetweenNodesDampingMargin = 0.1;

// The three criteria, each on one figure (so a worst figure over many points passes exactly when
// every point does).
bool MeetsStability(double spectral_abscissa);  // Re λ < 0 for every eigenvalue
bool MeetsDamping(double min_ee_damping, const ClosedLoopTargets& targets);
bool MeetsDecay(double min_ee_decay, const ClosedLoopTargets& targets);

// Empty when `figures` meet all three; else the first criterion missed, one line, e.g.
// "not strictly stable (spectral abscissa 0.00762 1/s)" or "min EE damping 0.6999998 < 0.7"
// (7 significant digits: a figure a hair below its target shows it).
std::string ClosedLoopShortfall(const ClosedLoopFigures& figures, const ClosedLoopTargets& targets);

}  // namespace cdpm

#pragma once
// Where the design samples the trajectory and in which order it solves them (docs/model.md §7):
// the sample times, the times checked between samples, the warm-start chains, and the
// neighbours and colours of the smoothing passes. All fixed by K and periodicity alone, never by
// the thread count.
#include <string>
#include <vector>

#include "cdpm/design/trajectory.h"

namespace cdpm::detail {

struct SamplePlan {
  int count = 0;                  // K samples
  bool periodic = false;          // the trajectory's; the last interval then wraps to sample 0
  double duration = 0.0;          // the trajectory's [s]
  std::vector<double> times;      // K values [s]: SampleTimes, and any inserted (sample_refinement.h)
  // The closed loop is checked between samples k and k+1 (wrapping when periodic) at
  // PointsBetween(times[k], times[k+1], kPointsBetweenSamples), the points the validation scans
  // (closed_loop_criteria.h); all intervals' points in order, interval_of telling whose each is.
  int num_intervals = 0;          // K − 1, or K when periodic
  std::vector<double> between_times;  // [s]
  std::vector<int> interval_of;       // interval k of between_times[i]

  int num_between() const { return static_cast<int>(between_times.size()); }
  // The samples next to k: both (wrapping) on a periodic trajectory, one at an open end.
  std::vector<int> Neighbours(int k) const;
  // The smoothing colour of sample k: no two neighbours share one (red-black; a periodic plan
  // with an odd K gives its last sample a third colour).
  int Colour(int k) const;
};

SamplePlan MakeSamplePlan(const Trajectory& trajectory, int count);
// The same on given sample times (strictly increasing, the first at 0; an open trajectory's
// last at its duration): the uniform times with samples inserted (sample_refinement.h).
SamplePlan MakeSamplePlan(const Trajectory& trajectory, std::vector<double> times);

// The warm-start chains: one anchor sample solved from the synthesis' own start, then two chains
// leaving it in opposite directions, each sample warm-started from the previous one of its chain.
struct ChainPlan {
  int anchor = 0;
  std::vector<std::vector<int>> chains;
};

ChainPlan MakeChainPlan(int count, bool periodic);

// A time for a message: 6 significant digits ("3.33333"), not the 17 of a round trip.
std::string TimeText(double t);
// "trajectory at t = 2.5 s (sample 10)", the label of an error at a sample.
std::string SampleLabel(int k, double s);
// "trajectory at t = 2.5 s (between samples 10 and 11)", for between_times[i].
std::string BetweenLabel(const SamplePlan& plan, int i);

}  // namespace cdpm::detail

#include "sample_plan.h"

#include <utility>

#include "cdpm/design/closed_loop_criteria.h"
#include "cdpm/design/number_format.h"
#include "cdpm/design/schedule_synthesis.h"
#include "cdpm/runtime/demand.h"

namespace cdpm {

std::vector<double> SampleTimes(const Trajectory& trajectory, int samples) {
  CDPM_DEMAND(samples >= 2);
  const double duration = trajectory.duration();
  std::vector<double> times(samples);
  const int intervals = trajectory.periodic() ? samples : samples - 1;
  for (int k = 0; k < samples; ++k) times[k] = duration * k / intervals;
  return times;
}

namespace detail {

SamplePlan MakeSamplePlan(const Trajectory& trajectory, int count) {
  return MakeSamplePlan(trajectory, SampleTimes(trajectory, count));
}

SamplePlan MakeSamplePlan(const Trajectory& trajectory, std::vector<double> times) {
  SamplePlan plan;
  const int count = static_cast<int>(times.size());
  plan.count = count;
  plan.periodic = trajectory.periodic();
  plan.duration = trajectory.duration();
  plan.times = std::move(times);
  plan.num_intervals = plan.periodic ? count : count - 1;
  for (int k = 0; k < plan.num_intervals; ++k) {
    const double next = k + 1 < count ? plan.times[k + 1] : plan.duration;
    for (double t : PointsBetween(plan.times[k], next, kPointsBetweenSamples)) {
      plan.between_times.push_back(t);
      plan.interval_of.push_back(k);
    }
  }
  return plan;
}

std::vector<int> SamplePlan::Neighbours(int k) const {
  if (periodic) return {(k + count - 1) % count, (k + 1) % count};
  std::vector<int> n;
  if (k > 0) n.push_back(k - 1);
  if (k + 1 < count) n.push_back(k + 1);
  return n;
}

int SamplePlan::Colour(int k) const { return periodic && count % 2 == 1 && k == count - 1 ? 2 : k % 2; }

ChainPlan MakeChainPlan(int count, bool periodic) {
  ChainPlan plan;
  std::vector<int> forward, backward;
  if (periodic) {  // around the loop from sample 0, meeting opposite it
    plan.anchor = 0;
    const int half = count / 2;
    for (int k = 1; k <= half; ++k) forward.push_back(k);
    for (int k = count - 1; k > half; --k) backward.push_back(k);
  } else {  // from the middle towards both ends
    plan.anchor = (count - 1) / 2;
    for (int k = plan.anchor + 1; k < count; ++k) forward.push_back(k);
    for (int k = plan.anchor - 1; k >= 0; --k) backward.push_back(k);
  }
  for (auto* chain : {&forward, &backward}) {
    if (!chain->empty()) plan.chains.push_back(std::move(*chain));
  }
  return plan;
}

std::string TimeText(double t) { return FormatSignificant(t, 6); }

std::string SampleLabel(int k, double s) {
  return "trajectory at t = " + TimeText(s) + " s (sample " + std::to_string(k) + ")";
}

std::string BetweenLabel(const SamplePlan& plan, int i) {
  const int k = plan.interval_of[i];
  return "trajectory at t = " + TimeText(plan.between_times[i]) + " s (between samples " +
         std::to_string(k) + " and " + std::to_string((k + 1) % plan.count) + ")";
}

}  // namespace detail
}  // namespace cdpm

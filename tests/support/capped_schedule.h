#pragma once
// The stored schedules designed with --reach-margin (long-span, fast-cabin; docs/synthesis.md,
// "Targets the winches can reach"): their Makefile lines' common options, and the checks of their
// design record's caps.
#include <gtest/gtest.h>

#include <string>

#include "cdpm/design/schedule_synthesis.h"
#include "cdpm/runtime/gain_schedule.h"

namespace cdpm::testing {

// `synthesize --samples K --goal max-damping --structure diagonal --reach-margin M` as the
// Makefile runs it (targets derived as the command derives them), dated like the stored file.
inline DesignOptions CappedDiagonalOptions(int samples, double reach_margin, const std::string& date) {
  DesignOptions options;
  options.samples = samples;
  options.threads = 2;
  options.derive_participation_min = options.derive_decay_min = true;  // as the command does
  options.synthesis.goal = SynthesisGoal::kMaxDamping;
  options.synthesis.structure = GainStructure::kDiagonal;
  options.reach_margin = reach_margin;
  options.date = date;
  return options;
}

// Both targets were capped: each recorded target is margin × the recorded reach, below the request.
inline void ExpectTargetsAreTheReachCaps(const ScheduleDesignRecord& record) {
  ASSERT_EQ(record.reach_caps.size(), 2u);
  for (const ScheduleTargetCap& cap : record.reach_caps) {
    const double target = cap.target == "decay_min" ? record.decay_min : record.damping_target;
    EXPECT_EQ(target, cap.margin * cap.reached) << cap.target;
    EXPECT_LT(target, cap.requested) << cap.target;
  }
}

}  // namespace cdpm::testing

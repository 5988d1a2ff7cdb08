// ScheduleDesign::resolves (synthesize --verbose): what each smoothing colour and repair round
// re-solved, checked against the design's own sample table.
#include <algorithm>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "cdpm/design/schedule_synthesis.h"

namespace cdpm {
namespace {

TEST(ResolveRecord, AgreesWithTheSampleTable) {
  DesignOptions options;
  options.samples = 8;
  options.synthesis.goal = SynthesisGoal::kMaxDamping;  // its smoothing re-solves (the default's
  options.synthesis.tie_tolerance = 0.0;                // do not on 8 samples)
  options.date = "2026-01-01T00:00:00Z";
  const ScheduleDesign design = DesignSchedule(PaperRobot(), PaperCircle(), options);
  ASSERT_FALSE(design.resolves.empty());
  std::set<int> replaced;
  int last_pass = -1;
  for (const ScheduleDesign::ResolveRound& r : design.resolves) {
    const bool smoothing = std::string(r.phase) == "smoothing";
    ASSERT_TRUE(smoothing || std::string(r.phase) == "repair") << r.phase;
    EXPECT_EQ(static_cast<int>(r.solves.size()), r.solved);
    if (smoothing) {
      EXPECT_GE(r.pass, last_pass);
      last_pass = r.pass;
      // Red-black on an even periodic plan: a colour's samples share its parity, and every task
      // (rough or better neighbour) was either solved or taken from an identical earlier one.
      for (int k : r.rough) EXPECT_EQ(k % 2, r.colour) << k;
      for (int k : r.better) EXPECT_EQ(k % 2, r.colour) << k;
      EXPECT_EQ(r.solved + r.reused, static_cast<int>(r.rough.size() + r.better.size()));
    }
    for (const ScheduleDesign::ResolveRound::Solve& s : r.solves) {
      EXPECT_FALSE(s.full_model) << r.phase << " sample " << s.sample;  // never continued
      EXPECT_GE(s.wall_s, 0.0);
      EXPECT_GT(s.evaluations, 0);
    }
    replaced.insert(r.accepted.begin(), r.accepted.end());
  }
  // The samples marked "smoothed" are exactly those some round replaced.
  for (int k = 0; k < static_cast<int>(design.samples.size()); ++k) {
    EXPECT_EQ(design.samples[k].smoothed, replaced.count(k) == 1) << k;
  }
}

}  // namespace
}  // namespace cdpm

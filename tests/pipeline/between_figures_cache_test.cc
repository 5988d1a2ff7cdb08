// The figures kept between Check calls (between_figures_cache.h, a private part of the design):
// found only for the same point and the same gains bit for bit, and a Check after one sample's
// gains changed gives, at every point between samples, the figures a design without any kept
// figures computes (the repair's Check: a few samples change, most points are met again).
#include <gtest/gtest.h>

#include <cmath>

#include "cdpm/design/closed_loop.h"
#include "design_phases.h"

namespace cdpm {
namespace {

Gains LeakGains(int N, double leak) {
  return Gains{Eigen::MatrixXd::Zero(N, N), Eigen::VectorXd::Constant(N, leak)};
}

TEST(BetweenFiguresCache, FindsOnlyTheSamePointAndTheSameBits) {
  detail::BetweenFiguresCache cache;
  cache.Reset(3);
  ClosedLoopFigures figures;
  figures.min_ee_damping = 0.25;
  const Gains gains = LeakGains(2, 1.0);
  EXPECT_FALSE(cache.Find(1, gains));
  cache.Add(1, gains, figures);
  ASSERT_TRUE(cache.Find(1, gains));
  EXPECT_EQ(cache.Find(1, gains)->min_ee_damping, 0.25);
  EXPECT_FALSE(cache.Find(0, gains));
  EXPECT_FALSE(cache.Find(1, LeakGains(2, std::nextafter(1.0, 2.0))));  // one ulp off
  Gains signed_zero = gains;
  signed_zero.K_T(0, 1) = -0.0;  // equal as numbers, not as bits
  EXPECT_FALSE(cache.Find(1, signed_zero));
  EXPECT_FALSE(cache.Find(5, gains));  // outside the plan: neither found nor kept
  cache.Add(5, gains, figures);
  for (int i = 0; i < 4; ++i) cache.Add(1, LeakGains(2, 2.0 + i), figures);  // the oldest goes
  EXPECT_FALSE(cache.Find(1, gains));
  EXPECT_TRUE(cache.Find(1, LeakGains(2, 2.0)));
  cache.Reset(3);
  EXPECT_FALSE(cache.Find(1, LeakGains(2, 2.0)));
}

// The paper case, 4 samples, zero tension gains and leaks per sample (closed loop known to exist
// for any leak, docs/model.md §5); then sample 2's leak changes, as a repair would.
struct Design {
  explicit Design(const Trajectory& circle) : state(PaperRobot(), circle, Options(), progress) {
    detail::ChooseStructuralDamping(&state);
    detail::ComputeNominals(&state);
  }
  static DesignOptions Options() {
    DesignOptions options;
    options.samples = 4;
    options.threads = 2;
    return options;
  }
  void CheckWith(const double (&leaks)[4]) {
    const int N = state.model.num_cables();
    state.results.assign(4, SynthesisResult());
    for (int k = 0; k < 4; ++k) {
      state.results[k].status = SynthesisStatus::kConverged;
      state.results[k].gains = LeakGains(N, leaks[k]);
      state.results[k].figures =
          AnalyzeClosedLoop(state.Linear(k), state.options.actuator, state.results[k].gains,
                            state.options.synthesis.participation_min);
    }
    detail::FillSchedule(&state);
    detail::Check(&state);
  }
  const DesignProgressCallback progress;
  detail::DesignState state;
};

void ExpectSameFigures(const ClosedLoopFigures& a, const ClosedLoopFigures& b) {
  EXPECT_EQ(a.min_ee_damping, b.min_ee_damping);
  EXPECT_EQ(a.min_ee_decay, b.min_ee_decay);
  EXPECT_EQ(a.spectral_abscissa, b.spectral_abscissa);
  EXPECT_EQ(a.num_ee_modes, b.num_ee_modes);
  ASSERT_EQ(a.modes.size(), b.modes.size());
  for (std::size_t m = 0; m < a.modes.size(); ++m) {
    EXPECT_EQ(a.modes[m].eigenvalue, b.modes[m].eigenvalue);
    EXPECT_EQ(a.modes[m].ee_participation, b.modes[m].ee_participation);
  }
}

TEST(BetweenFiguresCache, CheckAfterAChangedSampleMatchesAFreshDesign) {
  const Trajectory circle = PaperCircle();
  const double before[4] = {1.0, 2.0, 3.0, 4.0}, after[4] = {1.0, 2.0, 5.0, 4.0};
  Design kept(circle);
  kept.CheckWith(before);
  kept.CheckWith(after);  // most points: figures kept; near sample 2: recomputed
  Design fresh(circle);
  fresh.CheckWith(after);
  const auto& a = kept.state.design.midpoints;
  const auto& b = fresh.state.design.midpoints;
  ASSERT_EQ(a.size(), b.size());
  ASSERT_FALSE(a.empty());
  for (std::size_t i = 0; i < a.size(); ++i) {
    SCOPED_TRACE("point " + std::to_string(i));
    ExpectSameFigures(a[i].figures, b[i].figures);
  }
  // The changed leak moved the figures somewhere (the test is not of two equal schedules).
  Design unchanged(circle);
  unchanged.CheckWith(before);
  bool any_differs = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const ClosedLoopFigures& now = a[i].figures;
    const ClosedLoopFigures& then = unchanged.state.design.midpoints[i].figures;
    for (std::size_t m = 0; m < now.modes.size() && m < then.modes.size(); ++m) {
      any_differs = any_differs || now.modes[m].eigenvalue != then.modes[m].eigenvalue;
    }
  }
  EXPECT_TRUE(any_differs);
}

}  // namespace
}  // namespace cdpm

// SynthesisOptions::full_model_continuation: where the reduced model's solution fails, the
// synthesis continues on the full model (default) or, switched off, returns kFailed at the
// reduced model's cost (the schedule's smoothing re-solves, docs/synthesis.md).
#include <string>

#include <gtest/gtest.h>

#include "cdpm/design/gain_synthesis.h"
#include "synthesis/synthesis_test_models.h"

namespace cdpm {
namespace {

// The paper robot with 2 elements per cable (15 dofs): its reduced model drops modes above 40 Hz.
LinearModel Model() { return testing::PaperLinearModel({0.5, -0.3, 0.0}, 2, 1e-5); }

// Two optimiser iterations (6 on the reduced model) cannot converge: the continuation is due.
SynthesisOptions StoppedEarly(bool continuation) {
  SynthesisOptions options;
  options.max_iterations = 2;
  options.full_model_continuation = continuation;
  return options;
}

TEST(FullModelContinuation, OffReturnsTheReducedFailureWithoutTheFullModel) {
  const LinearModel model = Model();
  const SynthesisResult on = SynthesizeGains(model, ActuatorModel{}, StoppedEarly(true));
  // The path under test is taken: the default continues on the full model.
  ASSERT_NE(on.message.find("(reduced, then full model)"), std::string::npos) << on.message;
  EXPECT_TRUE(on.full_model_continued);
  EXPECT_FALSE(on.full_model_skipped);
  const SynthesisResult off = SynthesizeGains(model, ActuatorModel{}, StoppedEarly(false));
  EXPECT_EQ(off.status, SynthesisStatus::kFailed) << off.message;
  EXPECT_NE(off.message.find("not continued"), std::string::npos) << off.message;
  EXPECT_EQ(off.message.find("full model)"), std::string::npos) << off.message;
  EXPECT_TRUE(off.full_model_skipped);
  EXPECT_FALSE(off.full_model_continued);
  // Only the reduced model's decompositions: fewer than with the continuation's on top.
  EXPECT_LT(off.evaluations, on.evaluations);
  EXPECT_EQ(off.gains.K_T.rows(), model.num_cables());
}

TEST(FullModelContinuation, OffChangesNothingWhereTheReducedSolutionPasses) {
  const LinearModel model = Model();
  SynthesisOptions options;
  const SynthesisResult on = SynthesizeGains(model, ActuatorModel{}, options);
  ASSERT_EQ(on.status, SynthesisStatus::kConverged) << on.message;
  ASSERT_EQ(on.message.find("full model)"), std::string::npos) << on.message;
  options.full_model_continuation = false;
  const SynthesisResult off = SynthesizeGains(model, ActuatorModel{}, options);
  EXPECT_EQ(off.status, SynthesisStatus::kConverged);
  EXPECT_EQ(off.message, on.message);
  EXPECT_FALSE(off.full_model_continued || off.full_model_skipped || on.full_model_continued);
  EXPECT_EQ((off.gains.K_T - on.gains.K_T).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ((off.gains.K_L - on.gains.K_L).cwiseAbs().maxCoeff(), 0.0);
}

}  // namespace
}  // namespace cdpm

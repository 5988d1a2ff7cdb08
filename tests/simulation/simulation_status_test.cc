// SimulationStatusName and SimulationStatusFromName are inverses; summary.json keeps the names.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "cdpm/design/fe_model.h"
#include "cdpm/design/paper_controller.h"
#include "cdpm/design/simulation.h"
#include "cdpm/runtime/input_error.h"

namespace cdpm {
namespace {

TEST(SimulationStatus, NamesRoundTripAndAreDistinct) {
  std::set<std::string> names;
  for (const SimulationStatus status : {SimulationStatus::kCompleted, SimulationStatus::kNewtonFailure,
                                        SimulationStatus::kNonFinite, SimulationStatus::kDiverged}) {
    const std::string name = SimulationStatusName(status);
    EXPECT_EQ(SimulationStatusFromName(name), status) << name;
    names.insert(name);
  }
  EXPECT_EQ(names.size(), 4u);
  EXPECT_STREQ(SimulationStatusName(SimulationStatus::kNewtonFailure), "newton-failure");
}

TEST(SimulationStatus, UnknownNameIsAnInputErrorListingTheNames) {
  try {
    SimulationStatusFromName("done");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'done'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("non-finite"), std::string::npos) << e.what();
  }
}

TEST(SimulationStatus, SummaryJsonWritesTheName) {
  SimulationSummary summary;
  summary.status = SimulationStatus::kDiverged;
  summary.tension_min_n = summary.tension_max_n = Eigen::VectorXd::Zero(4);
  EXPECT_NE(SimulationSummaryToJson(summary).find("\"status\": \"diverged\""), std::string::npos);
}

// A length command that drives an unstressed length through zero (the seed's law with a large
// positive gain) leaves the model's domain: the run reports "diverged" naming the cable, and
// never reaches the cable element's invariant (it used to abort there).
TEST(SimulationStatus, LengthDrivenToZeroIsDivergedNotAnAbort) {
  const FeModel model(PaperRobot());
  const int n = model.num_cables();
  const GainSchedule schedule =
      ConstantGainSchedule(PaperRobot(), PaperCircle(), IkMethod::kMassless, ActuatorKind::kLength,
                           0.0, 1e-3 * Eigen::MatrixXd::Identity(n, n), Eigen::VectorXd::Zero(n), 4);
  SimulationOptions options;
  options.duration = 0.5;
  options.ik = IkMethod::kMassless;
  const SimulationResult r = Simulate(model, PaperCircle(), {ControllerKind::kPaper, &schedule}, options);
  EXPECT_EQ(r.status, SimulationStatus::kDiverged);
  EXPECT_NE(r.message.find("unstressed length"), std::string::npos) << r.message;
  EXPECT_LT(r.time_reached, options.duration);
}

}  // namespace
}  // namespace cdpm

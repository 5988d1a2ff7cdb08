// SimulationStatusName and SimulationStatusFromName are inverses; summary.json keeps the names.
#include <gtest/gtest.h>

#include <set>
#include <string>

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

}  // namespace
}  // namespace cdpm

// The names of the synthesis' and the IK's enums read back to the same enumerator
// (gain_synthesis.h, inverse_kinematics.h); any other name is refused and leaves *out untouched.
#include <gtest/gtest.h>

#include <string>

#include "cdpm/design/gain_synthesis.h"
#include "cdpm/design/inverse_kinematics.h"

namespace cdpm {
namespace {

template <typename Enum>
void ExpectRoundTrip(std::initializer_list<Enum> values, const char* (*name_of)(Enum),
                     bool (*from_name)(const std::string&, Enum*)) {
  for (const Enum value : values) {
    Enum back = value == *values.begin() ? *(values.begin() + 1) : *values.begin();
    EXPECT_TRUE(from_name(name_of(value), &back)) << name_of(value);
    EXPECT_EQ(back, value) << name_of(value);
  }
  for (const char* other : {"", "x", "Sag", "max_damping", "full "}) {
    Enum untouched = *values.begin();
    EXPECT_FALSE(from_name(other, &untouched)) << '"' << other << '"';
    EXPECT_EQ(untouched, *values.begin());
  }
}

TEST(EnumNames, ReadBackToTheSameEnumerator) {
  ExpectRoundTrip({SynthesisGoal::kMaxDamping, SynthesisGoal::kMaxDecay, SynthesisGoal::kMinEffort},
                  &SynthesisGoalName, &SynthesisGoalFromName);
  ExpectRoundTrip({SolverBackend::kIpopt, SolverBackend::kNlopt}, &SolverBackendName,
                  &SolverBackendFromName);
  ExpectRoundTrip({GainStructure::kFull, GainStructure::kDiagonal}, &GainStructureName,
                  &GainStructureFromName);
  ExpectRoundTrip({IkMethod::kMassless, IkMethod::kSag}, &IkMethodName, &IkMethodFromName);
}

TEST(EnumNames, AreTheDocumentedOnes) {
  SynthesisGoal goal = SynthesisGoal::kMaxDamping;
  ASSERT_TRUE(SynthesisGoalFromName("min-effort", &goal));
  EXPECT_EQ(goal, SynthesisGoal::kMinEffort);
  IkMethod ik = IkMethod::kSag;
  ASSERT_TRUE(IkMethodFromName("massless", &ik));
  EXPECT_EQ(ik, IkMethod::kMassless);
  GainStructure structure = GainStructure::kFull;
  ASSERT_TRUE(GainStructureFromName("diagonal", &structure));
  EXPECT_EQ(structure, GainStructure::kDiagonal);
  SolverBackend solver = SolverBackend::kNlopt;
  ASSERT_TRUE(SolverBackendFromName("ipopt", &solver));
  EXPECT_EQ(solver, SolverBackend::kIpopt);
}

}  // namespace
}  // namespace cdpm

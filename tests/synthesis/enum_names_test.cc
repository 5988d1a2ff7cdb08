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

// The enumerator `from_name` reads from `name`, starting from `start`.
template <typename Enum>
Enum Parsed(bool (*from_name)(const std::string&, Enum*), const std::string& name, Enum start) {
  EXPECT_TRUE(from_name(name, &start)) << name;
  return start;
}

TEST(EnumNames, AreTheDocumentedOnes) {
  EXPECT_EQ(Parsed(&SynthesisGoalFromName, "min-effort", SynthesisGoal::kMaxDamping),
            SynthesisGoal::kMinEffort);
  EXPECT_EQ(Parsed(&IkMethodFromName, "massless", IkMethod::kSag), IkMethod::kMassless);
  EXPECT_EQ(Parsed(&GainStructureFromName, "diagonal", GainStructure::kFull), GainStructure::kDiagonal);
  EXPECT_EQ(Parsed(&SolverBackendFromName, "ipopt", SolverBackend::kNlopt), SolverBackend::kIpopt);
}

}  // namespace
}  // namespace cdpm

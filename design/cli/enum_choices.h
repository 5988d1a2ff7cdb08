#pragma once
// The flags that choose an enumerator: one table per enum of its enumerators in the order the
// usage lists them, the names coming from the enum's *Name function and read back with its
// *FromName inverse, so that each name is spelled once (in the library that defines the enum).
#include <string>
#include <vector>

#include "arg_parser.h"
#include "cdpm/design/enum_names.h"
#include "cdpm/design/gain_synthesis.h"
#include "cdpm/design/inverse_kinematics.h"
#include "cdpm/runtime/demand.h"
#include "cdpm/runtime/gain_schedule.h"

namespace cdpm::cli {

template <typename Enum>
struct EnumChoices {
  std::vector<Enum> values;                      // in the usage's order
  const char* (*name_of)(Enum);                  // e.g. SynthesisGoalName
  bool (*from_name)(const std::string&, Enum*);  // its inverse, e.g. SynthesisGoalFromName

  std::vector<std::string> Names() const {
    std::vector<std::string> names;
    for (const Enum value : values) names.push_back(name_of(value));
    return names;
  }
  // "max-damping | max-decay | min-effort", for the usage.
  std::string List() const {
    std::string list;
    for (const std::string& name : Names()) list += (list.empty() ? "" : " | ") + name;
    return list;
  }
  // The enumerator given with --flag (or its default); InputError naming the choices otherwise.
  Enum Parse(const ArgParser& parser, const std::string& flag) const {
    Enum value{};
    const bool known = from_name(parser.Choice(flag, Names()), &value);
    CDPM_DEMAND(known);  // Choice accepted only the table's names
    return value;
  }
};

inline const EnumChoices<IkMethod> kIkChoices{
    {IkMethod::kSag, IkMethod::kMassless}, &IkMethodName, &IkMethodFromName};
inline const EnumChoices<ActuatorKind> kActuatorChoices{
    {ActuatorKind::kRate, ActuatorKind::kLength}, &ActuatorKindName, &ActuatorKindFromName};
inline const EnumChoices<SynthesisGoal> kGoalChoices{
    {SynthesisGoal::kMaxDamping, SynthesisGoal::kMaxDecay, SynthesisGoal::kMinEffort,
     SynthesisGoal::kMinVibration},
    &SynthesisGoalName, &SynthesisGoalFromName};
inline const EnumChoices<GainStructure> kStructureChoices{
    {GainStructure::kFull, GainStructure::kDiagonal}, &GainStructureName, &GainStructureFromName};
inline const EnumChoices<SolverBackend> kSolverChoices{
    {SolverBackend::kIpopt, SolverBackend::kNlopt}, &SolverBackendName, &SolverBackendFromName};
inline const EnumChoices<Interpolation> kInterpolationChoices{
    {Interpolation::kPchip, Interpolation::kSpline, Interpolation::kLinear}, &InterpolationName,
    &InterpolationFromName};

}  // namespace cdpm::cli

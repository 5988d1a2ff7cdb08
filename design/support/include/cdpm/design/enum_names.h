#pragma once
// Names of enumerators and their inverse, from one list of the enumerators and one function
// naming each (e.g. SynthesisGoalName): the name is spelled once, in that function.
#include <initializer_list>
#include <string>

namespace cdpm {

// The enumerator of `values` that `name_of` names `name`, into *out; false (and *out untouched)
// for any other name.
template <typename Enum>
bool EnumFromName(const std::string& name, std::initializer_list<Enum> values,
                  const char* (*name_of)(Enum), Enum* out) {
  for (const Enum value : values) {
    if (name == name_of(value)) {
      *out = value;
      return true;
    }
  }
  return false;
}

}  // namespace cdpm

#pragma once
// Unknown keys of an input object are errors, named with the closest known key:
//   schedule.samples[3]: unknown key "KT" (did you mean "K_T"?)
// A misspelt optional field would otherwise be ignored and its default used (docs/robot-format.md,
// docs/schedule-format.md).
#include <string>
#include <vector>

#include "json/json_field.h"

namespace cdpm::detail {

// Throws InputError("<path>: unknown key \"k\" (did you mean \"x\"?)") at the first key of the
// object `field` not in `known`; when no known key is close, the message lists them all
// ("(known keys: a, b)"). `field` must be an object (RequireObject).
void RejectKeysNotIn(const JsonField& field, const std::vector<std::string>& known);

}  // namespace cdpm::detail

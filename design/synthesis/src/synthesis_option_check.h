#pragma once
// The check behind SynthesisOptions::Validate(), shared with the scan's own arguments.

namespace cdpm::detail {

// Throws InputError "synthesis.<field> = <value>: <rule>" unless ok.
void RequireSynthesisOption(bool ok, const char* field, double value, const char* rule);

}  // namespace cdpm::detail

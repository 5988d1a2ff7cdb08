#pragma once
namespace cdpm {
// The tool's version ("0.1.0"), recorded in the provenance of everything it writes.
const char* ToolVersion();
}  // namespace cdpm

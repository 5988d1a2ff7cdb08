#include "cdpm/design/version.h"
namespace cdpm {
const char* ToolVersion() { return CDPM_VERSION; }
}  // namespace cdpm

#include "json/fault_injection.h"

#include <csignal>
#include <cstdlib>
#include <cstring>

namespace cdpm::detail {
namespace {

// The step to kill at, 0 for none.
long KillAt() {
  const char* text = std::getenv("CDPM_FAULT_KILL_AT");
  if (text == nullptr || *text == '\0') return 0;
  char* end = nullptr;
  const long k = std::strtol(text, &end, 10);
  return *end == '\0' && k > 0 ? k : 0;
}

}  // namespace

void WriteFaultPoint() {
  static const long kill_at = KillAt();
  static long steps = 0;
  if (kill_at == 0) return;
  if (++steps == kill_at) std::raise(SIGKILL);
}

}  // namespace cdpm::detail

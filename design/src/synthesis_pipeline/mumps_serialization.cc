#include "synthesis_pipeline/mumps_serialization.h"

#include <dlfcn.h>

#include <cstdio>
#include <cstdlib>
#include <mutex>

extern "C" {
struct DMUMPS_STRUC_C;  // opaque here: only forwarded

namespace {
using DmumpsFunction = void (*)(DMUMPS_STRUC_C*);

DmumpsFunction RealDmumps() {
  // The next definition in the lookup order: the MUMPS library's own.
  static const DmumpsFunction real = reinterpret_cast<DmumpsFunction>(dlsym(RTLD_NEXT, "dmumps_c"));
  return real;
}

std::mutex& DmumpsMutex() {
  static std::mutex mutex;
  return mutex;
}
}  // namespace

// Same signature as MUMPS's dmumps_c.h; the executable's definition takes precedence over the
// shared library's for every caller (Ipopt's MumpsSolverInterface).
void dmumps_c(DMUMPS_STRUC_C* data) {
  const DmumpsFunction real = RealDmumps();
  if (real == nullptr) {
    std::fprintf(stderr, "cdpm: dmumps_c not found in the loaded libraries\n");
    std::abort();
  }
  std::lock_guard<std::mutex> lock(DmumpsMutex());
  real(data);
}
}

namespace cdpm::detail {
bool SerializeMumpsCalls() { return RealDmumps() != nullptr; }
}  // namespace cdpm::detail

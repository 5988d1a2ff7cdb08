// libFuzzer target for the trajectory-file reader (make fuzz). Any input must either load or
// throw InputError with a one-line message; a loaded trajectory must evaluate to finite p, ṗ, p̈
// over and around [0, duration] and write a file that reads back to the same text.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "cdpm/design/trajectory.h"
#include "cdpm/runtime/input_error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const cdpm::Trajectory trajectory = cdpm::ParseTrajectoryJson(text);
    const double duration = trajectory.duration();
    if (!(std::isfinite(duration) && duration > 0)) std::abort();
    for (int i = -2; i <= 18; ++i) {
      const cdpm::TrajectoryPoint p = trajectory.Evaluate(duration * i / 16.0);
      if (!p.position.allFinite() || !p.velocity.allFinite() || !p.acceleration.allFinite()) {
        std::abort();  // a validated trajectory evaluated to a non-finite value
      }
    }
    const std::string written = trajectory.ToJson();
    if (cdpm::ParseTrajectoryJson(written).ToJson() != written) std::abort();
  } catch (const cdpm::InputError& e) {
    if (std::string(e.what()).find('\n') != std::string::npos) std::abort();  // one line
  }
  return 0;
}

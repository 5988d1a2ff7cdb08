// libFuzzer target for the schedule loader (make fuzz). Any input must either load or throw
// InputError with a one-line message; a loaded schedule must evaluate to finite values and write
// text that reads back to the same text.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "cdpm/runtime/gain_schedule.h"
#include "cdpm/runtime/input_error.h"
#include "cdpm/runtime/schedule_interpolator.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const cdpm::GainSchedule schedule = cdpm::ParseGainSchedule(text);
    cdpm::ScheduleWorkspace workspace(schedule);
    cdpm::ScheduleEvaluation out(schedule);
    const double span = schedule.s_max() - schedule.s_min();
    for (int i = -2; i <= 10; ++i) {
      cdpm::Evaluate(schedule, schedule.s_min() + span * i / 8.0, &workspace, &out);
      if (!out.K_T.allFinite() || !out.K_L.allFinite() || !out.lengths.allFinite() ||
          !out.tensions_ref.allFinite() || !out.ee_position.allFinite()) {
        std::abort();  // a validated schedule evaluated to a non-finite value
      }
    }
    const std::string written = cdpm::GainScheduleToJson(schedule);
    if (cdpm::GainScheduleToJson(cdpm::ParseGainSchedule(written)) != written) std::abort();
  } catch (const cdpm::InputError& e) {
    if (std::string(e.what()).find('\n') != std::string::npos) std::abort();  // one line
  }
  return 0;
}

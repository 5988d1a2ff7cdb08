// libFuzzer target for the robot-file reader (make fuzz). Any input must either load or throw
// InputError with a one-line message; a loaded robot must write a file that reads back to the
// same text and the same fingerprint.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "cdpm/runtime/input_error.h"
#include "cdpm/runtime/robot_description.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const cdpm::RobotDescription robot = cdpm::ParseRobotJson(text);
    const std::string written = cdpm::RobotToJson(robot);
    const cdpm::RobotDescription back = cdpm::ParseRobotJson(written);
    if (cdpm::RobotToJson(back) != written) std::abort();
    if (cdpm::RobotFingerprint(back) != cdpm::RobotFingerprint(robot)) std::abort();
  } catch (const cdpm::InputError& e) {
    if (std::string(e.what()).find('\n') != std::string::npos) std::abort();  // one line
  }
  return 0;
}

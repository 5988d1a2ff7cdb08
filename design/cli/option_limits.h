#pragma once
// The documented limits of the command-line options (README.md, "Limits"), and the checks of
// output paths done before any long computation. A value outside a limit is one line on stderr
// naming the flag, the value and the limit.
#include <functional>
#include <map>
#include <string>

#include "cdpm/design/disturbance.h"
#include "cdpm/runtime/robot_description.h"

namespace cdpm::cli {

struct OptionLimits {
  int max_samples = 2000;          // synthesize --samples, simulate --paper-samples
  int max_between = 100;           // validate --between
  int max_elements = kRobotLimits.max_elements_per_cable;  // --elements
  int max_threads = 256;           // --threads
  int max_iterations = 100000;     // synthesize --max-iterations
  int max_steps_per_period = 100;  // simulate --steps-per-period
  double max_duration = 3600.0;    // simulate, validate, report --duration [s]
  double max_winch_lag = 10.0;     // --winch-lag [s]
  double min_control_rate = 1.0;   // simulate --control-rate [Hz]
  double max_control_rate = 1e5;
  double max_position = kRobotLimits.anchor_coordinate.max;  // modes --at [m]
  double max_beta = kRobotLimits.rayleigh_beta.max;          // --beta [s]
  double max_rate_gain = 1e3;     // leak gains, decay rates [1/s]
  double max_paper_gain = 1.0;    // --paper-gain [m/N]
  double max_gain_bound = 1e6;    // synthesize --gain-bound
  double max_scheduling_value = 1e9;   // eval --s [s]
  double max_simulated_steps = 1e7;    // simulate: duration x control rate x steps per period
  double max_output_rows = 1e6;        // simulate: rows of timeseries.csv
  double max_memory_bytes = 4.0 * (1ull << 30);  // estimated working memory of a command
  int max_disturbances = kDisturbanceLimits.max_disturbances;  // simulate --disturbance, per run
};
inline constexpr OptionLimits kOptionLimits{};

// Throws InputError naming `flag` unless `directory` is an existing writable directory, or does
// not exist and its parent is one (it will be created).
void CheckOutputDirectory(const std::string& directory, const std::string& flag);
// Throws InputError naming `flag` unless `path` can be written as a file (detail::CheckOutputFile).
void CheckOutputFilePath(const std::string& path, const std::string& flag);

// Runs `validate` (an options struct's Validate()); an InputError naming an internal field
// ("actuator.winch_lag = -1: ...") is rethrown naming the flag ("--winch-lag -1: ...") from
// `flags` (field -> flag without the dashes). Messages of fields not in the map pass unchanged.
void ValidateNamingFlags(const std::string& command, const std::function<void()>& validate,
                         const std::map<std::string, std::string>& flags);

}  // namespace cdpm::cli

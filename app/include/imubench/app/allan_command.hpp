#pragma once
// `imubench allan INPUT.csv [--column gyr_x,...] [--out DIR] [--force]`: overlapping Allan
// deviation of the gyro and accelerometer axes of an IMU CSV (design.md "File formats"), with
// the IEEE Std 952 read-offs (eval/allan.hpp). Writes, atomically, into DIR (default: the
// input's folder / "allan"):
//   allan.csv   tau_s, then <column>_adev_<unit> per axis (deg/s, m/s^2, uT)
//   allan.json  per axis <column>_white_noise_<unit>_per_rthz, <column>_bias_instability_<unit>,
//               <column>_tau_at_min_s, <column>_random_walk_<unit>_per_rts (null if not on the curve)
//   allan.png   log-log curves, one panel per sensor

#include <iosfwd>
#include <string>
#include <vector>

namespace imubench::app {

extern const char* const kAllanUsage;

/// Runs `allan` (args[0] == "allan"). Returns the exit code; throws InputError for bad input
/// (usage, unreadable or malformed CSV, existing output folder) and std::runtime_error if
/// writing fails.
int allanCommand(const std::vector<std::string>& args, std::ostream& out);

}  // namespace imubench::app

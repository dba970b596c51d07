#pragma once
// The significant digits of the per-sample files of a run (truth.csv, est_*.csv).

#include <cstddef>
#include <vector>

namespace imubench::app {

/// [decision] Truth and estimates per sample carry 12 significant digits: 5e-13 relative, three
/// orders of magnitude inside the 1e-9 relative to which the figures recomputed from these files
/// are checked, at 40 % of the instructions of the shortest round-trip text (callgrind: 250
/// against 660 a number). The time, the column every file of a run is joined on, and imu.csv, the
/// input a replay reads back, stay in full.
inline constexpr int kSampleDigits = 12;

/// Digits for a per-sample file: column 0 (t) in full, every other column kSampleDigits.
inline std::vector<int> sampleDigits(std::size_t columns) {
  std::vector<int> digits(columns, kSampleDigits);
  digits.front() = 0;
  return digits;
}

}  // namespace imubench::app

#pragma once
// The log-log Allan deviation figure of `imubench allan`, drawn with plot.hpp.

#include <span>
#include <string>
#include <vector>

#include "imubench/eval/allan.hpp"

namespace imubench::eval {

/// The curves of one panel: every axis of one quantity in one unit (e.g. the gyro in deg/s).
struct AllanPanel {
  std::string y_label;                         ///< e.g. "Allan deviation (deg/s)"
  std::vector<std::string> names;              ///< legend entry of each curve, e.g. "gyr_x"
  std::vector<std::vector<AllanPoint>> curves; ///< adev already in the panel's unit
};

/// Allan deviation against tau (s), both axes logarithmic, one panel per quantity.
/// Returns false and sets *error on failure.
bool plotAllanDeviation(const std::string& path, const std::string& title, std::span<const AllanPanel> panels,
                        std::string* error = nullptr);

}  // namespace imubench::eval

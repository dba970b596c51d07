#pragma once
// Numbers as text for error messages, plot labels and reports: one helper instead of a
// snprintf buffer in every file.

#include <cstdio>
#include <string>

namespace imubench {

/// x through a printf conversion for one double, e.g. "%.6g" or "%.2f" (at most 63 characters).
inline std::string formatNumber(const char* printf_format, double x) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, printf_format, x);
  return buffer;
}

}  // namespace imubench

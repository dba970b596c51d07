#pragma once
// Number formatting shared by every writer (CSV, JSON, YAML): shortest text that reads back to
// the same double, so figures recomputed from the files equal the ones the run computed.

#include <string>

namespace imubench::app {

/// Appends the shortest decimal that round-trips to x ("nan", "inf", "-inf" for non-finite).
void appendDouble(std::string& out, double x);

/// The shortest round-trip text of x.
std::string formatDouble(double x);

/// Parses a whole string as a double (decimal or exponent form, optional leading '+');
/// false if any character is left over.
bool parseDouble(const std::string& text, double& x);

}  // namespace imubench::app

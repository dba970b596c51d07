#pragma once
// Number formatting shared by every writer (CSV, JSON, YAML): by default the shortest text that
// reads back to the same double, so figures recomputed from the files equal the ones the run
// computed; for the long per-sample CSV columns a fixed number of significant digits, which is
// several times cheaper to write and still far inside the precision the figures are checked to.

#include <cstddef>
#include <string>

namespace imubench::app {

/// Appends the shortest decimal that round-trips to x ("nan", "inf", "-inf" for non-finite).
void appendDouble(std::string& out, double x);

/// Bytes from `out` that writeExact() and writeSignificant() may touch (past the text they write,
/// too): a caller leaves this much room.
constexpr std::size_t kNumberRoom = 48;

/// Writes a text that reads back to x, as appendDouble's does, in fewer instructions where x has at
/// most 4 decimals (a sample time): fixed text then (100000 rather than 1e+05); else appendDouble's.
/// Returns the end of the text.
char* writeExact(char* out, double x);

/// Writes x rounded to `digits` significant digits (1-15), trailing zeros dropped, in %g's layout
/// (exponent form below 1e-4 and from 10^digits up): it reads back within half a unit of the last
/// digit (plus a rounding of the scaling, 1e-16 relative). Whole numbers below 1e15 are written
/// exactly, as integers; non-finite values, -0 and magnitudes outside 1e-280..1e280 as appendDouble
/// writes them. Returns the end of the text.
char* writeSignificant(char* out, double x, int digits);

/// The shortest round-trip text of x.
std::string formatDouble(double x);

/// Parses a whole string as a double (decimal or exponent form, optional leading '+');
/// false if any character is left over.
bool parseDouble(const std::string& text, double& x);

}  // namespace imubench::app

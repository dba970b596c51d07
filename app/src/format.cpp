#include "imubench/app/format.hpp"

#include <array>
#include <charconv>
#include <cmath>

namespace imubench::app {

void appendDouble(std::string& out, double x) {
  if (std::isnan(x)) {
    out += "nan";
    return;
  }
  std::array<char, 32> buf{};
  const auto result = std::to_chars(buf.data(), buf.data() + buf.size(), x);
  out.append(buf.data(), result.ptr);
}

std::string formatDouble(double x) {
  std::string s;
  appendDouble(s, x);
  return s;
}

bool parseDouble(const std::string& text, double& x) {
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  if (begin != end && *begin == '+') ++begin;
  if (begin == end) return false;
  const auto result = std::from_chars(begin, end, x);
  return result.ec == std::errc() && result.ptr == end;
}

}  // namespace imubench::app

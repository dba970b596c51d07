#include "imubench/app/format.hpp"

#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace imubench::app {
namespace {

constexpr int kMinPower = -300, kMaxPower = 300;

/// 10^k for |k| <= 300 at kPowersOfTen[k - kMinPower], each the correctly rounded double (parsed,
/// not multiplied up).
const auto kPowersOfTen = [] {
  std::array<double, kMaxPower - kMinPower + 1> p{};
  for (int i = kMinPower; i <= kMaxPower; ++i) {
    const std::string text = "1e" + std::to_string(i);
    std::from_chars(text.data(), text.data() + text.size(), p[static_cast<std::size_t>(i - kMinPower)]);
  }
  return p;
}();

double powerOfTen(int k) { return kPowersOfTen[static_cast<std::size_t>(k - kMinPower)]; }

}  // namespace

/// Most decimals tried by appendFewDecimals().
constexpr int kMostFewDecimals = 4;

/// x as fixed text with the fewest decimals d <= kMostFewDecimals whose integer m = x 10^d gives
/// back x as m / 10^d, if there is one (a sample time k / rate): that division and reading the text
/// both round the same exact quotient m 10^-d, so the text reads back as x. A tenth of the
/// instructions of std::to_chars' shortest form for every t column. False for -0 and non-finite x.
bool appendFewDecimals(std::string& out, double x) {
  if (!std::isfinite(x) || !(std::abs(x) < 1e15) || (x == 0.0 && std::signbit(x))) return false;
  for (int d = 0; d <= kMostFewDecimals; ++d) {
    const double m = x * powerOfTen(d);
    if (m != std::floor(m) || !(std::abs(m) < 9e15) || m / powerOfTen(d) != x) continue;
    std::array<char, 32> digits{};
    const auto magnitude = static_cast<std::uint64_t>(std::abs(m));
    char* end = std::to_chars(digits.data(), digits.data() + digits.size(), magnitude).ptr;
    auto n = static_cast<int>(end - digits.data());
    if (x < 0.0) out += '-';
    if (n <= d) {  // 0.00ddd
      out += "0.";
      out.append(static_cast<std::size_t>(d - n), '0');
      out.append(digits.data(), end);
    } else {
      out.append(digits.data(), digits.data() + (n - d));
      if (d > 0) {
        out += '.';
        out.append(digits.data() + (n - d), end);
      }
    }
    return true;
  }
  return false;
}

void appendDouble(std::string& out, double x) {
  if (std::isnan(x)) {
    out += "nan";
    return;
  }
  std::array<char, 32> buf{};
  const auto result = std::to_chars(buf.data(), buf.data() + buf.size(), x);
  out.append(buf.data(), result.ptr);
}

void appendExact(std::string& out, double x) {
  if (!appendFewDecimals(out, x)) appendDouble(out, x);
}

void appendSignificant(std::string& out, double x, int digits) {
  const double magnitude = std::abs(x);
  std::array<char, 48> buf;  // sign, 4 leading zeros, point, 15 digits (copied as 16 bytes), exponent
  if (magnitude < 1e15 && x == static_cast<double>(static_cast<std::int64_t>(x)) && (x != 0.0 || !std::signbit(x))) {
    const char* end = std::to_chars(buf.data(), buf.data() + buf.size(), static_cast<std::int64_t>(x)).ptr;
    out.append(buf.data(), static_cast<std::size_t>(end - buf.data()));
    return;  // flags, counts and other whole numbers, exactly (but -0 below)
  }
  if (!(magnitude >= 1e-280 && magnitude < 1e280) || digits < 1 || digits > 15) {
    appendDouble(out, x);
    return;
  }
  char* w = buf.data();
  if (x < 0.0) *w++ = '-';
  // the decimal exponent of the leading digit: x in [2^(e2-1), 2^e2) puts it at floor((e2-1) log10 2)
  // or one above (e2 from the exponent bits: x is normal here)
  const int e2 = static_cast<int>((std::bit_cast<std::uint64_t>(magnitude) >> 52) & 0x7ff) - 1022;
  int lead = (e2 - 1) * 78913 >> 18;  // floor((e2 - 1) log10 2) for |e2| < 2000, shifts round down
  if (magnitude >= powerOfTen(lead + 1)) ++lead;
  // magnitude ~= m 10^p with m an integer of `digits` digits (one more if the rounding carried);
  // m < 10^15 < 2^50, so adding a half before truncating rounds to nearest
  int p = lead - digits + 1;
  auto m = static_cast<std::uint64_t>(magnitude * powerOfTen(-p) + 0.5);
  while (m % 10 == 0) {
    m /= 10;
    ++p;
  }
  // the digits of m, right-aligned in `text`, two at a time
  static constexpr char kPairs[] =
      "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
      "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
      "8081828384858687888990919293949596979899";
  std::array<char, 32> text{};  // up to 15 digits ending at text_end, room after them for 16-byte copies
  char* const text_end = text.data() + 16;
  char* first = text_end;
  for (; m >= 100; m /= 100) {
    first -= 2;
    std::memcpy(first, kPairs + 2 * (m % 100), 2);
  }
  if (m >= 10) {
    first -= 2;
    std::memcpy(first, kPairs + 2 * m, 2);
  } else {
    *--first = static_cast<char>('0' + m);
  }
  const int n = static_cast<int>(text_end - first);
  lead = p + n - 1;
  // copies at most 15 digits, always as 16 bytes (one fixed-size move; both buffers have room)
  const auto copy = [&w](const char* from, const char* to) {
    std::memcpy(w, from, 16);
    w += to - from;
  };
  if (lead < -4 || lead >= digits) {
    *w++ = *first;
    if (n > 1) *w++ = '.';
    copy(first + 1, text_end);
    *w++ = 'e';
    *w++ = lead < 0 ? '-' : '+';
    const int e = std::abs(lead);
    if (e >= 100) *w++ = static_cast<char>('0' + e / 100);
    std::memcpy(w, kPairs + 2 * (e % 100), 2);
    w += 2;
  } else if (lead < 0) {
    *w++ = '0';
    *w++ = '.';
    for (int i = -1; i > lead; --i) *w++ = '0';
    copy(first, text_end);
  } else if (n > lead + 1) {
    copy(first, first + lead + 1);
    *w++ = '.';
    copy(first + lead + 1, text_end);
  } else {
    copy(first, text_end);
    for (int i = n; i <= lead; ++i) *w++ = '0';
  }
  out.append(buf.data(), static_cast<std::size_t>(w - buf.data()));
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

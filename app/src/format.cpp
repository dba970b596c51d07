#include "imubench/app/format.hpp"

#include <algorithm>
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

/// Most decimals tried by writeFewDecimals().
constexpr int kMostFewDecimals = 4;

/// Writes x as fixed text with the fewest decimals d <= kMostFewDecimals whose integer m = x 10^d
/// gives back x as m / 10^d, if there is one (a sample time k / rate): that division and reading
/// the text both round the same exact quotient m 10^-d, so the text reads back as x. A tenth of the
/// instructions of std::to_chars' shortest form for every t column. Null for -0 and non-finite x.
char* writeFewDecimals(char* out, double x) {
  if (!std::isfinite(x) || !(std::abs(x) < 1e15) || (x == 0.0 && std::signbit(x))) return nullptr;
  for (int d = 0; d <= kMostFewDecimals; ++d) {
    const double m = x * powerOfTen(d);
    if (m != std::floor(m) || !(std::abs(m) < 9e15) || m / powerOfTen(d) != x) continue;
    std::array<char, 32> digits{};
    const auto magnitude = static_cast<std::uint64_t>(std::abs(m));
    char* end = std::to_chars(digits.data(), digits.data() + digits.size(), magnitude).ptr;
    const auto n = static_cast<int>(end - digits.data());
    if (x < 0.0) *out++ = '-';
    if (n <= d) {  // 0.00ddd
      *out++ = '0';
      *out++ = '.';
      out = std::fill_n(out, d - n, '0');
      return std::copy(digits.data(), end, out);
    }
    out = std::copy(digits.data(), digits.data() + (n - d), out);
    if (d == 0) return out;
    *out++ = '.';
    return std::copy(digits.data() + (n - d), end, out);
  }
  return nullptr;
}

/// The shortest round-trip text ("nan" for any NaN); at most 24 characters.
char* writeShortest(char* out, double x) {
  if (std::isnan(x)) return std::copy_n("nan", 3, out);
  return std::to_chars(out, out + 32, x).ptr;
}

static_assert(std::endian::native == std::endian::little, "eightDigits() puts the first digit in the lowest byte");

/// The 8 decimal digits of v < 10^8 (leading zeros included) as values 0-9 in the bytes of a word,
/// the most significant in its lowest byte, so that a little-endian store writes them in reading
/// order: v split into two halves of 4 digits, each half into two pairs and each pair into two
/// digits, all lanes at once (the divisions by 100 and 10 as multiplications, exact below 10^4
/// and 100). About 20 instructions for 8 digits, where a pair table takes ~10 a pair.
std::uint64_t eightDigits(std::uint32_t v) {
  const std::uint64_t halves = (v / 10000) | (static_cast<std::uint64_t>(v % 10000) << 32);
  const std::uint64_t hundreds = ((halves * 10486) >> 20) & 0x0000007F0000007FULL;
  const std::uint64_t pairs = hundreds | ((halves - hundreds * 100) << 16);
  const std::uint64_t tens = ((pairs * 103) >> 10) & 0x000F000F000F000FULL;
  return tens | ((pairs - tens * 10) << 8);
}

/// The 4 decimal digits of v < 10^4 in the low 4 bytes of a word, laid out as eightDigits() lays
/// out each of its halves.
std::uint64_t fourDigits(std::uint32_t v) {
  const std::uint64_t pairs = (v / 100) | (static_cast<std::uint64_t>(v % 100) << 16);
  const std::uint64_t tens = ((pairs * 103) >> 10) & 0x000F000FULL;
  return tens | ((pairs - tens * 10) << 8);
}

constexpr std::uint64_t kAsciiZeros = 0x3030303030303030ULL;

constexpr std::array<std::uint64_t, 16> kPowersOfTenInt = [] {
  std::array<std::uint64_t, 16> p{};
  p[0] = 1;
  for (std::size_t i = 1; i < p.size(); ++i) p[i] = 10 * p[i - 1];
  return p;
}();

}  // namespace

char* writeExact(char* out, double x) {
  char* end = writeFewDecimals(out, x);
  return end ? end : writeShortest(out, x);
}

char* writeSignificant(char* out, double x, int digits) {
  const double magnitude = std::abs(x);
  if (magnitude < 1e15 && x == static_cast<double>(static_cast<std::int64_t>(x)) && (x != 0.0 || !std::signbit(x)))
    return std::to_chars(out, out + 32, static_cast<std::int64_t>(x)).ptr;  // flags, counts: exactly (but -0)
  if (!(magnitude >= 1e-280 && magnitude < 1e280) || digits < 1 || digits > 15) return writeShortest(out, x);
  if (x < 0.0) *out++ = '-';
  // the decimal exponent of the leading digit: x in [2^(e2-1), 2^e2) puts it at floor((e2-1) log10 2)
  // or one above (e2 from the exponent bits: x is normal here)
  const int e2 = static_cast<int>((std::bit_cast<std::uint64_t>(magnitude) >> 52) & 0x7ff) - 1022;
  int lead = (e2 - 1) * 78913 >> 18;  // floor((e2 - 1) log10 2) for |e2| < 2000, shifts round down
  if (magnitude >= powerOfTen(lead + 1)) ++lead;
  // magnitude ~= m 10^(lead - digits + 1) with m an integer of `digits` digits, or 10^digits if the
  // rounding carried into a new decade; m <= 10^15 < 2^50, so adding a half before truncating
  // rounds to nearest
  auto m = static_cast<std::uint64_t>(magnitude * powerOfTen(digits - 1 - lead) + 0.5);
  if (m >= kPowersOfTenInt[static_cast<std::size_t>(digits)]) {
    m /= 10;
    ++lead;
  }
  // the digits of m, the last 8 in `low`, any before them in `high`, as text in text[0, 16);
  // `zeros`: the trailing zero digits, the zero bytes at the top of the last word
  std::array<char, 32> text{};  // room after the digits for the 16-byte copies below
  std::uint64_t low = eightDigits(static_cast<std::uint32_t>(m % 100000000));
  int zeros = low == 0 ? 8 : std::countl_zero(low) / 8;
  if (digits > 8) {
    // up to 12 digits the first ones are below 10^4: half the work, at the top of the word
    const auto first_digits = static_cast<std::uint32_t>(m / 100000000);
    const std::uint64_t high = digits <= 12 ? fourDigits(first_digits) << 32 : eightDigits(first_digits);
    if (low == 0) zeros += std::countl_zero(high) / 8;
    const std::uint64_t high_text = high + kAsciiZeros;
    std::memcpy(text.data(), &high_text, 8);
  }
  low += kAsciiZeros;
  std::memcpy(text.data() + 8, &low, 8);
  const char* const first = text.data() + 16 - digits;
  const int n = digits - zeros;  // digits written: m >= 1, so n >= 1
  // copies at most 15 characters, always as 16 bytes (one fixed-size move; both buffers have room)
  const auto copy = [&out](const char* from, int count) {
    std::memcpy(out, from, 16);
    out += count;
  };
  if (lead < -4 || lead >= digits) {  // d.ddde+XX
    *out++ = *first;
    if (n > 1) *out++ = '.';
    copy(first + 1, n - 1);
    *out++ = 'e';
    *out++ = lead < 0 ? '-' : '+';
    const int e = std::abs(lead);
    if (e >= 100) *out++ = static_cast<char>('0' + e / 100);
    *out++ = static_cast<char>('0' + e / 10 % 10);
    *out++ = static_cast<char>('0' + e % 10);
  } else if (lead < 0) {  // 0.000ddd
    std::memcpy(out, "0.0000", 6);
    out += 1 - lead;
    copy(first, n);
  } else {  // ddd.ddd or ddd (lead < digits: every integer digit is among the digits)
    copy(first, lead + 1);
    if (n > lead + 1) {
      *out++ = '.';
      copy(first + lead + 1, n - lead - 1);
    }
  }
  return out;
}

void appendDouble(std::string& out, double x) {
  std::array<char, 32> buf;
  out.append(buf.data(), writeShortest(buf.data(), x));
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

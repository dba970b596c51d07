// The CSV and JSON writers and the run folder's never-overwrite / atomic-rename rules.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "imubench/app/csv.hpp"
#include "imubench/app/errors.hpp"
#include "imubench/app/format.hpp"
#include "imubench/app/json.hpp"
#include "imubench/app/run_folder.hpp"

namespace fs = std::filesystem;

namespace imubench::app {
namespace {

fs::path scratch(const std::string& name) {
  fs::path p = fs::temp_directory_path() / ("imubench_writers_" + std::to_string(::getpid())) / name;
  fs::remove_all(p);
  fs::create_directories(p.parent_path());
  return p;
}

TEST(Format, ShortestRoundTrip) {
  EXPECT_EQ(formatDouble(0.1), "0.1");
  EXPECT_EQ(formatDouble(-2.0), "-2");
  const double third = 1.0 / 3.0;
  double back = 0.0;
  ASSERT_TRUE(parseDouble(formatDouble(third), back));
  EXPECT_EQ(back, third);
  EXPECT_EQ(formatDouble(std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_FALSE(parseDouble("1.5x", back));
  EXPECT_TRUE(parseDouble("+2e3", back));
  EXPECT_EQ(back, 2000.0);
}

std::string exact(double x) {
  std::array<char, kNumberRoom> text;
  return {text.data(), writeExact(text.data(), x)};
}

TEST(Format, ExactTextOfSampleTimesIsFixedAndReadsBack) {
  EXPECT_EQ(exact(670.01), "670.01");
  EXPECT_EQ(exact(-0.25), "-0.25");
  EXPECT_EQ(exact(0.0001), "0.0001");
  EXPECT_EQ(exact(100000.0), "100000");
  EXPECT_EQ(exact(0.0), "0");
  EXPECT_EQ(exact(-0.0), "-0");  // not 0: the sign of zero reads back too
  EXPECT_EQ(exact(std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(exact(1.0 / 3.0), formatDouble(1.0 / 3.0));  // more decimals: the shortest round trip
  EXPECT_EQ(exact(1e300), formatDouble(1e300));
  for (int k = 0; k < 200000; k += 7) {  // every stamp of a 100, 285.714... and 1000 Hz run reads back
    for (const double rate : {100.0, 2000.0 / 7.0, 1000.0}) {
      const double t = static_cast<double>(k) / rate;
      double back = -1.0;
      ASSERT_TRUE(parseDouble(exact(t), back)) << exact(t);
      ASSERT_EQ(back, t) << exact(t);
    }
  }
}

std::string significant(double x, int digits) {
  std::array<char, kNumberRoom> text;
  return {text.data(), writeSignificant(text.data(), x, digits)};
}

TEST(Format, SignificantDigitsInPrintfsLayout) {
  EXPECT_EQ(significant(0.1, 12), "0.1");
  EXPECT_EQ(significant(-2.0, 12), "-2");
  EXPECT_EQ(significant(1.0 / 3.0, 12), "0.333333333333");
  EXPECT_EQ(significant(-2.0 / 3.0, 5), "-0.66667");
  EXPECT_EQ(significant(123456.789, 12), "123456.789");
  EXPECT_EQ(significant(99999.99999999, 5), "1e+05");  // the rounding carries into a new digit
  EXPECT_EQ(significant(0.000123456789012345, 12), "0.000123456789012");
  EXPECT_EQ(significant(1.5e-7, 12), "1.5e-07");
  EXPECT_EQ(significant(-6.02214076e23, 12), "-6.02214076e+23");
  EXPECT_EQ(significant(1e200, 3), "1e+200");
  EXPECT_EQ(significant(30.0, 12), "30");
  EXPECT_EQ(significant(-3.0, 12), "-3");
  EXPECT_EQ(significant(1234567890123.0, 12), "1234567890123");  // whole numbers exactly
  EXPECT_EQ(significant(1e15, 12), "1e+15");
  EXPECT_EQ(significant(0.0, 12), "0");
  EXPECT_EQ(significant(-0.0, 12), "-0");
  EXPECT_EQ(significant(std::numeric_limits<double>::quiet_NaN(), 12), "nan");
  EXPECT_EQ(significant(-std::numeric_limits<double>::infinity(), 12), "-inf");
  EXPECT_EQ(significant(1.0 / 7.0, 0), formatDouble(1.0 / 7.0));  // no precision: shortest round-trip
}

TEST(Format, SignificantDigitsReadBackWithinHalfAUnitOfTheLast) {
  // a fixed pseudo-random spread of signs, mantissas and exponents (1e-30 .. 1e30)
  std::uint64_t state = 12345;
  for (int i = 0; i < 20000; ++i) {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    const double mantissa = static_cast<double>(state >> 11) / 9007199254740992.0;  // [0, 1)
    const double x = (i % 2 ? -1.0 : 1.0) * (0.5 + mantissa) * std::pow(10.0, i % 61 - 30);
    for (const int digits : {6, 12, 15}) {
      double back = 0.0;
      const std::string text = significant(x, digits);
      ASSERT_TRUE(parseDouble(text, back)) << text;
      const double unit = std::pow(10.0, std::floor(std::log10(std::abs(x))) - digits + 1);
      // half a unit, plus the rounding of the scaling by a power of ten and of the read-back
      ASSERT_LE(std::abs(back - x), 0.5 * unit + 4e-16 * std::abs(x)) << x << " -> " << text;
      char printf_text[40];
      std::snprintf(printf_text, sizeof printf_text, "%.*g", digits, x);
      double printf_back = 0.0;
      ASSERT_TRUE(parseDouble(printf_text, printf_back));
      // the same digits as printf's but where printf's exact rounding sits on a tie
      EXPECT_LE(std::abs(back - printf_back), unit + 4e-16 * std::abs(x)) << text << " vs " << printf_text;
    }
  }
}

/// printf's %.*g of x: its digits are the exactly rounded ones.
std::string printfSignificant(double x, int digits) {
  std::array<char, 64> text;
  std::snprintf(text.data(), text.size(), "%.*g", digits, x);
  return text.data();
}

/// Whether writeSignificant() may differ from printf on x: x within the rounding of the scaling
/// (4e-16 relative) of the midpoint between two neighbouring texts, where printf rounds exactly.
bool nearATie(double x, int digits) {
  const double rounded = std::stod(printfSignificant(x, digits));
  const double finer = std::stod(printfSignificant(x, std::min(digits + 4, 17)));
  const double unit = std::pow(10.0, std::floor(std::log10(std::abs(x))) - digits + 1);
  return std::abs(std::abs(rounded - finer) - 0.5 * unit) <= 1e-15 * std::abs(x) + 1e-4 * unit;
}

TEST(Format, SignificantDigitsAreThoseOfPrintfOnRandomAndEdgeValues) {
  std::vector<double> values = {0.1,
                                -0.1,
                                9.9999999999995,  // rounds up into a new decade at 12 digits
                                -9.9999999999995,
                                0.000099999999999995,  // ... and from exponent form into fixed form
                                99999.9999999999,
                                999999999999.5,
                                1e-5,
                                1e-4,
                                0.001,
                                0.5,
                                1.5,
                                123456.789,
                                1e14 + 0.5,
                                -3.14159265358979,
                                1e-280,
                                9.99e279,
                                6.02214076e23};
  std::uint64_t state = 987654321;
  for (int i = 0; i < 100000; ++i) {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    if (i % 2 == 0) {  // any finite, normal double in range: random bits
      const double x = std::bit_cast<double>(state);
      if (std::isfinite(x) && std::abs(x) >= 1e-280 && std::abs(x) < 1e280) values.push_back(x);
    } else {  // the ranges of a run's columns: a mantissa times 10^(-12..12)
      const double mantissa = static_cast<double>(state >> 11) / 9007199254740992.0;
      values.push_back((i % 4 == 1 ? -1.0 : 1.0) * mantissa * std::pow(10.0, static_cast<int>(state % 25) - 12));
    }
  }
  int ties = 0;  // up to 12 digits
  for (const double x : values) {
    if (x == std::trunc(x) && std::abs(x) < 1e15) continue;  // whole numbers: exactly, below
    for (int digits = 1; digits <= 15; ++digits) {
      const std::string text = significant(x, digits), expected = printfSignificant(x, digits);
      if (text == expected) continue;
      ASSERT_TRUE(nearATie(x, digits)) << x << " at " << digits << " digits: " << text << ", printf " << expected;
      if (digits <= 12) ++ties;
    }
  }
  // 13-15 digits: the scaling's rounding (1e-16 relative) reaches the last digit; up to 12, a rare tie
  EXPECT_LT(ties, 20) << "differences from printf up to 12 digits";
  // whole numbers below 1e15 exactly, edge values as the shortest round-trip text
  EXPECT_EQ(significant(999999999999999.0, 12), "999999999999999");
  EXPECT_EQ(significant(-42.0, 3), "-42");
  for (const double x : {0.0, -0.0, 5e-324, 2.2250738585072014e-308, 1e-300, 1.7976931348623157e308, 1e300,
                         std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                         std::numeric_limits<double>::quiet_NaN(), -std::numeric_limits<double>::quiet_NaN()})
    for (const int digits : {1, 12, 15}) EXPECT_EQ(significant(x, digits), formatDouble(x)) << x;
}

TEST(Csv, ColumnsWithAPrecisionWriteThatManyDigits) {
  const fs::path path = scratch("digits.csv");
  {
    CsvWriter csv(path, {"t", "x", "n"}, {0, 6});
    csv << 1.0 / 3.0 << 1.0 / 3.0 << 1.0 / 3.0;
    csv.endRow();
    csv.close();
  }
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::getline(in, line);
  EXPECT_EQ(line, formatDouble(1.0 / 3.0) + ",0.333333," + formatDouble(1.0 / 3.0));
}

TEST(Csv, WritesAndReadsBackExactly) {
  const fs::path path = scratch("a.csv");
  {
    CsvWriter csv(path, {"t", "x", "phase"});
    csv << 0.01 << 1.0 / 7.0 << "pause";
    csv.endRow();
    csv << 0.02 << std::numeric_limits<double>::quiet_NaN() << "rest";
    csv.endRow();
    csv.close();
  }
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "t,x,phase");
  const CsvTable table = readCsv(path);
  ASSERT_EQ(table.rows.size(), 2u);
  const auto x = table.numbers("x");
  EXPECT_EQ(x[0], 1.0 / 7.0);
  EXPECT_TRUE(std::isnan(x[1]));
  EXPECT_EQ(table.texts("phase")[1], "rest");
}

TEST(Csv, RowWithWrongCellCountIsABug) {
  CsvWriter csv(scratch("b.csv"), {"a", "b"});
  csv << 1.0;
  EXPECT_THROW(csv.endRow(), std::logic_error);
}

TEST(Json, NestedObjectsNumbersAndNull) {
  JsonWriter json;
  json.beginObject();
  json.key("name").string("a\"b");
  json.key("x").number(0.1);
  json.key("bad").number(std::numeric_limits<double>::quiet_NaN());
  json.key("inner").beginObject();
  json.key("n").integer(3);
  json.endObject();
  json.key("list").beginArray();
  json.number(1);
  json.number(2);
  json.endArray();
  json.endObject();
  EXPECT_EQ(json.text(),
            "{\n  \"name\": \"a\\\"b\",\n  \"x\": 0.1,\n  \"bad\": null,\n  \"inner\": {\n    \"n\": 3\n  },\n"
            "  \"list\": [\n    1,\n    2\n  ]\n}\n");
}

TEST(RunFolder, CommitRenamesIntoPlace) {
  const fs::path target = scratch("run1");
  {
    RunFolder folder(target, false);
    EXPECT_FALSE(fs::exists(target));
    std::ofstream(folder.dir() / "f.txt") << "x";
    folder.commit();
  }
  EXPECT_TRUE(fs::exists(target / "f.txt"));
  // no temporary left beside it
  int entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(target.parent_path())) {
    if (e.path().filename().string().rfind("run1", 0) == 0) ++entries;
  }
  EXPECT_EQ(entries, 1);
}

TEST(RunFolder, FailedRunLeavesNothing) {
  const fs::path target = scratch("run2");
  fs::path temp;
  {
    RunFolder folder(target, false);
    temp = folder.dir();
    std::ofstream(folder.dir() / "f.txt") << "x";
  }
  EXPECT_FALSE(fs::exists(target));
  EXPECT_FALSE(fs::exists(temp));
}

TEST(RunFolder, ExistingTargetNeedsForceAndIsReplacedOnlyOnCommit) {
  const fs::path target = scratch("run3");
  fs::create_directories(target);
  std::ofstream(target / "old.txt") << "old";
  try {
    RunFolder folder(target, false);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("already exists"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("--force"), std::string::npos);
  }
  {
    RunFolder folder(target, true);
    std::ofstream(folder.dir() / "new.txt") << "new";
    EXPECT_TRUE(fs::exists(target / "old.txt"));  // still the old run until commit
    folder.commit();
  }
  EXPECT_FALSE(fs::exists(target / "old.txt"));
  EXPECT_TRUE(fs::exists(target / "new.txt"));
}

TEST(RunFolder, ParentIsARegularFile) {
  const fs::path file = scratch("plain_file");
  std::ofstream(file) << "x";
  try {
    RunFolder folder(file / "run", false);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot create the parent folder"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::is_regular_file(file));
}

}  // namespace
}  // namespace imubench::app

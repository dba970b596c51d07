// The online reducers (SeriesReducer, EulerReducer) and the whole-series reductions built on them
// (decimateMinMax, decimateForPlot, eulerSeries) against main's whole-series code, bit for bit, and
// the memory a reducer holds on a long dense series.

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "imubench/core/params.hpp"
#include "imubench/eval/attitude_error.hpp"
#include "imubench/eval/figures.hpp"
#include "imubench/eval/plot.hpp"
#include "imubench/eval/series_reducer.hpp"
#include "whole_series_reference.hpp"

namespace imubench::eval {
namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

::testing::AssertionResult sameBits(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return ::testing::AssertionFailure() << a.size() << " values against " << b.size();
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::bit_cast<std::uint64_t>(a[i]) != std::bit_cast<std::uint64_t>(b[i]))
      return ::testing::AssertionFailure() << "value " << i << ": " << a[i] << " against " << b[i];
  return ::testing::AssertionSuccess();
}

::testing::AssertionResult sameBits(const Series& a, const Series& b) {
  if (auto r = sameBits(a.x, b.x); !r) return r << " (x)";
  if (auto r = sameBits(a.y, b.y); !r) return r << " (y)";
  return ::testing::AssertionSuccess();
}

::testing::AssertionResult sameRuns(const std::vector<PolylineRun>& a, const std::vector<PolylineRun>& b) {
  if (a.size() != b.size()) return ::testing::AssertionFailure() << a.size() << " runs against " << b.size();
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].reduced != b[i].reduced) return ::testing::AssertionFailure() << "run " << i << " reduced differs";
    if (auto r = sameBits(a[i].x, b[i].x); !r) return r << " (x of run " << i << ")";
    if (auto r = sameBits(a[i].y, b[i].y); !r) return r << " (y of run " << i << ")";
  }
  return ::testing::AssertionSuccess();
}

/// The extent of the finite (x, y) points, as decimateForPlot takes it.
std::array<double, 2> extent(const Series& s) {
  std::array<double, 2> r{kInf, -kInf};
  for (std::size_t i = 0; i < s.x.size(); ++i)
    if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) r = {std::min(r[0], s.x[i]), std::max(r[1], s.x[i])};
  return r;
}

Series reducedOnline(const Series& s, double x_min, double x_max, int columns) {
  SeriesReducer reducer(x_min, x_max, columns);
  for (std::size_t i = 0; i < s.x.size(); ++i) reducer.add(s.x[i], s.y[i]);
  EXPECT_EQ(reducer.count(), s.x.size());
  return reducer.result();
}

/// main's decimateForPlot of s over `columns` columns.
Series mainReduction(Series s, int columns = kKeptColumns) {
  reference::decimateForPlot(s, columns);
  return s;
}

/// n samples, x ascending, in pieces of random density around the rule of 4 samples per column
/// (about `columns` columns in all): noise, constant stretches, ties among three levels, spikes and
/// angles wrapped at +-180 deg, with gaps of NaN or infinite x or y between pieces.
Series randomSeries(std::mt19937_64& rng, std::size_t n, int columns) {
  static constexpr std::array<double, 9> kPerColumn{0.3, 1.0, 3.9, 4.0, 4.1, 8.0, 50.0, 400.0, 5000.0};
  std::uniform_int_distribution<std::size_t> length(1, std::max<std::size_t>(2, n / 6));
  std::uniform_int_distribution<int> pick(0, 1000);
  std::normal_distribution<double> noise(0.0, 1.0);
  struct Piece {
    std::size_t length;
    double per_column;
    int kind;
  };
  std::vector<Piece> pieces;
  double total_columns = 0.0;
  for (std::size_t planned = 0; planned < n;) {
    const Piece p{std::min(length(rng), n - planned), kPerColumn[pick(rng) % kPerColumn.size()], pick(rng) % 5};
    pieces.push_back(p);
    planned += p.length;
    total_columns += static_cast<double>(p.length) / p.per_column;
  }
  const double width = 0.37 * total_columns / columns;  // x of one column, so the densities hold
  Series s;
  double u = 0.0, angle = 0.0;
  for (const Piece& p : pieces) {
    const int gap = pick(rng) % 8;
    if (gap < 4 && !s.x.empty() && s.x.size() < n) {
      const double x = 1000.0 + width * u;
      const std::array<double, 4> gap_x{kNaN, x, kInf, x}, gap_y{0.0, kNaN, 1.0, -kInf};
      s.x.push_back(gap_x[static_cast<std::size_t>(gap)]);
      s.y.push_back(gap_y[static_cast<std::size_t>(gap)]);
    }
    const double level = noise(rng);
    for (std::size_t k = 0; k < p.length && s.x.size() < n; ++k) {
      u += 1.0 / p.per_column;
      double y = 0.0;
      switch (p.kind) {
        case 0: y = level + 0.1 * noise(rng); break;
        case 1: y = level; break;
        case 2: y = static_cast<double>(pick(rng) % 3) - 1.0; break;
        case 3: y = pick(rng) % 97 == 0 ? 50.0 * noise(rng) : 0.01 * noise(rng); break;
        default:
          angle += 7.0 + noise(rng);
          y = std::remainder(angle, 360.0);
      }
      s.x.push_back(1000.0 + width * u);
      s.y.push_back(y);
    }
  }
  return s;
}

TEST(SeriesReducer, IsDecimateForPlotOfTheWholeSeriesBitForBit) {
  std::mt19937_64 rng(20261224);
  for (int columns : {1, 2, 7, 64, 333}) {
    const auto c = static_cast<std::size_t>(columns);
    for (std::size_t n : {4 * c - 1, 4 * c, 4 * c + 1, 4 * c + 2, 9 * c, 40 * c, 400 * c}) {
      for (int trial = 0; trial < 12; ++trial) {
        const Series s = randomSeries(rng, n, columns);
        ASSERT_EQ(s.x.size(), n);
        const auto [x_min, x_max] = extent(s);
        EXPECT_TRUE(sameBits(reducedOnline(s, x_min, x_max, columns), mainReduction(s, columns)))
            << columns << " columns, " << n << " samples, trial " << trial;
      }
    }
  }
}

TEST(SeriesReducer, DecimateForPlotIsMainsAroundTheLongSeriesThreshold) {
  std::mt19937_64 rng(7);
  const auto c = static_cast<std::size_t>(kKeptColumns);
  for (std::size_t n : {4 * c - 1, 4 * c, 4 * c + 1, 5 * c, 60 * c}) {
    for (int trial = 0; trial < 3; ++trial) {
      const Series s = randomSeries(rng, n, kKeptColumns);
      const Series expected = mainReduction(s);
      Series whole = s;
      decimateForPlot(whole);
      EXPECT_TRUE(sameBits(whole, expected)) << n << " samples";
      const auto [x_min, x_max] = extent(s);
      EXPECT_TRUE(sameBits(reducedOnline(s, x_min, x_max, kKeptColumns), expected)) << n << " samples";
      // a short series is left as it is, its NaN points in place; a long one is reduced
      EXPECT_EQ(sameBits(expected, s), n <= 4 * c) << n << " samples";
    }
  }
}

TEST(SeriesReducer, KeepsASeriesWithoutAnXSpanWhole) {
  Series s;
  for (int k = 0; k < 4 * kKeptColumns + 10; ++k) {
    s.x.push_back(k % 3 == 0 ? kNaN : 5.0);
    s.y.push_back(std::sin(k));
  }
  const auto [x_min, x_max] = extent(s);
  EXPECT_TRUE(sameBits(reducedOnline(s, x_min, x_max, kKeptColumns), s));
  EXPECT_TRUE(sameBits(mainReduction(s), s));
}

/// A piece of `samples` samples spread evenly over [x0, x1].
void appendPiece(Series& s, double x0, double x1, int samples) {
  if (!s.x.empty()) {
    s.x.push_back(kNaN);
    s.y.push_back(kNaN);
  }
  for (int k = 0; k < samples; ++k) {
    s.x.push_back(x0 + (x1 - x0) * k / std::max(1, samples - 1));
    s.y.push_back(k % 4 == 1 ? 1.0 : -static_cast<double>(k));
  }
}

TEST(SeriesReducer, APieceOfFourSamplesPerSpannedColumnIsKeptWhole) {
  constexpr int kColumns = 8;  // over [0, 8]: a column per unit of x
  for (int extra : {0, 1}) {
    Series s;  // 12 (+1) samples over columns 2 to 4, then 13 over 5 to 7 and a dense piece
    appendPiece(s, 0.0, 0.0, 1);
    appendPiece(s, 2.0, 4.9, 12 + extra);
    appendPiece(s, 5.0, 7.9, 13);
    appendPiece(s, 7.95, 7.99, 20);
    appendPiece(s, 8.0, 8.0, 1);
    const std::vector<PolylineRun> runs = decimateMinMax(s.x, s.y, 0.0, 8.0, kColumns);
    EXPECT_TRUE(sameRuns(runs, reference::decimateMinMax(s.x, s.y, 0.0, 8.0, kColumns)));
    ASSERT_EQ(runs.size(), 5u);
    EXPECT_EQ(runs[1].reduced, extra == 1);
    EXPECT_TRUE(runs[2].reduced);
    EXPECT_TRUE(sameBits(reducedOnline(s, 0.0, 8.0, kColumns), mainReduction(s, kColumns)));
  }
  for (int samples : {4 * (kColumns + 1), 4 * (kColumns + 1) + 1}) {  // one piece over the whole range
    Series s;
    appendPiece(s, 0.0, 8.0, samples);
    const Series online = reducedOnline(s, 0.0, 8.0, kColumns);
    EXPECT_TRUE(sameBits(online, mainReduction(s, kColumns))) << samples << " samples";
    EXPECT_EQ(online.x.size() == s.x.size(), samples == 4 * (kColumns + 1)) << samples << " samples";
  }
}

Series joined(const std::vector<PolylineRun>& runs) {
  Series s;
  for (const PolylineRun& run : runs) {
    if (!s.x.empty()) {
      s.x.push_back(0.5 * (s.x.back() + run.x.front()));
      s.y.push_back(kNaN);
    }
    s.x.insert(s.x.end(), run.x.begin(), run.x.end());
    s.y.insert(s.y.end(), run.y.begin(), run.y.end());
  }
  return s;
}

TEST(DecimateMinMax, IsMainsForAnyRangeAndOrder) {
  std::mt19937_64 rng(99);
  for (int columns : {1, 5, 64, 1200}) {
    for (std::size_t n : {std::size_t{3}, std::size_t{100}, std::size_t{5000}, std::size_t{40000}}) {
      Series s = randomSeries(rng, n, columns);
      const auto [lo, hi] = extent(s);
      const double span = hi - lo;
      for (const auto& [x_min, x_max] : {std::pair{lo, hi}, std::pair{lo + 0.3 * span, hi - 0.2 * span},
                                         std::pair{lo - span, hi + 2.0 * span}}) {
        EXPECT_TRUE(sameRuns(decimateMinMax(s.x, s.y, x_min, x_max, columns),
                             reference::decimateMinMax(s.x, s.y, x_min, x_max, columns)))
            << columns << " columns, " << n << " samples";
        if (x_min <= lo) continue;
        // x below the range (columns < 0), ascending: the online reducer still holds what it needs
        Series longer = s;
        while (longer.x.size() <= 4 * static_cast<std::size_t>(columns)) {
          longer.x.push_back(hi);
          longer.y.push_back(0.0);
        }
        EXPECT_TRUE(sameBits(reducedOnline(longer, x_min, hi, columns),
                             joined(reference::decimateMinMax(longer.x, longer.y, x_min, hi, columns))))
            << columns << " columns, " << n << " samples";
      }
      std::shuffle(s.x.begin(), s.x.end(), rng);  // the renderer may be given any order
      EXPECT_TRUE(sameRuns(decimateMinMax(s.x, s.y, lo, hi, columns),
                           reference::decimateMinMax(s.x, s.y, lo, hi, columns)));
    }
  }
}

TEST(DecimateMinMax, KeepsAPieceWholeThatTurnsSparseBeyondTheRange) {
  Series s;  // dense in the first of 8 columns, then 400 samples 2 columns apart beyond x_max = 8
  appendPiece(s, 0.0, 0.99, 100);
  for (int k = 0; k < 400; ++k) {
    s.x.push_back(8.0 + 2.0 * k);
    s.y.push_back(std::cos(k));
  }
  const std::vector<PolylineRun> runs = decimateMinMax(s.x, s.y, 0.0, 8.0, 8);
  EXPECT_TRUE(sameRuns(runs, reference::decimateMinMax(s.x, s.y, 0.0, 8.0, 8)));
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_FALSE(runs[0].reduced);
}

TEST(SeriesReducer, HoldsAFewTimesFourSamplesAColumnOfALongDenseSeries) {
  constexpr std::size_t kSamples = 5'000'000;
  const std::size_t per_piece_limit = 4 * (static_cast<std::size_t>(kKeptColumns) + 1);
  SeriesReducer reducer(0.0, 1.0);
  Series s;
  s.x.reserve(kSamples);
  s.y.reserve(kSamples);
  std::size_t peak = 0;
  for (std::size_t k = 0; k < kSamples; ++k) {
    const double x = static_cast<double>(k) / (kSamples - 1);
    const double y = k == 2'000'000 ? kNaN : std::sin(40.0 * x) + (k % 7919 == 0 ? 3.0 : 0.0);
    reducer.add(x, y);
    s.x.push_back(x);
    s.y.push_back(y);
    if (k % 101 == 0) peak = std::max(peak, reducer.pointsHeld());
  }
  EXPECT_LE(peak, 3 * per_piece_limit);
  EXPECT_LE(reducer.pointsHeld(), per_piece_limit + 16);  // two pieces sharing a column
  EXPECT_TRUE(sameBits(reducer.result(), mainReduction(s)));
}

/// A tumbling attitude stream: yaw and roll wrapping, pitch through +-90 deg, non-finite and zero
/// quaternions (the last one NaN), a gap in time.
void randomAttitudes(std::mt19937_64& rng, std::size_t n, std::vector<double>& t,
                     std::vector<Eigen::Quaterniond>& q) {
  std::normal_distribution<double> noise(0.0, 1.0);
  const double rate = 0.5 + std::abs(noise(rng));
  for (std::size_t i = 0; i < n; ++i) {
    const double ti = 0.01 * static_cast<double>(i);
    t.push_back(i == n / 3 ? kNaN : ti);
    const Eigen::Quaterniond qi = Eigen::AngleAxisd(rate * ti, Eigen::Vector3d::UnitZ()) *
                                  Eigen::AngleAxisd(0.7 * rate * ti + 0.01 * noise(rng), Eigen::Vector3d::UnitY()) *
                                  Eigen::AngleAxisd(1.3 * rate * ti, Eigen::Vector3d::UnitX());
    q.push_back(qi);
    if (i % 5003 == 17) q.back().coeffs() << kNaN, 0.0, 0.0, 1.0;
    if (i % 7001 == 29) q.back().coeffs() << 0.0, kInf, 0.0, 0.0;
    if (i % 9001 == 31) q.back().coeffs().setZero();
    if (i + 1 == n) q.back().coeffs() << 0.0, 0.0, kNaN, 0.0;  // the extent ends before the last sample
  }
}

/// EulerReducer fed over the extent of the stream's finite points, by their angles.
std::array<Series, 3> reducedOnline(const std::vector<double>& t, const std::vector<Eigen::Quaterniond>& q) {
  double x_min = kInf, x_max = -kInf;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (!std::isfinite(t[i]) || !eulerZyxRad(q[i]).allFinite()) continue;
    x_min = std::min(x_min, t[i]);
    x_max = std::max(x_max, t[i]);
  }
  EulerReducer reducer(x_min, x_max);
  for (std::size_t i = 0; i < t.size(); ++i) reducer.add(t[i], q[i]);
  return reducer.result();
}

TEST(EulerReducer, IsEulerSeriesOfTheWholeStreamBitForBit) {
  std::mt19937_64 rng(3);
  const auto c = static_cast<std::size_t>(kKeptColumns);
  for (std::size_t n : {std::size_t{10}, std::size_t{3000}, 4 * c - 3000, 4 * c, 4 * c + 1, 30 * c}) {
    std::vector<double> t;
    std::vector<Eigen::Quaterniond> q;
    randomAttitudes(rng, n, t, q);
    const std::array<Series, 3> expected = reference::eulerSeries(t, q), online = reducedOnline(t, q),
                                whole = eulerSeries(t, q);
    for (std::size_t k = 0; k < 3; ++k) {
      EXPECT_TRUE(sameBits(online[k], expected[k])) << "axis " << k << ", " << n << " samples";
      EXPECT_TRUE(sameBits(whole[k], expected[k])) << "axis " << k << ", " << n << " samples";
    }
  }
}

std::string fileBytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(EulerReducer, AnEstimateReducedOnlineDrawsTheBytesOfTheWholeStream) {
  std::mt19937_64 rng(11);
  std::vector<double> t;
  std::vector<Eigen::Quaterniond> q_true, q_est;
  randomAttitudes(rng, 80000, t, q_true);
  for (const Eigen::Quaterniond& q : q_true) q_est.push_back(Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitZ()) * q);
  const auto dir = std::filesystem::path(::testing::TempDir()) / "imubench_series_reducer_test";
  std::filesystem::create_directories(dir);
  std::string error;
  ASSERT_TRUE(plotEuler((dir / "whole.png").string(), t, q_true, q_est, "est", &error)) << error;
  ASSERT_TRUE(plotEuler((dir / "online.png").string(), eulerSeries(t, q_true), reducedOnline(t, q_est), "est", &error))
      << error;
  const std::string whole = fileBytes(dir / "whole.png");
  EXPECT_FALSE(whole.empty());
  EXPECT_TRUE(whole == fileBytes(dir / "online.png"));
}

}  // namespace
}  // namespace imubench::eval

#include "imubench/eval/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace imubench::eval {

double quantileSorted(std::span<const double> sorted, double p) {
  if (sorted.empty()) return std::numeric_limits<double>::quiet_NaN();
  const double rank = std::clamp(p, 0.0, 1.0) * static_cast<double>(sorted.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(rank));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  const double frac = rank - static_cast<double>(lo);
  return sorted[lo] + frac * (sorted[hi] - sorted[lo]);
}

Statistics summarize(std::span<const double> values) {
  std::vector<double> v;
  v.reserve(values.size());
  for (double x : values)
    if (std::isfinite(x)) v.push_back(x);
  Statistics s;
  s.count = v.size();
  if (v.empty()) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    s.mean = s.stddev = s.median = s.p5 = s.p95 = s.min = s.max = nan;
    return s;
  }
  std::sort(v.begin(), v.end());
  const double n = static_cast<double>(v.size());
  double sum = 0.0;
  for (double x : v) sum += x;
  s.mean = sum / n;
  double sq = 0.0;
  for (double x : v) sq += (x - s.mean) * (x - s.mean);
  s.stddev = v.size() > 1 ? std::sqrt(sq / (n - 1.0)) : 0.0;
  s.median = quantileSorted(v, 0.5);
  s.p5 = quantileSorted(v, 0.05);
  s.p95 = quantileSorted(v, 0.95);
  s.min = v.front();
  s.max = v.back();
  return s;
}

}  // namespace imubench::eval

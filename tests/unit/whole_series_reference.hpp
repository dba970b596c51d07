#pragma once
// The oracle of the online reducers: main's whole-series reductions as they were at 0d845d6, before
// they went through SeriesReducer (decimateMinMax, decimateForPlot and eulerSeries), verbatim but
// for decimateForPlot's column count, a parameter here so that short series can be tested.

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <span>
#include <utility>
#include <vector>

#include "imubench/core/params.hpp"
#include "imubench/eval/attitude_error.hpp"
#include "imubench/eval/plot.hpp"

namespace imubench::eval::reference {

inline std::vector<PolylineRun> decimateMinMax(std::span<const double> x, std::span<const double> y, double x_min,
                                        double x_max, int columns) {
  const std::size_t n = std::min(x.size(), y.size());
  const double scale = columns / (x_max - x_min);
  auto column = [&](double v) { return static_cast<long long>(std::floor((v - x_min) * scale)); };

  std::vector<PolylineRun> runs;
  std::size_t i = 0;
  while (i < n) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i])) {
      ++i;
      continue;
    }
    std::size_t end = i;
    while (end < n && std::isfinite(x[end]) && std::isfinite(y[end])) ++end;
    PolylineRun run;
    // few samples per column of the piece's own span (a wrapped angle breaks into many short but
    // dense pieces): every sample is drawn
    const auto spanned = static_cast<std::size_t>(std::llabs(column(x[end - 1]) - column(x[i]))) + 1;
    if (end - i <= 4 * spanned) {
      run.x.assign(x.begin() + static_cast<std::ptrdiff_t>(i), x.begin() + static_cast<std::ptrdiff_t>(end));
      run.y.assign(y.begin() + static_cast<std::ptrdiff_t>(i), y.begin() + static_cast<std::ptrdiff_t>(end));
    } else {
      run.reduced = true;
      // one bucket = consecutive samples in one pixel column
      for (std::size_t b = i; b < end;) {
        const long long col = column(x[b]);
        std::size_t e = b, lo = b, hi = b;
        while (e < end && column(x[e]) == col) {
          if (y[e] < y[lo]) lo = e;
          if (y[e] > y[hi]) hi = e;
          ++e;
        }
        std::array<std::size_t, 4> keep{b, std::min(lo, hi), std::max(lo, hi), e - 1};
        for (std::size_t k = 0; k < keep.size(); ++k) {
          if (k > 0 && keep[k] == keep[k - 1]) continue;
          run.x.push_back(x[keep[k]]);
          run.y.push_back(y[keep[k]]);
        }
        b = e;
      }
    }
    runs.push_back(std::move(run));
    i = end;
  }
  return runs;
}

inline void decimateForPlot(Series& series, int columns = kKeptColumns) {
  const std::size_t n = std::min(series.x.size(), series.y.size());
  if (series.style == SeriesStyle::kMarkers || n <= 4 * static_cast<std::size_t>(columns)) return;
  double x_min = std::numeric_limits<double>::infinity(), x_max = -x_min;
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(series.x[i]) || !std::isfinite(series.y[i])) continue;
    x_min = std::min(x_min, series.x[i]);
    x_max = std::max(x_max, series.x[i]);
  }
  if (!(x_max > x_min)) return;
  std::vector<double> x, y;
  for (const PolylineRun& run : reference::decimateMinMax(series.x, series.y, x_min, x_max, columns)) {
    if (!x.empty()) {
      x.push_back(0.5 * (x.back() + run.x.front()));
      y.push_back(std::numeric_limits<double>::quiet_NaN());
    }
    x.insert(x.end(), run.x.begin(), run.x.end());
    y.insert(y.end(), run.y.begin(), run.y.end());
  }
  series.x = std::move(x);
  series.y = std::move(y);
}

inline std::vector<double> breakAtWraps(const std::vector<double>& angle_deg, std::vector<double>& x) {
  std::vector<double> y;
  std::vector<double> xs;
  y.reserve(angle_deg.size());
  xs.reserve(x.size());
  for (std::size_t i = 0; i < angle_deg.size(); ++i) {
    if (i > 0 && std::abs(angle_deg[i] - angle_deg[i - 1]) > 180.0) {
      y.push_back(std::numeric_limits<double>::quiet_NaN());
      xs.push_back(0.5 * (x[i] + x[i - 1]));
    }
    y.push_back(angle_deg[i]);
    xs.push_back(x[i]);
  }
  x = std::move(xs);
  return y;
}

inline std::array<Series, 3> eulerSeries(std::span<const double> t_s, std::span<const Eigen::Quaterniond> q_WB) {
  const std::size_t n = std::min(t_s.size(), q_WB.size());
  std::array<std::vector<double>, 3> deg;
  for (auto& d : deg) d.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d e = eulerZyxRad(q_WB[i]) * kRadToDeg;
    for (std::size_t k = 0; k < 3; ++k) deg[k].push_back(e[static_cast<Eigen::Index>(k)]);
  }
  std::array<Series, 3> out;
  for (std::size_t k = 0; k < 3; ++k) {
    out[k].x.assign(t_s.begin(), t_s.begin() + static_cast<std::ptrdiff_t>(n));
    out[k].y = breakAtWraps(std::exchange(deg[k], {}), out[k].x);
    reference::decimateForPlot(out[k]);
  }
  return out;
}

}  // namespace imubench::eval::reference

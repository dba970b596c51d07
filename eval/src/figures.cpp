#include "imubench/core/format.hpp"
#include "imubench/eval/figures.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>

#include "imubench/core/params.hpp"
#include "imubench/eval/attitude_error.hpp"
#include "imubench/eval/series_reducer.hpp"

namespace imubench::eval {
namespace {

constexpr Rgb kTruthColor{20, 20, 20};

}  // namespace

bool plotHeadingDeviation(const std::string& path, std::span<const std::string> names,
                          std::span<const StopDeviation> deviations, std::string* error) {
  if (names.size() != deviations.size()) {
    if (error) *error = "plot '" + path + "': " + std::to_string(names.size()) + " names for " +
                        std::to_string(deviations.size()) + " estimators";
    return false;
  }
  Panel panel;
  panel.y_label = "heading deviation (deg)";
  for (std::size_t i = 0; i < deviations.size(); ++i) {
    const StopDeviation& d = deviations[i];
    Series s;
    s.style = SeriesStyle::kLineAndMarkers;
    s.name = d.valid ? names[i] + "  final " + formatNumber("%+.2f", d.final_deviation_deg) + " deg, " +
                           formatNumber("%+.3f", d.drift_rate_deg_per_min) + " deg/min"
                     : names[i] + "  (no valid stops)";
    for (const Stop& stop : d.stops) {
      s.x.push_back(stop.midTimeS() / 60.0);
      s.y.push_back(stop.deviation_deg);
    }
    panel.series.push_back(std::move(s));
  }
  Figure f;
  f.title = "Heading deviation at stops (relative to the reference stop)";
  f.x_label = "time (min)";
  f.panels.push_back(std::move(panel));
  f.panel_height_px = 520;
  return writePlotPng(f, path, error);
}

std::array<Series, 3> eulerSeries(std::span<const double> t_s, std::span<const Eigen::Quaterniond> q_WB) {
  const std::size_t n = std::min(t_s.size(), q_WB.size());
  // the angles of a finite quaternion are finite, and a non-finite one's all NaN (each reads every
  // component): the extent of every axis' finite points, without computing the angles twice
  double x_min = std::numeric_limits<double>::infinity(), x_max = -x_min;
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(t_s[i]) || !q_WB[i].coeffs().allFinite()) continue;
    x_min = std::min(x_min, t_s[i]);
    x_max = std::max(x_max, t_s[i]);
  }
  EulerReducer reducer(x_min, x_max);
  for (std::size_t i = 0; i < n; ++i) reducer.add(t_s[i], q_WB[i]);
  return reducer.result();
}

bool plotEuler(const std::string& path, std::span<const double> t_s, std::span<const Eigen::Quaterniond> q_true,
               std::span<const Eigen::Quaterniond> q_est, const std::string& estimator_name, std::string* error) {
  const std::size_t n = std::min({t_s.size(), q_true.size(), q_est.size()});
  return plotEuler(path, eulerSeries(t_s.first(n), q_true.first(n)), eulerSeries(t_s.first(n), q_est.first(n)),
                   estimator_name, error);
}

bool plotEuler(const std::string& path, const std::array<Series, 3>& truth_deg, std::span<const double> t_s,
               std::span<const Eigen::Quaterniond> q_est, const std::string& estimator_name, std::string* error) {
  return plotEuler(path, truth_deg, eulerSeries(t_s, q_est), estimator_name, error);
}

bool plotEuler(const std::string& path, const std::array<Series, 3>& truth_deg, std::array<Series, 3> est_deg,
               const std::string& estimator_name, std::string* error) {
  static constexpr std::array<const char*, 3> kAxis{"roll", "pitch", "yaw"};
  Figure f;
  f.title = "Euler angles (ZYX) of " + estimator_name + " vs truth";
  f.x_label = "time (s)";
  f.panel_height_px = 300;
  for (std::size_t k = 0; k < 3; ++k) {
    Panel p;
    p.y_label = std::string(kAxis[k]) + " (deg)";
    p.min_y_span = 2.0;  // a flat-lying module: keep sub-millidegree noise from filling the panel
    if (k == 2) {
      p.y_min = -185.0;
      p.y_max = 185.0;
    }
    // the truth goes on top as a thin dark line, so an estimate right on it still shows both
    Series est = std::move(est_deg[k]), truth = truth_deg[k];
    est.name = estimator_name;
    est.color = seriesColor(0);
    est.line_width_px = 3;
    truth.name = "truth";
    truth.color = kTruthColor;
    truth.line_width_px = 1;
    p.series.push_back(std::move(est));
    p.series.push_back(std::move(truth));
    f.panels.push_back(std::move(p));
  }
  return writePlotPng(f, path, error);
}

bool plotSeries(const std::string& path, const std::string& title, const std::string& x_label,
                const std::string& y_label, std::span<const Series> series, std::string* error) {
  Figure f;
  f.title = title;
  f.x_label = x_label;
  Panel p;
  p.y_label = y_label;
  p.series.assign(series.begin(), series.end());
  f.panels.push_back(std::move(p));
  f.panel_height_px = 480;
  return writePlotPng(f, path, error);
}

bool plotPointCloudProjections(const std::string& path, const std::string& title, std::span<const PointCloud> clouds,
                               double radius_uT, std::size_t max_points, std::string* error) {
  static constexpr std::array<std::array<int, 2>, 3> kAxes{{{0, 1}, {1, 2}, {2, 0}}};
  static constexpr std::array<const char*, 3> kName{"x", "y", "z"};
  std::vector<Figure> cells;
  for (const PointCloud& cloud : clouds) {
    // one symmetric range per row, so the three projections share a scale and the circle fits
    double extent = radius_uT;
    for (const auto& p : cloud.points_uT)
      if (p.allFinite()) extent = std::max(extent, p.cwiseAbs().maxCoeff());
    extent *= 1.08;
    const std::size_t step = std::max<std::size_t>(1, (cloud.points_uT.size() + max_points - 1) / std::max<std::size_t>(max_points, 1));
    for (const auto& [a, b] : kAxes) {
      Series dots;
      dots.style = SeriesStyle::kMarkers;
      dots.marker_radius_px = 1;
      dots.color = seriesColor(0);
      for (std::size_t k = 0; k < cloud.points_uT.size(); k += step) {
        dots.x.push_back(cloud.points_uT[k](a));
        dots.y.push_back(cloud.points_uT[k](b));
      }
      Series circle;
      circle.color = kTruthColor;
      circle.line_width_px = 1;
      for (int i = 0; i <= 180; ++i) {
        const double angle = 2.0 * kPi * i / 180.0;
        circle.x.push_back(radius_uT * std::cos(angle));
        circle.y.push_back(radius_uT * std::sin(angle));
      }
      Figure f;
      f.x_label = std::string(kName[static_cast<std::size_t>(a)]) + " (uT)";
      f.x_min = -extent;
      f.x_max = extent;
      // square plot area: width minus the margins (96 + 24 px) = panel height minus its pads (28 + 30 px)
      f.width_px = 420;
      f.panel_height_px = 358;
      Panel p;
      p.title = cloud.name + ", " + kName[static_cast<std::size_t>(a)] + kName[static_cast<std::size_t>(b)];
      p.y_label = std::string(kName[static_cast<std::size_t>(b)]) + " (uT)";
      p.y_min = -extent;
      p.y_max = extent;
      p.series = {std::move(dots), std::move(circle)};
      f.panels.push_back(std::move(p));
      cells.push_back(std::move(f));
    }
  }
  return writeFigureGridPng(cells, 3, title, path, error);
}

}  // namespace imubench::eval

#include "imubench/app/run_figures.hpp"

#include <cmath>
#include <memory>
#include <string>

#include "imubench/eval/disturbance_metrics.hpp"
#include "imubench/eval/figures.hpp"

namespace imubench::app {
namespace {

/// One panel per axis: the gyro-bias estimate (deg/s) of every estimator that exposes
/// gyro_bias_{x,y,z}_radps next to the true total bias b_g_B. No panels if none does.
eval::Figure gyroBiasFigure(const std::vector<EstimatorResult>& results, const std::vector<double>& t,
                            const std::vector<Eigen::Vector3d>& b_g_B_true) {
  eval::Figure figure;
  figure.title = "Gyro bias estimate against the true bias";
  figure.x_label = "time (s)";
  const char* axes[] = {"x", "y", "z"};
  for (Eigen::Index i = 0; i < 3; ++i) {
    const std::string axis = axes[i];
    std::vector<eval::Series> series = channelSeries(results, t, "gyro_bias_" + axis + "_radps", "b^_g," + axis);
    if (series.empty()) return {};
    for (auto& s : series) {
      for (double& y : s.y) y *= kRadToDeg;
    }
    std::vector<double> truth_dps(b_g_B_true.size());
    for (std::size_t k = 0; k < truth_dps.size(); ++k) truth_dps[k] = b_g_B_true[k](i) * kRadToDeg;
    series.push_back(lineSeries("true b_g," + axis, t, std::move(truth_dps)));
    figure.panels.push_back(
        eval::Panel{"", "b_g," + axis + " (deg/s)", std::move(series), std::nullopt, std::nullopt, 0.05});
  }
  return figure;
}

/// Signed (wrapped to +-180 deg), so the sense of a drift shows, e.g. the bias tracker learning a
/// turntable's rate.
eval::Figure signedHeadingErrorFigure(const std::vector<EstimatorResult>& results, const std::vector<double>& t) {
  eval::Figure figure;
  figure.title = "Signed heading error";
  figure.x_label = "time (s)";
  figure.panels = {eval::Panel{"", "heading error (deg)", {}, std::nullopt, std::nullopt, 1.0}};
  for (const auto& r : results) {
    figure.panels[0].series.push_back(lineSeries(r.spec.name, t, r.heading_error_signed_rad, kRadToDeg));
  }
  return figure;
}

/// Heading error of every estimator (log axis, 0.01 to 200 deg: a drifting six-axis filter and a
/// 0.1 deg error both show), the disturbance windows as bars at height i + 1, and xi_m with its
/// 0.5 threshold.
eval::Figure disturbanceFigure(const std::vector<EstimatorResult>& results, const RunColumns& columns,
                               const std::vector<sim::MagDisturbance>& disturbances) {
  const std::vector<double>& t = columns.t_s;
  eval::Figure figure;
  figure.title = "Heading error under magnetic disturbance";
  figure.x_label = "time (s)";
  // floor at 0.01 deg: the error's zero crossings would stretch a log axis to 1e-6
  eval::Panel heading;
  heading.y_label = "heading error (deg)";
  heading.y_min = 0.01;
  heading.y_max = 200.0;
  heading.y_log = true;
  for (const auto& r : results) heading.series.push_back(lineSeries(r.spec.name, t, r.heading_error_rad, kRadToDeg));
  eval::Panel windows;
  windows.y_label = "window (#)";
  windows.y_min = 0.0;
  windows.y_max = static_cast<double>(disturbances.size()) + 1.0;
  for (std::size_t i = 0; i < disturbances.size(); ++i) {
    std::vector<double> y(columns.disturbance.size(), std::nan(""));
    for (std::size_t k = 0; k < y.size(); ++k) {
      if ((columns.disturbance[k] >> i) & 1u) y[k] = static_cast<double>(i + 1);
    }
    eval::Series bar = lineSeries(std::to_string(i + 1) + ": " + sim::typeName(disturbances[i]), t, std::move(y));
    bar.line_width_px = 6;
    windows.series.push_back(std::move(bar));
  }
  figure.panels = {std::move(heading), std::move(windows)};
  std::vector<eval::Series> xi = channelSeries(results, t, "xi_m", "xi_m");
  if (!xi.empty()) {
    xi.push_back(lineSeries("threshold 0.5", t, std::vector<double>(t.size(), eval::kXiThreshold)));
    eval::Panel trust;
    trust.y_label = "xi_m (-)";
    trust.series = std::move(xi);
    trust.y_min = 0.0;
    trust.y_max = 1.05;
    figure.panels.push_back(std::move(trust));
  }
  return figure;
}

}  // namespace

void addRunFigures(const Scenario& scenario, const RunColumns& columns, const std::vector<EstimatorResult>& results,
                   const EllipsoidBaseline& ellipsoid, FigureJobs& figures) {
  const std::vector<double>& t = columns.t_s;
  // shared by the Euler jobs, so 8 estimators do not copy the truth 8 times
  const auto truth_euler = std::make_shared<const std::array<eval::Series, 3>>(columns.truth_euler_deg);

  std::vector<std::string> names;
  std::vector<eval::StopDeviation> deviations;
  for (const auto& r : results) {
    names.push_back(r.spec.name);
    deviations.push_back(r.stops);
  }
  figures.add("heading_deviation.png", [names, deviations](const std::string& path, std::string* error) {
    return eval::plotHeadingDeviation(path, names, deviations, error);
  });
  for (const auto& r : results) {
    // a streamed run reduced the estimate's angles as it stepped; a result held whole reduces them here
    std::array<eval::Series, 3> euler = r.q_WB.empty() ? r.euler_deg : eval::eulerSeries(t, r.q_WB);
    figures.add("euler_" + r.spec.name + ".png", [truth_euler, euler = std::move(euler), name = r.spec.name](
                                                       const std::string& path, std::string* error) {
      return eval::plotEuler(path, *truth_euler, euler, name, error);
    });
  }
  figures.add("heading_error.png", signedHeadingErrorFigure(results, t));

  std::vector<eval::Series> field = channelSeries(results, t, "field_norm_uT", "|h^|");
  if (!field.empty()) {
    field.push_back(
        lineSeries("Earth field M", t, std::vector<double>(t.size(), scenario.environment.field_magnitude_uT)));
    figures.add("field_norm.png", [field](const std::string& path, std::string* error) {
      return eval::plotSeries(path, "Calibrated field norm |h^| of the EKF", "time (s)", "|h^| (uT)", field, error);
    });
  }

  eval::Figure direction;
  direction.title = "Calibrated field direction error against truth";
  direction.x_label = "time (s)";
  direction.panels = {eval::Panel{"", "direction error (deg)", {}, std::nullopt, std::nullopt, 1.0, true}};
  for (const auto& r : results) {
    if (r.calibration) direction.panels[0].series.push_back(lineSeries(r.spec.name, t, r.calibration->direction_error_deg));
  }
  if (ellipsoid.calibration) {
    direction.panels[0].series.push_back(lineSeries(
        "ellipsoid fit (" + eval::calibrationWindowText(scenario.calibration_window) + ")", t,
        ellipsoid.calibration->direction_error_deg));
  }
  if (!direction.panels[0].series.empty()) figures.add("field_direction_error.png", std::move(direction));

  // one panel per trust function: both live in [0, 1] and would hide each other in one
  eval::Figure trust;
  trust.title = "Trust functions of the accelerometer (eq. 9) and magnetometer (eq. 11)";
  trust.x_label = "time (s)";
  trust.panels = {eval::Panel{"", "xi_a (-)", channelSeries(results, t, "xi_a", "xi_a"), 0.0, 1.05},
                  eval::Panel{"", "xi_m (-)", channelSeries(results, t, "xi_m", "xi_m"), 0.0, 1.05}};
  if (!trust.panels[0].series.empty()) figures.add("trust.png", std::move(trust));

  eval::Figure gyro_bias = gyroBiasFigure(results, t, columns.sensor.gyro_bias_B);
  if (!gyro_bias.panels.empty()) figures.add("gyro_bias.png", std::move(gyro_bias));

  if (!scenario.disturbances.empty()) {
    figures.add("disturbance.png", disturbanceFigure(results, columns, scenario.disturbances));
  }
}

}  // namespace imubench::app

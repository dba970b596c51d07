#include "imubench/core/format.hpp"
#include "imubench/app/calibration_figures.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>

#include "imubench/eval/figures.hpp"
#include "imubench/eval/plot.hpp"

namespace imubench::app {
namespace {

/// The final V^, W^ of an estimator that exposes them (tracked as it stepped, or its hard_iron_*_uT
/// and soft_iron_rc channels).
eval::MagCalibration finalCalibration(const EstimatorResult& r) {
  if (r.tracked_calibration) return r.tracked_calibration->final_estimate;  // a streamed run
  eval::MagCalibration c;
  const char* axes[] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    c.V_uT(i) = r.channel(std::string("hard_iron_") + axes[i] + "_uT").back();
    for (int j = 0; j < 3; ++j) c.W(i, j) = r.channel("soft_iron_" + std::to_string(i) + std::to_string(j)).back();
  }
  return c;
}

/// One data set of figs. 6 and 7: the readings raw (no calibration) or through a calibration.
struct FieldSet {
  std::string name;
  std::optional<eval::MagCalibration> calibration;

  /// |h| of every reading, raw or corrected h = W^-1 (m - V) (uT).
  std::vector<double> norms(const std::vector<Eigen::Vector3d>& m_uT) const {
    std::vector<double> r(m_uT.size());
    if (!calibration) {
      for (std::size_t k = 0; k < m_uT.size(); ++k) r[k] = m_uT[k].norm();
      return r;
    }
    const auto lu = calibration->W.partialPivLu();
    for (std::size_t k = 0; k < m_uT.size(); ++k) r[k] = lu.solve(m_uT[k] - calibration->V_uT).norm();
    return r;
  }

  /// The readings the point-cloud figure draws (every step-th of at most max_points), raw or corrected.
  eval::PointCloud cloud(const std::vector<Eigen::Vector3d>& m_uT, std::size_t max_points) const {
    eval::PointCloud c{name, {}};
    const std::size_t step = std::max<std::size_t>(1, (m_uT.size() + max_points - 1) / max_points);
    const auto lu = calibration ? calibration->W.partialPivLu() : Eigen::PartialPivLU<Eigen::Matrix3d>();
    for (std::size_t k = 0; k < m_uT.size(); k += step) {
      c.points_uT.push_back(calibration ? Eigen::Vector3d(lu.solve(m_uT[k] - calibration->V_uT)) : m_uT[k]);
    }
    return c;
  }
};

/// Points drawn per cloud of the point-cloud figure.
constexpr std::size_t kCloudPoints = 2000;

}  // namespace

void addCalibrationFigures(const Scenario& scenario, const RunColumns& columns,
                           const std::vector<EstimatorResult>& results, const EllipsoidBaseline& ellipsoid,
                           FigureJobs& figures) {
  const auto ekf = std::find_if(results.begin(), results.end(), [](const auto& r) { return r.calibration.has_value(); });
  const bool fit = ellipsoid.calibration.has_value();
  if (ekf == results.end() && !fit) return;
  const double M = scenario.environment.field_magnitude_uT;
  const std::vector<double>& t = columns.t_s;
  const std::vector<Eigen::Vector3d>& m_uT = columns.m_B_uT;

  // the three data sets of figs. 6 and 7, drawn from the readings as each figure is built (not
  // kept as whole clouds: three vectors a sample for the life of the figure jobs)
  std::vector<FieldSet> sets{{"raw", std::nullopt}};
  if (fit) sets.push_back({"ellipsoid fit", eval::MagCalibration{ellipsoid.fit.correction.inverse(), ellipsoid.fit.hard_iron_uT}});
  if (ekf != results.end()) sets.push_back({ekf->spec.name + " (final)", finalCalibration(*ekf)});
  std::vector<eval::PointCloud> clouds;
  for (const FieldSet& set : sets) clouds.push_back(set.cloud(m_uT, kCloudPoints));
  figures.add("calibration_point_clouds.png", [clouds = std::move(clouds), M](const std::string& path, std::string* error) {
    return eval::plotPointCloudProjections(path, "Magnetometer readings: raw and calibrated, with the ideal circle |h| = M",
                                           clouds, M, kCloudPoints, error);
  });

  eval::Figure distance;
  distance.title = "Distance from the ideal sphere, |h^| - M";
  distance.x_label = "time (s)";
  for (const FieldSet& set : sets) {
    std::vector<double> d = set.norms(m_uT);
    for (double& r : d) r -= M;
    eval::Panel p;
    p.y_label = set.name + " (uT)";
    p.series = {lineSeries(set.name, t, std::move(d))};
    p.min_y_span = 1.0;
    distance.panels.push_back(std::move(p));
  }
  distance.panel_height_px = 240;
  figures.add("calibration_sphere_distance.png", std::move(distance));

  if (ekf == results.end()) return;
  const eval::CalibrationScore& score = *ekf->calibration;

  // fig. 8: the first seconds of the calibration window
  const eval::PaperConvergence& pc = score.paper_convergence;
  const std::vector<double> norm = ekf->channel("field_norm_uT");
  if (!norm.empty() && pc.start < t.size()) {
    const double t_start = t[pc.start];
    const double t_end = std::min(t.back(), t_start + 5.0);
    std::vector<double> tw, h_online, h_wv;
    const std::vector<double> final_norm = sets.back().norms(m_uT);
    for (std::size_t k = pc.start > 50 ? pc.start - 50 : 0; k < t.size() && t[k] <= t_end; ++k) {
      tw.push_back(t[k]);
      h_online.push_back(norm[k] > 0.0 ? norm[k] : std::nan(""));
      h_wv.push_back(final_norm[k]);
    }
    eval::Panel p;
    p.y_label = "|h| (uT)";
    p.series = {lineSeries("|h^| online (" + ekf->spec.name + ")", tw, h_online), lineSeries("|h_wv|, final estimate", tw, h_wv),
                lineSeries("level " + formatNumber("%.2f", pc.level_uT) + " uT", std::vector<double>{tw.front(), tw.back()},
                       std::vector<double>{pc.level_uT, pc.level_uT})};
    eval::Figure f;
    f.v_lines.push_back({t_start, "calibration starts"});
    if (std::isfinite(pc.samples)) {
      const double t_count = t[pc.start + static_cast<std::size_t>(pc.samples) - 1];
      f.v_lines.push_back({t_count, "count " + formatNumber("%.0f", pc.samples), eval::Rgb{214, 39, 40}});
    }
    f.title = "Convergence of |h^| to |h_wv| after calibration starts (the paper's fig. 8)";
    f.x_label = "time (s)";
    f.panels.push_back(std::move(p));
    f.panel_height_px = 420;
    figures.add("calibration_convergence.png", std::move(f));
  }

  // the direction error next to the observability that explains it
  const std::vector<double> observability = ekf->channel("observability_rad");
  if (!observability.empty()) {
    eval::Panel error_panel;
    error_panel.y_label = "direction error (deg)";
    error_panel.series = {lineSeries(ekf->spec.name, t, score.direction_error_deg)};
    error_panel.y_log = true;
    if (fit) error_panel.series.push_back(lineSeries("ellipsoid fit", t, ellipsoid.calibration->direction_error_deg));
    eval::Panel obs_panel;
    obs_panel.y_label = "observability (rad)";
    obs_panel.series = {lineSeries(ekf->spec.name, t, observability)};
    obs_panel.y_log = true;
    eval::Figure f;
    if (std::isfinite(score.hard_iron_step.time_s)) f.v_lines.push_back({score.hard_iron_step.time_s, "hard-iron step"});
    f.title = "Field direction error and the EKF's observability (smallest eigenvalue of the direction information)";
    f.x_label = "time (s)";
    f.panels = {std::move(error_panel), std::move(obs_panel)};
    figures.add("calibration_observability.png", std::move(f));
  }
}

}  // namespace imubench::app

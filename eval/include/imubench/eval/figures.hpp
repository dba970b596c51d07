#pragma once
// The report's figures, drawn with plot.hpp. Each returns false and sets *error on failure.

#include <Eigen/Geometry>
#include <array>
#include <span>
#include <string>
#include <vector>

#include "imubench/eval/plot.hpp"
#include "imubench/eval/stop_deviation.hpp"

namespace imubench::eval {

/// Like the paper's figs. 11-12: heading deviation at each stop (deg) against the stop's mid time
/// (min), one series per estimator. names[i] labels deviations[i]; the sizes must match.
bool plotHeadingDeviation(const std::string& path, std::span<const std::string> names,
                          std::span<const StopDeviation> deviations, std::string* error = nullptr);

/// Like the paper's fig. 9: ZYX roll, pitch and yaw (deg) of the estimate and the truth against
/// time (s), three panels. Yaw lines break where they wrap at +-180 deg.
bool plotEuler(const std::string& path, std::span<const double> t_s, std::span<const Eigen::Quaterniond> q_true,
               std::span<const Eigen::Quaterniond> q_est, const std::string& estimator_name,
               std::string* error = nullptr);

/// ZYX roll, pitch and yaw (deg) of q_WB against time (s), one series each as plotEuler draws them:
/// broken where they wrap at +-180 deg, decimated (decimateForPlot), unnamed and unstyled.
std::array<Series, 3> eulerSeries(std::span<const double> t_s, std::span<const Eigen::Quaterniond> q_WB);

/// plotEuler with the truth's eulerSeries() given, so that many estimates share one.
bool plotEuler(const std::string& path, const std::array<Series, 3>& truth_deg, std::span<const double> t_s,
               std::span<const Eigen::Quaterniond> q_est, const std::string& estimator_name,
               std::string* error = nullptr);

/// plotEuler with the estimate's eulerSeries() given too, e.g. reduced online (EulerReducer).
bool plotEuler(const std::string& path, const std::array<Series, 3>& truth_deg, std::array<Series, 3> est_deg,
               const std::string& estimator_name, std::string* error = nullptr);

/// One panel of arbitrary series (e.g. |h^| of the EKF, or xi_a and xi_m, over time).
bool plotSeries(const std::string& path, const std::string& title, const std::string& x_label,
                const std::string& y_label, std::span<const Series> series, std::string* error = nullptr);

/// One data set of a point-cloud figure: 3-D field vectors (uT) and its name.
struct PointCloud {
  std::string name;
  std::vector<Eigen::Vector3d> points_uT;
};

/// Like the paper's fig. 6: one row per cloud, three orthogonal projections (xy, yz, zx) each with
/// the ideal circle of radius_uT about the origin, equal scales on both axes. Clouds of more than
/// max_points points are thinned to every k-th point.
bool plotPointCloudProjections(const std::string& path, const std::string& title, std::span<const PointCloud> clouds,
                               double radius_uT, std::size_t max_points = 2000, std::string* error = nullptr);

}  // namespace imubench::eval

#include "imubench/app/calibration_tracker.hpp"

#include <algorithm>
#include <string>
#include <utility>

namespace imubench::app {

std::optional<CalibrationTracker> CalibrationTracker::of(std::span<const std::string_view> row_names,
                                                         const RunColumns& columns, std::size_t expected_samples) {
  if (!columns.needs.mag) return std::nullopt;  // no true field to score against
  std::array<std::size_t, 12> at{};
  for (std::size_t i = 0; i < at.size(); ++i) {
    const auto found = std::find(row_names.begin(), row_names.end(), calibrationChannels()[i]);
    if (found == row_names.end()) return std::nullopt;
    at[i] = static_cast<std::size_t>(found - row_names.begin());
  }
  return CalibrationTracker(at, columns, expected_samples);
}

CalibrationTracker::CalibrationTracker(const std::array<std::size_t, 12>& columns, const RunColumns& truth,
                                       std::size_t expected_samples)
    : columns_(columns), truth_(&truth), truth_calibration_(effectiveMagCalibration(truth.sensor)) {
  track_.direction_error_deg.reserve(expected_samples);
}

void CalibrationTracker::add(std::span<const double> row) {
  const std::size_t k = track_.direction_error_deg.size();
  track_.final_estimate = eval::CalibrationRows(row, row.size(), columns_)[0];
  // the V in effect at sample k: the sensor's constant until it first changes (RunColumns::sensor)
  const auto& V_series = truth_->sensor.hard_iron_V_series_uT;
  if (!V_series.empty()) truth_calibration_.V_uT = V_series[k];
  track_.direction_error_deg.push_back(
      eval::fieldDirectionErrorDeg(track_.final_estimate, truth_calibration_, truth_->h_B_uT[k]));
}

void CalibrationTracker::finishInto(EstimatorResult& r) { r.tracked_calibration = std::move(track_); }

}  // namespace imubench::app

#pragma once
// The calibration an estimator exposes (its V^ and W^ channels), scored as it steps: the direction
// error against the truth at each sample and the last estimate, all that the calibration scores
// read of V^ and W^. A streamed run holds this (8 bytes a sample) instead of the twelve channels
// (96 bytes a sample).

#include <array>
#include <cstddef>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "imubench/app/run.hpp"
#include "imubench/app/run_columns.hpp"
#include "imubench/eval/calibration_metrics.hpp"

namespace imubench::app {

class CalibrationTracker {
 public:
  /// A tracker for an estimator whose diagnostic rows have the channels row_names, against the
  /// truth of columns (with needs.mag; sample k of the tracker is sample k of the columns, appended
  /// before it is added); nullopt if the estimator does not expose V^ and W^ or the columns hold no
  /// true field.
  static std::optional<CalibrationTracker> of(std::span<const std::string_view> row_names, const RunColumns& columns,
                                              std::size_t expected_samples);

  /// The estimator's whole diagnostic row after the next sample.
  void add(std::span<const double> row);
  /// Moves the direction errors and the last estimate into r.tracked_calibration; call once, at the end.
  void finishInto(EstimatorResult& r);

 private:
  CalibrationTracker(const std::array<std::size_t, 12>& columns, const RunColumns& truth, std::size_t expected_samples);

  std::array<std::size_t, 12> columns_;  // V^ then W^ row-major, in the row
  const RunColumns* truth_;
  eval::MagCalibration truth_calibration_;  // W R_mis and the constant V; V per sample once it changes
  TrackedCalibration track_;
};

}  // namespace imubench::app

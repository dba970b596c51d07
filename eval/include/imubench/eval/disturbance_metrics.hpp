#pragma once
// Scores under magnetic disturbance (evaluation.md, "Under magnetic disturbance"), per labelled
// window [start_s, end_s] of sim/mag_disturbance.hpp, from the per-sample absolute heading error
// 2 atan(|z/w|) of the error quaternion (attitude_error.hpp) and, where the estimator has one, its
// field trust xi_m (eq. 11).
//
// Heading, per window i (samples whose label has bit i set):
//   heading_rmse_deg, heading_max_deg            RMS and peak inside the window;
//   heading_rmse_before_deg                      RMS over the kBeforeSpan_s before start_s (context);
//   recovery_heading_rmse_deg, _max_deg          RMS and peak over the recovery span
//                                                (end_s, end_s + kRecoverySpan_s], cut at the next
//                                                window's start and at the end of the run;
//   recovery_time_s                              first time after end_s from which the heading error
//                                                stays below kRecoveryTolerance_deg to the end of the
//                                                recovery span, minus end_s (0: never above it; NaN:
//                                                not back within the span).
// Trust, over the samples where the estimator fuses the field (its mag_calibrated flag, if any;
// before the gate opens xi_m is 0 by construction, which is no alarm):
//   xi_m_detected_fraction                       fraction of window i's samples with xi_m < kXiThreshold;
//   xi_m_detection_delay_s                       first such sample's time minus start_s (NaN: none);
//   xi_m_false_alarm_fraction (per run)          fraction of undisturbed samples (label 0, t >= warmup_s)
//                                                with xi_m < kXiThreshold.
// A NaN heading error makes its RMS and peak NaN (a diverged filter cannot hide).

#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

namespace imubench::eval {

inline constexpr double kRecoverySpan_s = 30.0;        ///< evaluation.md: "the 30 s after it"
inline constexpr double kRecoveryTolerance_deg = 1.0;  ///< evaluation.md: "back under 1 deg"
inline constexpr double kBeforeSpan_s = 5.0;           ///< context span before each window (s)
inline constexpr double kXiThreshold = 0.5;            ///< xi_m below this counts as "disturbance detected"

/// A labelled window, as listed (bit i of the label belongs to windows[i]).
struct TimeWindow {
  double start_s = 0.0;
  double end_s = 0.0;
};

struct DisturbanceWindowScore {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  TimeWindow window;
  std::size_t samples = 0;                 ///< samples labelled with this window
  double heading_rmse_deg = kNaN;          ///< inside the window
  double heading_max_deg = kNaN;
  double heading_rmse_before_deg = kNaN;   ///< over [start_s - kBeforeSpan_s, start_s)
  double recovery_span_s = 0.0;            ///< length of the recovery span actually scored (s)
  double recovery_heading_rmse_deg = kNaN;
  double recovery_heading_max_deg = kNaN;
  double recovery_time_s = kNaN;           ///< see the header; NaN if not back under the tolerance
  double xi_m_detected_fraction = kNaN;    ///< NaN without xi_m or without a fused sample in the window
  double xi_m_detection_delay_s = kNaN;
};

struct DisturbanceScore {
  std::vector<DisturbanceWindowScore> windows;  ///< one per listed window
  bool has_xi_m = false;                        ///< the estimator has a xi_m channel
  double xi_m_false_alarm_fraction = std::numeric_limits<double>::quiet_NaN();
  std::size_t samples_undisturbed = 0;          ///< samples the false-alarm fraction is over
};

/// t_s, label (bitmask per sample) and heading_error_rad (absolute, per sample) of equal length (the
/// shortest rules); xi_m empty = the estimator has none; mag_in_use empty = fused at every sample,
/// else nonzero where the estimator fuses the field. warmup_s counts from the first sample.
DisturbanceScore scoreDisturbances(std::span<const double> t_s, std::span<const std::uint8_t> label,
                                   std::span<const TimeWindow> windows, std::span<const double> heading_error_rad,
                                   std::span<const double> xi_m, std::span<const double> mag_in_use,
                                   double warmup_s);

}  // namespace imubench::eval

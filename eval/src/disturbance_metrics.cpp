#include "imubench/eval/disturbance_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "imubench/core/params.hpp"

namespace imubench::eval {
namespace {

/// RMS and peak of heading errors (deg); NaN in makes both NaN, no sample gives NaN.
struct RmsMax {
  double sum_sq = 0.0;
  double max = 0.0;
  std::size_t n = 0;
  bool nan = false;

  void add(double error_deg) {
    if (std::isnan(error_deg)) nan = true;
    sum_sq += error_deg * error_deg;
    max = std::max(max, error_deg);
    ++n;
  }
  double rms() const { return n == 0 || nan ? DisturbanceWindowScore::kNaN : std::sqrt(sum_sq / double(n)); }
  double peak() const { return n == 0 || nan ? DisturbanceWindowScore::kNaN : max; }
};

}  // namespace

DisturbanceScore scoreDisturbances(std::span<const double> t_s, std::span<const std::uint8_t> label,
                                   std::span<const TimeWindow> windows, std::span<const double> heading_error_rad,
                                   std::span<const double> xi_m, std::span<const double> mag_in_use,
                                   double warmup_s) {
  const std::size_t n = std::min({t_s.size(), label.size(), heading_error_rad.size()});
  DisturbanceScore score;
  score.has_xi_m = !xi_m.empty();
  const auto fused = [&](std::size_t k) { return mag_in_use.empty() || (k < mag_in_use.size() && mag_in_use[k] > 0.5); };
  const auto alarm = [&](std::size_t k) { return k < xi_m.size() && xi_m[k] < kXiThreshold; };
  const auto error_deg = [&](std::size_t k) { return heading_error_rad[k] * kRadToDeg; };

  for (std::size_t i = 0; i < windows.size(); ++i) {
    DisturbanceWindowScore w;
    w.window = windows[i];
    const unsigned bit = i < 8 ? 1u << i : 0u;
    // the recovery span ends 30 s after the window, at the next window's start, or at the run's end
    double next_start_s = std::numeric_limits<double>::infinity();
    for (const auto& other : windows) {
      if (other.start_s > w.window.end_s) next_start_s = std::min(next_start_s, other.start_s);
    }
    RmsMax inside, before, after;
    std::size_t fused_inside = 0, detected = 0;
    std::size_t last_above = n, first_after = n, last_after = n;  // indices in the recovery span
    for (std::size_t k = 0; k < n; ++k) {
      const double t = t_s[k];
      if ((label[k] & bit) != 0) {
        ++w.samples;
        inside.add(error_deg(k));
        if (score.has_xi_m && fused(k)) {
          ++fused_inside;
          if (alarm(k)) {
            if (detected == 0) w.xi_m_detection_delay_s = t - w.window.start_s;
            ++detected;
          }
        }
      } else if (t < w.window.start_s && t >= w.window.start_s - kBeforeSpan_s) {
        before.add(error_deg(k));
      }
      const bool in_span = t > w.window.end_s && t <= w.window.end_s + kRecoverySpan_s && t < next_start_s;
      if (in_span) {
        after.add(error_deg(k));
        if (first_after == n) first_after = k;
        last_after = k;
        if (!(error_deg(k) < kRecoveryTolerance_deg)) last_above = k;
      }
    }
    w.heading_rmse_deg = inside.rms();
    w.heading_max_deg = inside.peak();
    w.heading_rmse_before_deg = before.rms();
    w.recovery_heading_rmse_deg = after.rms();
    w.recovery_heading_max_deg = after.peak();
    if (first_after != n) {
      w.recovery_span_s = t_s[last_after] - w.window.end_s;
      if (last_above == n) {
        w.recovery_time_s = 0.0;
      } else if (last_above != last_after) {
        w.recovery_time_s = t_s[last_above + 1] - w.window.end_s;
      }
    }
    if (fused_inside > 0) w.xi_m_detected_fraction = double(detected) / double(fused_inside);
    score.windows.push_back(w);
  }

  if (score.has_xi_m && n > 0) {
    std::size_t alarms = 0;
    for (std::size_t k = 0; k < n; ++k) {
      if (label[k] != 0 || t_s[k] - t_s[0] < warmup_s || !fused(k)) continue;
      ++score.samples_undisturbed;
      alarms += alarm(k) ? 1 : 0;
    }
    if (score.samples_undisturbed > 0) {
      score.xi_m_false_alarm_fraction = double(alarms) / double(score.samples_undisturbed);
    }
  }
  return score;
}

}  // namespace imubench::eval

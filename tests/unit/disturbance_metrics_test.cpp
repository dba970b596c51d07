// Scores under magnetic disturbance (eval/disturbance_metrics.hpp) on hand-made series whose
// answers are worked out by hand: 1 Hz samples, one or two windows, step-shaped heading errors.

#include "imubench/eval/disturbance_metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "imubench/core/params.hpp"

namespace imubench::eval {
namespace {

/// t = 0, 1, ..., 100 s; heading error 0.5 deg, 3 deg inside [40, 50], 2 deg at 51..55 s.
struct Series {
  std::vector<double> t, heading_rad, xi, in_use;
  std::vector<std::uint8_t> label;

  Series() {
    for (int k = 0; k <= 100; ++k) {
      const double tk = k;
      t.push_back(tk);
      const bool inside = k >= 40 && k <= 50;
      label.push_back(inside ? 1 : 0);
      double e = 0.5;
      if (inside) e = 3.0;
      if (k >= 51 && k <= 55) e = 2.0;
      heading_rad.push_back(e * kDegToRad);
      // xi_m: 0 before the gate opens (t < 5), trusted outside, two false alarms; in the window
      // trusted at 40 and 41 s, then below 0.5
      in_use.push_back(k >= 5 ? 1.0 : 0.0);
      double x = k < 5 ? 0.0 : 1.0;
      if (k == 10 || k == 90) x = 0.2;
      if (inside) x = k <= 41 ? 0.9 : 0.3;
      xi.push_back(x);
    }
  }
};

const std::vector<TimeWindow> kOneWindow = {{40.0, 50.0}};

TEST(DisturbanceMetrics, HeadingInsideBeforeAndAfterTheWindow) {
  const Series s;
  const DisturbanceScore score = scoreDisturbances(s.t, s.label, kOneWindow, s.heading_rad, s.xi, s.in_use, 0.0);
  ASSERT_EQ(score.windows.size(), 1u);
  const DisturbanceWindowScore& w = score.windows[0];
  EXPECT_EQ(w.samples, 11u);  // 40..50 s, both ends
  EXPECT_NEAR(w.heading_rmse_deg, 3.0, 1e-12);
  EXPECT_NEAR(w.heading_max_deg, 3.0, 1e-12);
  EXPECT_NEAR(w.heading_rmse_before_deg, 0.5, 1e-12);  // 35..39 s
  // recovery span (50, 80]: 5 samples at 2 deg, 25 at 0.5 deg
  EXPECT_NEAR(w.recovery_span_s, 30.0, 1e-12);
  EXPECT_NEAR(w.recovery_heading_rmse_deg, std::sqrt((5 * 4.0 + 25 * 0.25) / 30.0), 1e-12);
  EXPECT_NEAR(w.recovery_heading_max_deg, 2.0, 1e-12);
  // last sample at or above 1 deg: 55 s; below from 56 s on
  EXPECT_NEAR(w.recovery_time_s, 6.0, 1e-12);
}

TEST(DisturbanceMetrics, DetectionAndFalseAlarmsOfXiM) {
  const Series s;
  const DisturbanceScore score = scoreDisturbances(s.t, s.label, kOneWindow, s.heading_rad, s.xi, s.in_use, 0.0);
  EXPECT_TRUE(score.has_xi_m);
  const DisturbanceWindowScore& w = score.windows[0];
  EXPECT_NEAR(w.xi_m_detected_fraction, 9.0 / 11.0, 1e-12);  // 42..50 s of 40..50 s
  EXPECT_NEAR(w.xi_m_detection_delay_s, 2.0, 1e-12);
  // undisturbed and fused: 5..39 s (35) and 51..100 s (50); alarms at 10 and 90 s. The zeros before
  // the gate opens (0..4 s) are not alarms.
  EXPECT_EQ(score.samples_undisturbed, 85u);
  EXPECT_NEAR(score.xi_m_false_alarm_fraction, 2.0 / 85.0, 1e-12);
  // a warm-up of 20 s drops 5..19 s and the alarm at 10 s
  const DisturbanceScore late = scoreDisturbances(s.t, s.label, kOneWindow, s.heading_rad, s.xi, s.in_use, 20.0);
  EXPECT_EQ(late.samples_undisturbed, 70u);
  EXPECT_NEAR(late.xi_m_false_alarm_fraction, 1.0 / 70.0, 1e-12);
}

TEST(DisturbanceMetrics, RecoverySpanStopsAtTheNextWindow) {
  Series s;
  for (std::size_t k = 60; k <= 70; ++k) s.label[k] |= 2;
  const std::vector<TimeWindow> windows = {{40.0, 50.0}, {60.0, 70.0}};
  const DisturbanceScore score = scoreDisturbances(s.t, s.label, windows, s.heading_rad, {}, {}, 0.0);
  ASSERT_EQ(score.windows.size(), 2u);
  // window 1: 51..59 s, 5 at 2 deg, 4 at 0.5 deg
  EXPECT_NEAR(score.windows[0].recovery_span_s, 9.0, 1e-12);
  EXPECT_NEAR(score.windows[0].recovery_heading_rmse_deg, std::sqrt((5 * 4.0 + 4 * 0.25) / 9.0), 1e-12);
  // window 2: all at 0.5 deg inside and after (71..100 s, the run ends at 100 s): recovered at once
  EXPECT_EQ(score.windows[1].samples, 11u);
  EXPECT_NEAR(score.windows[1].heading_rmse_deg, 0.5, 1e-12);
  EXPECT_NEAR(score.windows[1].recovery_span_s, 30.0, 1e-12);
  EXPECT_EQ(score.windows[1].recovery_time_s, 0.0);
  // no xi_m channel: heading figures only
  EXPECT_FALSE(score.has_xi_m);
  EXPECT_TRUE(std::isnan(score.windows[0].xi_m_detected_fraction));
  EXPECT_TRUE(std::isnan(score.windows[0].xi_m_detection_delay_s));
  EXPECT_TRUE(std::isnan(score.xi_m_false_alarm_fraction));
}

TEST(DisturbanceMetrics, NotBackUnderOneDegreeIsNaNAndNeverDetectedHasNoDelay) {
  Series s;
  for (std::size_t k = 51; k <= 100; ++k) s.heading_rad[k] = 1.5 * kDegToRad;
  for (std::size_t k = 40; k <= 50; ++k) s.xi[k] = 0.6;
  const DisturbanceScore score = scoreDisturbances(s.t, s.label, kOneWindow, s.heading_rad, s.xi, s.in_use, 0.0);
  EXPECT_TRUE(std::isnan(score.windows[0].recovery_time_s));
  EXPECT_EQ(score.windows[0].xi_m_detected_fraction, 0.0);
  EXPECT_TRUE(std::isnan(score.windows[0].xi_m_detection_delay_s));
}

TEST(DisturbanceMetrics, NaNHeadingErrorInsideMakesTheWindowFiguresNaN) {
  Series s;
  s.heading_rad[45] = std::nan("");
  const DisturbanceScore score = scoreDisturbances(s.t, s.label, kOneWindow, s.heading_rad, {}, {}, 0.0);
  EXPECT_TRUE(std::isnan(score.windows[0].heading_rmse_deg));
  EXPECT_TRUE(std::isnan(score.windows[0].heading_max_deg));
  EXPECT_NEAR(score.windows[0].recovery_heading_max_deg, 2.0, 1e-12);  // outside the window: unaffected
}

}  // namespace
}  // namespace imubench::eval

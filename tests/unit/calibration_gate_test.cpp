// CalibrationGate: window RMS by hand, opening after stable_time, staying closed while |h| varies,
// latching, the threshold in units of the noise and its floor from a field-direction allowance
// (with the spread-to-direction rule it rests on), the observability and hard-iron requirements,
// and a window in seconds at any rate; the window's blocks visited from the latest back.

#include "imubench/estimator/calibration_gate.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include <Eigen/Geometry>

namespace imubench {
namespace {

CalibrationGateParams gateParams(double window_s, double threshold_sigmas, double stable_s) {
  CalibrationGateParams p;
  p.window_s = window_s;
  p.rms_threshold_sigmas = threshold_sigmas;
  p.stable_time_s = stable_s;
  p.min_observability_rad = 0.0;
  p.max_hard_iron_sigma = 0.0;
  p.direction_allowance_deg = 0.0;  // the noise rule alone
  return p;
}

// the noise sigma_m of these tests: a threshold of 5 sigmas is 0.5 uT
const GateEvidence kEvidence{0.1, 100.0, 0.0};

// alternating 54.5 +- 0.1 uT: window RMS exactly 0.1 uT for an even window
double steadyNorm(int k) { return 54.5 + (k % 2 ? 0.1 : -0.1); }

TEST(TimeBlocks, VisitLatestGoesBackFromTheLatestAcrossTheRingsWrap) {
  // blocks of one reading each, numbered by the reading: before, at and after the ring fills and wraps
  TimeBlocks<double, 4> blocks(0.0);
  for (int n = 1; n <= 11; ++n) {
    ASSERT_TRUE(blocks.add(static_cast<double>(n), 1.0, 1.0));
    std::vector<double> visited;
    blocks.visitLatest([&](const TimeBlocks<double, 4>::Block& b) {
      visited.push_back(b.sum);
      return true;
    });
    ASSERT_EQ(visited.size(), static_cast<std::size_t>(std::min(n, 4))) << n;
    for (std::size_t age = 0; age < visited.size(); ++age) {
      EXPECT_EQ(visited[age], blocks.closed(static_cast<int>(age)).sum) << n;
      EXPECT_EQ(visited[age], static_cast<double>(n) - static_cast<double>(age)) << n;
    }
    // a visit that stops after two blocks sees only those
    int seen = 0;
    blocks.visitLatest([&](const TimeBlocks<double, 4>::Block&) { return ++seen < 2; });
    EXPECT_EQ(seen, std::min(n, 2)) << n;
  }
}

TEST(CalibrationGate, WindowRmsByHand) {
  // at 100 Hz a 0.04 s window holds 4 readings (each its own block)
  CalibrationGate gate(gateParams(0.04, 5.0, 0.0));
  for (double x : {1.0, 2.0, 3.0}) gate.update(x, 0.01, kEvidence);
  EXPECT_EQ(gate.windowRms_uT(), 0.0);  // not full yet
  gate.update(4.0, 0.01, kEvidence);
  gate.update(10.0, 0.01, kEvidence);  // the window is full once a fifth reading no longer fits
  // window 2, 3, 4, 10: mean 4.75
  EXPECT_NEAR(gate.windowRms_uT(), std::sqrt((2.75 * 2.75 + 1.75 * 1.75 + 0.75 * 0.75 + 5.25 * 5.25) / 4.0), 1e-12);
}

TEST(CalibrationGate, OpensOnlyAfterStableTime) {
  CalibrationGate gate(gateParams(0.5, 5.0, 1.0));
  // the window is full after about 0.5 s; the timer then needs 1 s: open near 1.5 s
  for (int k = 0; k < 140; ++k) ASSERT_FALSE(gate.update(steadyNorm(k), 0.01, kEvidence)) << "k = " << k;
  EXPECT_NEAR(gate.windowRms_uT(), 0.1, 1e-9);
  bool open = false;
  for (int k = 140; k < 165; ++k) open = gate.update(steadyNorm(k), 0.01, kEvidence);
  EXPECT_TRUE(open);
}

TEST(CalibrationGate, ThresholdIsInUnitsOfTheNoise) {
  // RMS 0.1 uT: steady for sigma_m = 0.1 at 5 sigmas, not at 0.5 sigmas
  for (const double sigmas : {5.0, 0.5}) {
    CalibrationGate gate(gateParams(0.2, sigmas, 0.2));
    bool open = false;
    for (int k = 0; k < 200; ++k) open = gate.update(steadyNorm(k), 0.01, kEvidence);
    EXPECT_EQ(open, sigmas > 1.0) << sigmas;
    EXPECT_NEAR(gate.threshold_uT(0.1, 54.5), 0.1 * sigmas, 1e-15);
  }
}

// Hand-worked: 1 deg in 54.5 uT spreads |h| by 54.5 sin(1 deg) / sqrt 2 = 0.67257 uT RMS; with
// 0.3 uT of noise, sqrt(0.09 + 0.45235) = 0.73644 uT, above the paper's 5/3 x 0.3 = 0.5. With
// 0.65 uT in 45 uT: sqrt(0.4225 + 0.55533^2) = 0.85492, below 5/3 x 0.65 = 1.08333, which stands.
TEST(CalibrationGate, ThresholdIsAtLeastTheSpreadOfTheDirectionAllowance) {
  CalibrationGateParams params = gateParams(1.0, 5.0 / 3.0, 1.0);
  params.direction_allowance_deg = 1.0;
  const CalibrationGate gate(params);
  EXPECT_NEAR(gate.threshold_uT(0.3, 54.5), 0.73644, 1e-5);
  EXPECT_NEAR(gate.threshold_uT(0.65, 45.0), 1.08333, 1e-5);
  params.direction_allowance_deg = 0.0;
  EXPECT_NEAR(CalibrationGate(params).threshold_uT(0.3, 54.5), 0.5, 1e-15);
}

// The rule behind the allowance: a residual e left in the calibrated field, as the body turns the
// field through every direction, spreads |h^| by an RMS of |h| theta / sqrt 2, theta the RMS angle
// by which it turns the field (to first order in |e| / |h|).
TEST(CalibrationGate, NormSpreadOverRootTwoFieldIsTheDirectionError) {
  const double field_uT = 50.0;
  const Eigen::Vector3d e_uT(0.7, -0.9, 0.4);  // 1.21 uT
  const int n = 20000;  // field directions on a Fibonacci sphere
  double sum = 0.0, sum_sq = 0.0, angle_sq = 0.0;
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / n;
    const double phi = i * std::numbers::pi * (3.0 - std::sqrt(5.0));
    const Eigen::Vector3d h = field_uT * Eigen::Vector3d(std::sqrt(1 - z * z) * std::cos(phi), std::sqrt(1 - z * z) * std::sin(phi), z);
    const Eigen::Vector3d h_hat = h + e_uT;
    sum += h_hat.norm();
    sum_sq += h_hat.squaredNorm();
    const double angle = std::atan2(h.cross(h_hat).norm(), h.dot(h_hat));
    angle_sq += angle * angle;
  }
  const double spread_uT = std::sqrt(sum_sq / n - (sum / n) * (sum / n));
  const double theta_rad = std::sqrt(angle_sq / n);
  EXPECT_NEAR(spread_uT, e_uT.norm() / std::sqrt(3.0), 0.01 * spread_uT);
  EXPECT_NEAR(spread_uT, field_uT * theta_rad / std::sqrt(2.0), 0.01 * spread_uT);
}

// |h| alternating 54.5 +- 0.6 uT (RMS 0.6) with 0.3 uT of noise: too much for the paper's 0.5 uT,
// within the 0.736 uT of a 1 deg allowance.
TEST(CalibrationGate, AllowanceOpensWhatTheNoiseRuleHoldsClosed) {
  const GateEvidence evidence{0.3, 100.0, 0.0};
  for (const double allowance_deg : {0.0, 1.0}) {
    CalibrationGateParams params = gateParams(0.5, 5.0 / 3.0, 0.5);
    params.direction_allowance_deg = allowance_deg;
    CalibrationGate gate(params);
    bool open = false;
    for (int k = 0; k < 300; ++k) open = gate.update(54.5 + (k % 2 ? 0.6 : -0.6), 0.01, evidence);
    EXPECT_NEAR(gate.windowRms_uT(), 0.6, 1e-9);
    EXPECT_EQ(open, allowance_deg > 0.0) << allowance_deg;
  }
}

TEST(CalibrationGate, StaysClosedWhileNormVaries) {
  CalibrationGate gate(gateParams(0.5, 5.0, 1.0));
  for (int k = 0; k < 2000; ++k) {
    const double t = 0.01 * k;
    ASSERT_FALSE(gate.update(54.5 + 2.0 * std::sin(2.0 * 3.14159265358979 * 0.5 * t), 0.01, kEvidence))
        << "t = " << t;
  }
  EXPECT_GT(gate.windowRms_uT(), 0.5);
}

TEST(CalibrationGate, ShortSteadySpellsDoNotAddUp) {
  CalibrationGate gate(gateParams(0.2, 5.0, 1.0));
  int k = 0;
  for (int spell = 0; spell < 4; ++spell) {
    for (int i = 0; i < 90; ++i, ++k) ASSERT_FALSE(gate.update(steadyNorm(k), 0.01, kEvidence));  // < 1 s steady
    ASSERT_FALSE(gate.update(70.0, 0.01, kEvidence));  // a jump puts the RMS above tau for a whole window
    ++k;
  }
}

TEST(CalibrationGate, LatchedOnceOpenUntilReset) {
  CalibrationGate gate(gateParams(0.2, 5.0, 0.2));
  for (int k = 0; k < 100; ++k) gate.update(steadyNorm(k), 0.01, kEvidence);
  ASSERT_TRUE(gate.calibrated());
  for (int k = 0; k < 100; ++k) EXPECT_TRUE(gate.update(30.0 + k, 0.01, kEvidence));
  gate.reset();
  EXPECT_FALSE(gate.calibrated());
}

TEST(CalibrationGate, MinObservabilityHoldsTheGateClosed) {
  CalibrationGateParams params = gateParams(0.2, 5.0, 0.2);
  params.min_observability_rad = 10.0;
  CalibrationGate gate(params);
  for (int k = 0; k < 200; ++k) ASSERT_FALSE(gate.update(steadyNorm(k), 0.01, {0.1, 5.0, 0.0}));
  bool open = false;
  for (int k = 0; k < 30; ++k) open = gate.update(steadyNorm(k), 0.01, {0.1, 20.0, 0.0});
  EXPECT_TRUE(open);
}

TEST(CalibrationGate, UncertainHardIronHoldsTheGateClosed) {
  CalibrationGateParams params = gateParams(0.2, 5.0, 0.2);
  params.max_hard_iron_sigma = 0.03;  // of 54.5 uT: 1.6 uT
  CalibrationGate gate(params);
  for (int k = 0; k < 200; ++k) ASSERT_FALSE(gate.update(steadyNorm(k), 0.01, {0.1, 100.0, 2.0}));
  bool open = false;
  for (int k = 0; k < 30; ++k) open = gate.update(steadyNorm(k), 0.01, {0.1, 100.0, 1.0});
  EXPECT_TRUE(open);
}

// The same steady field at 100 Hz and 1 kHz: the window and the timer are in seconds, so the
// gate opens at the same time (to a block, window_s / 50).
TEST(CalibrationGate, OpensAtTheSameTimeAtAnyRate) {
  double open_s[2] = {-1.0, -1.0};
  int i = 0;
  for (const double hz : {100.0, 1000.0}) {
    CalibrationGate gate(gateParams(1.0, 5.0, 1.0));
    for (int k = 0; k < static_cast<int>(5 * hz) && open_s[i] < 0.0; ++k) {
      if (gate.update(steadyNorm(k), 1.0 / hz, kEvidence)) open_s[i] = k / hz;
    }
    ++i;
  }
  ASSERT_GT(open_s[0], 0.0);
  EXPECT_NEAR(open_s[1], open_s[0], 1.0 / kGateWindowBlocks + 0.01);
}

}  // namespace
}  // namespace imubench

// CalibrationGate: window RMS by hand, opening after stable_time, staying closed while |h| varies,
// latching, and the optional observability requirement.

#include "imubench/estimator/calibration_gate.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace imubench {
namespace {

CalibrationGateParams gateParams(int window, double threshold_uT, double stable_s) {
  CalibrationGateParams p;
  p.window_samples = window;
  p.rms_threshold_uT = threshold_uT;
  p.stable_time_s = stable_s;
  return p;
}

// alternating 54.5 +- 0.1 uT: window RMS exactly 0.1 uT for an even window
double steadyNorm(int k) { return 54.5 + (k % 2 ? 0.1 : -0.1); }

TEST(CalibrationGate, WindowRmsByHand) {
  CalibrationGate gate(gateParams(4, 0.5, 0.0));
  for (double x : {1.0, 2.0, 3.0}) gate.update(x, 0.01);
  EXPECT_EQ(gate.windowRms_uT(), 0.0);  // not full yet
  gate.update(4.0, 0.01);
  // mean 2.5, deviations 1.5, 0.5, 0.5, 1.5: rms = sqrt(5 / 4)
  EXPECT_NEAR(gate.windowRms_uT(), std::sqrt(1.25), 1e-12);
  gate.update(10.0, 0.01);  // window now 2, 3, 4, 10: mean 4.75
  EXPECT_NEAR(gate.windowRms_uT(), std::sqrt((2.75 * 2.75 + 1.75 * 1.75 + 0.75 * 0.75 + 5.25 * 5.25) / 4.0), 1e-12);
}

TEST(CalibrationGate, OpensOnlyAfterStableTime) {
  CalibrationGate gate(gateParams(50, 0.5, 1.0));
  // the window is full at sample 49; the timer then needs 1 s = 100 samples: open near sample 148
  for (int k = 0; k < 140; ++k) ASSERT_FALSE(gate.update(steadyNorm(k), 0.01)) << "k = " << k;
  EXPECT_NEAR(gate.windowRms_uT(), 0.1, 1e-9);
  bool open = false;
  for (int k = 140; k < 160; ++k) open = gate.update(steadyNorm(k), 0.01);
  EXPECT_TRUE(open);
}

TEST(CalibrationGate, StaysClosedWhileNormVaries) {
  CalibrationGate gate(gateParams(50, 0.5, 1.0));
  for (int k = 0; k < 2000; ++k) {
    const double t = 0.01 * k;
    ASSERT_FALSE(gate.update(54.5 + 2.0 * std::sin(2.0 * 3.14159265358979 * 0.5 * t), 0.01)) << "t = " << t;
  }
  EXPECT_GT(gate.windowRms_uT(), 0.5);
}

TEST(CalibrationGate, ShortSteadySpellsDoNotAddUp) {
  CalibrationGate gate(gateParams(20, 0.5, 1.0));
  int k = 0;
  for (int spell = 0; spell < 4; ++spell) {
    for (int i = 0; i < 90; ++i, ++k) ASSERT_FALSE(gate.update(steadyNorm(k), 0.01));  // < 1 s steady
    ASSERT_FALSE(gate.update(70.0, 0.01));  // a jump puts the RMS above tau for a whole window
    ++k;
  }
}

TEST(CalibrationGate, LatchedOnceOpenUntilReset) {
  CalibrationGate gate(gateParams(20, 0.5, 0.2));
  for (int k = 0; k < 100; ++k) gate.update(steadyNorm(k), 0.01);
  ASSERT_TRUE(gate.calibrated());
  for (int k = 0; k < 100; ++k) EXPECT_TRUE(gate.update(30.0 + k, 0.01));
  gate.reset();
  EXPECT_FALSE(gate.calibrated());
  EXPECT_EQ(gate.state().window_uT.size(), 20u);
}

TEST(CalibrationGate, MinObservabilityHoldsTheGateClosed) {
  CalibrationGateParams params = gateParams(20, 0.5, 0.2);
  params.min_observability = 10.0;
  CalibrationGate gate(params);
  for (int k = 0; k < 200; ++k) ASSERT_FALSE(gate.update(steadyNorm(k), 0.01, 5.0));
  bool open = false;
  for (int k = 0; k < 30; ++k) open = gate.update(steadyNorm(k), 0.01, 20.0);
  EXPECT_TRUE(open);
}

}  // namespace
}  // namespace imubench

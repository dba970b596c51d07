// Calibration metrics (evaluation.md, "Magnetometer calibration") on hand-worked cases.

#include "imubench/eval/calibration_metrics.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <vector>

namespace imubench::eval {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Eigen::Matrix3d rotZ(double angle_rad) { return Eigen::AngleAxisd(angle_rad, Eigen::Vector3d::UnitZ()).matrix(); }

TEST(FieldDirectionError, ARotatedSoftIronEstimateGivesItsAngle) {
  const MagCalibration truth;  // W = I, V = 0
  const MagCalibration estimate{rotZ(10 * kDeg), Eigen::Vector3d::Zero()};
  // W^^-1 h = Rz(-10 deg) h: 10 deg off for a horizontal field, 0 for one along the axis
  EXPECT_NEAR(fieldDirectionErrorRad(estimate, truth, {50, 0, 0}), 10 * kDeg, 1e-12);
  EXPECT_NEAR(fieldDirectionErrorRad(estimate, truth, {0, 0, 50}), 0.0, 1e-12);
}

TEST(FieldDirectionError, AHardIronErrorTiltsTheFieldByItsAngle) {
  const MagCalibration truth{Eigen::Matrix3d::Identity(), {3, 4, 0}};
  // V^ - V = (0, -50 tan 10deg, 0): the corrected field (50, 50 tan 10deg, 0) is 10 deg off (50, 0, 0)
  const MagCalibration estimate{Eigen::Matrix3d::Identity(), {3, 4 - 50 * std::tan(10 * kDeg), 0}};
  EXPECT_NEAR(fieldDirectionErrorRad(estimate, truth, {50, 0, 0}), 10 * kDeg, 1e-12);
  EXPECT_NEAR(fieldDirectionErrorRad(truth, truth, {20, -30, 40}), 0.0, 1e-12);
}

TEST(FieldDirectionError, ScaleOfTheEstimateDoesNotMatter) {
  const MagCalibration truth{Eigen::Vector3d(1.2, 0.9, 1.0).asDiagonal(), {10, -5, 3}};
  const MagCalibration estimate{2.0 * truth.W, truth.V_uT};
  EXPECT_NEAR(fieldDirectionErrorRad(estimate, truth, {20, -30, 40}), 0.0, 1e-12);
}

TEST(FieldDirectionError, SingularOrNaNEstimateGivesNaN) {
  const MagCalibration truth;
  EXPECT_TRUE(std::isnan(fieldDirectionErrorRad({Eigen::Matrix3d::Zero(), Eigen::Vector3d::Zero()}, truth, {1, 0, 0})));
  EXPECT_TRUE(std::isnan(
      fieldDirectionErrorRad({Eigen::Matrix3d::Identity(), Eigen::Vector3d::Constant(kNaN)}, truth, {1, 0, 0})));
}

TEST(FieldDirectionError, SeriesInDegreesAndOneEstimateForAll) {
  const MagCalibration truth;
  const std::vector<MagCalibration> estimates = {{rotZ(10 * kDeg), Eigen::Vector3d::Zero()},
                                                 {rotZ(-20 * kDeg), Eigen::Vector3d::Zero()}};
  const std::vector<Eigen::Vector3d> h = {{50, 0, 0}, {0, 50, 0}};
  const auto e = fieldDirectionErrorsDeg(estimates, truth, h);
  ASSERT_EQ(e.size(), 2u);
  EXPECT_NEAR(e[0], 10.0, 1e-10);
  EXPECT_NEAR(e[1], 20.0, 1e-10);
  const auto one = fieldDirectionErrorsDeg(std::span(estimates).first(1), truth, h);
  ASSERT_EQ(one.size(), 2u);
  EXPECT_NEAR(one[1], 10.0, 1e-10);
}

TEST(RmsOverMask, ScoresTheMaskedValuesAndPropagatesNaN) {
  const std::vector<double> v = {100, 3, 4};
  const std::vector<std::uint8_t> mask = {0, 1, 1};
  EXPECT_NEAR(rmsOverMask(v, mask), std::sqrt(12.5), 1e-12);
  EXPECT_NEAR(rmsOverMask(std::vector<double>{3, 4}), std::sqrt(12.5), 1e-12);
  EXPECT_TRUE(std::isnan(rmsOverMask(std::vector<double>{1, kNaN})));
  EXPECT_TRUE(std::isnan(rmsOverMask(v, std::vector<std::uint8_t>{0, 0, 0})));
}

TEST(HardIronError, IsTheNormOfTheOffset) { EXPECT_DOUBLE_EQ(hardIronErrorUt({13, 24, -7}, {10, 20, -7}), 5.0); }

TEST(SoftIronError, ARotationOnlyEstimateHasZeroShapeErrorButNotZeroScaleFreeError) {
  const Eigen::Matrix3d R = rotZ(90 * kDeg);
  // R - I = [[-1, -1, 0], [1, -1, 0], [0, 0, 0]]: Frobenius norm 2
  EXPECT_NEAR(softIronErrorScaleFree(R, Eigen::Matrix3d::Identity()), 2.0, 1e-12);
  EXPECT_NEAR(softIronShapeError(R, Eigen::Matrix3d::Identity()), 0.0, 1e-12);
  // any W^ = W U with U a rotation: shape error 0
  const Eigen::Matrix3d W{{1.1, 0.2, 0.0}, {0.0, 0.9, 0.1}, {0.05, 0.0, 1.0}};
  EXPECT_NEAR(softIronShapeError(W * rotZ(0.3), W), 0.0, 1e-12);
}

TEST(SoftIronError, IsBlindToScaleAndSeesShape) {
  EXPECT_NEAR(softIronErrorScaleFree(2.0 * Eigen::Matrix3d::Identity(), Eigen::Matrix3d::Identity()), 0.0, 1e-12);
  EXPECT_NEAR(softIronShapeError(3.0 * Eigen::Matrix3d::Identity(), Eigen::Matrix3d::Identity()), 0.0, 1e-12);
  // W = diag(2, 1, 1), det 2; W^ = I: |I - diag(2, 1, 1) / 2^(1/3)|_F
  const Eigen::Matrix3d W = Eigen::Vector3d(2, 1, 1).asDiagonal();
  const double c = std::cbrt(2.0);
  EXPECT_NEAR(softIronErrorScaleFree(Eigen::Matrix3d::Identity(), W),
              std::sqrt(std::pow(1 - 2 / c, 2) + 2 * std::pow(1 - 1 / c, 2)), 1e-12);
  // shape: S = diag(4, 1, 1), det 4
  const double c4 = std::cbrt(4.0);
  EXPECT_NEAR(softIronShapeError(Eigen::Matrix3d::Identity(), W),
              std::sqrt(std::pow(1 - 4 / c4, 2) + 2 * std::pow(1 - 1 / c4, 2)), 1e-12);
  EXPECT_TRUE(std::isnan(softIronErrorScaleFree(Eigen::Matrix3d::Zero(), W)));
}

TEST(Sphericity, StdAndMaxRelativeToTheMean) {
  // norms 8, 10, 12: mean 10, population std sqrt(8/3), max deviation 2; the NaN vector is skipped
  const std::vector<Eigen::Vector3d> h = {{8, 0, 0}, {0, 6, 8}, {0, 0, -12}, {kNaN, 0, 0}};
  const Sphericity s = sphericity(h);
  EXPECT_EQ(s.count, 3u);
  EXPECT_NEAR(s.mean_norm_uT, 10.0, 1e-12);
  EXPECT_NEAR(s.std_rel, std::sqrt(8.0 / 3.0) / 10.0, 1e-12);
  EXPECT_NEAR(s.max_rel, 0.2, 1e-12);
  EXPECT_TRUE(std::isnan(sphericity({}).mean_norm_uT));
}

class PaperConvergenceTest : public ::testing::Test {
 protected:
  // |h| alternates 49 and 51 through W = diag(2, 1, 1), V = (10, 0, 0): mean 50, std 1, level 51
  PaperConvergenceTest() {
    for (int k = 0; k < 10; ++k) {
      const Eigen::Vector3d h = k % 2 == 0 ? Eigen::Vector3d(49, 0, 0) : Eigen::Vector3d(0, 0, 51);
      m_.push_back(calibration_.W * h + calibration_.V_uT);
    }
  }
  MagCalibration calibration_{Eigen::Vector3d(2, 1, 1).asDiagonal(), {10, 0, 0}};
  std::vector<Eigen::Vector3d> m_;
};

TEST_F(PaperConvergenceTest, CountsSamplesUntilTheNormFirstReachesTheLevelFromAbove) {
  // the leading 0 (no field yet) is counted but is no value; 50.9 at the 7th sample is the first <= 51
  const std::vector<double> norm = {0, 80, 70, 60, 52, 51.5, 50.9, 50, 51.2};
  const PaperConvergence c = paperConvergence(m_, calibration_, norm);
  EXPECT_NEAR(c.mean_norm_uT, 50.0, 1e-12);
  EXPECT_NEAR(c.std_norm_uT, 1.0, 1e-12);
  EXPECT_NEAR(c.level_uT, 51.0, 1e-12);
  EXPECT_EQ(c.samples, 7.0);
}

TEST_F(PaperConvergenceTest, FromBelowAndNever) {
  EXPECT_EQ(paperConvergence(m_, calibration_, std::vector<double>{30, 40, 50, 51.5, 52}).samples, 4.0);
  EXPECT_TRUE(std::isnan(paperConvergence(m_, calibration_, std::vector<double>{80, 70, 60}).samples));
}

TEST_F(PaperConvergenceTest, CountsFromTheCalibrationStart) {
  // at rest (samples 0-3) noise touches the level: counted from 0 that is the count; from the
  // calibration start (index 4, value 70, above) the first value <= 51 is 50.5 at index 7: 4th sample
  const std::vector<double> norm = {52, 50.8, 52, 51.5, 70, 60, 55, 50.5, 50};
  EXPECT_EQ(paperConvergence(m_, calibration_, norm).samples, 2.0);
  const PaperConvergence c = paperConvergence(m_, calibration_, norm, 4);
  EXPECT_EQ(c.start, 4u);
  EXPECT_EQ(c.samples, 4.0);
}

TEST_F(PaperConvergenceTest, TheMeanOverTheHoldWindowMustStayOnTheReachedSide) {
  // level 51, from above. Index 2 (50) reaches it but the mean of {50, 56, 55} = 53.67 is above;
  // index 4 (50.5) with {50.5, 51.6, 50.2}: mean 50.77 <= 51 holds, though 51.6 alone is above
  const std::vector<double> norm = {70, 60, 50, 56, 50.5, 51.6, 50.2, 0, 50.9};
  EXPECT_EQ(paperConvergence(m_, calibration_, norm, 0, 1).samples, 3.0);
  EXPECT_EQ(paperConvergence(m_, calibration_, norm, 0, 3).samples, 5.0);
  // near the end the window is shorter; a non-value (0) does not enter the mean: {50.2, 0, 50.9}
  EXPECT_EQ(paperConvergence(m_, calibration_, std::vector<double>{70, 52, 50.2, 0, 50.9}, 0, 5).samples, 3.0);
  // never held: the only values at or below the level are followed by higher ones
  EXPECT_TRUE(std::isnan(paperConvergence(m_, calibration_, std::vector<double>{70, 50, 58, 50, 57}, 0, 2).samples));
}

TEST(FieldDirectionError, ATruthPerSampleIsUsedSampleBySample) {
  // the estimate knows V = 0; the truth's V steps to (0, 50 tan 10deg, 0) at the second sample
  const MagCalibration estimate;
  const std::vector<MagCalibration> truth = {MagCalibration{},
                                             {Eigen::Matrix3d::Identity(), {0, 50 * std::tan(10 * kDeg), 0}}};
  const std::vector<Eigen::Vector3d> h = {{50, 0, 0}, {50, 0, 0}};
  const auto e = fieldDirectionErrorsDeg(std::span(&estimate, 1), truth, h);
  ASSERT_EQ(e.size(), 2u);
  EXPECT_NEAR(e[0], 0.0, 1e-12);
  EXPECT_NEAR(e[1], 10.0, 1e-10);
}

TEST(HardIronStep, TimesTheReconvergenceAndTheHeadingDeviationAfterTheStep) {
  // 0.5 s steps; V steps by (3, 4, 0) (5 uT) at t = 2 s (index 4)
  const std::vector<double> t = {0, 0.5, 1, 1.5, 2, 2.5, 3, 3.5, 4, 4.5};
  std::vector<MagCalibration> truth(t.size());
  for (std::size_t k = 4; k < t.size(); ++k) truth[k].V_uT = {3, 4, 0};
  const std::vector<double> error = {0.5, 0.5, 0.5, 0.5, 9, 6, 4, 1.5, 1, 3};
  // heading error (deg): 1 before the step (mean over [1, 2) s), then up to 1 + 4 = 5 within the window
  std::vector<double> heading_deg = {7, 1, 1, 1, 2, 5, -1, 0, 30, 30};
  std::vector<double> heading_rad;
  for (double d : heading_deg) heading_rad.push_back(d * kDeg);
  const HardIronStep s = hardIronStepRecovery(t, truth, error, heading_rad);
  EXPECT_EQ(s.index, 4u);
  EXPECT_DOUBLE_EQ(s.time_s, 2.0);
  EXPECT_NEAR(s.step_uT, 5.0, 1e-12);
  // the last value is 3: never below 2 again; below 5 from index 6 (t = 3): 1 s after the step
  EXPECT_TRUE(std::isnan(s.below_2deg.time_s));
  EXPECT_DOUBLE_EQ(s.below_5deg.time_s, 1.0);
  // never re-converged below 2: the window runs to the end, so the 30 deg samples count: 29
  EXPECT_NEAR(s.heading_deviation_max_deg, 29.0, 1e-9);
  // with the last error below 2 the window ends at the first sample that stays below (index 7)
  std::vector<double> converged = error;
  converged.back() = 1.0;
  const HardIronStep c = hardIronStepRecovery(t, truth, converged, heading_rad);
  EXPECT_DOUBLE_EQ(c.below_2deg.time_s, 1.5);
  EXPECT_NEAR(c.heading_deviation_max_deg, 4.0, 1e-9);  // 5 - 1 at index 5; -1 - 1 = -2 at index 6
  // a constant V has no step; no heading gives no deviation
  EXPECT_TRUE(std::isnan(hardIronStepRecovery(t, std::vector<MagCalibration>(t.size()), error).time_s));
  EXPECT_TRUE(std::isnan(hardIronStepRecovery(t, truth, error).heading_deviation_max_deg));
}

TEST(ScoreCalibration, FinalFiguresAgainstTheFinalTruthOfASeries) {
  const MagCalibration before{Eigen::Matrix3d::Identity(), {10, 0, 0}}, after{Eigen::Matrix3d::Identity(), {10, 6, 8}};
  const std::vector<MagCalibration> truth = {before, after};
  const std::vector<Eigen::Vector3d> h = {{50, 0, 0}, {0, 50, 0}};
  const std::vector<Eigen::Vector3d> m = {{60, 0, 0}, {10, 56, 8}};
  const std::vector<double> t = {0.0, 0.01};
  const CalibrationScore c = scoreCalibration(t, std::span(&before, 1), truth, h, m, {}, CalibrationScoring{});
  EXPECT_NEAR(c.hard_iron_error_uT, 10.0, 1e-12);  // |(10, 0, 0) - (10, 6, 8)|
  EXPECT_NEAR(c.direction_error_deg[0], 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(c.hard_iron_step.time_s, 0.01);
  EXPECT_NEAR(c.hard_iron_step.step_uT, 10.0, 1e-12);
}

TEST(ConvergenceBelow, FirstSampleFromWhichTheSeriesStaysBelow) {
  const std::vector<double> t = {0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6};
  const std::vector<double> e = {5, 3, 0.5, 2, 0.9, 0.8, 0.7};
  auto c = convergenceBelow(t, e, 1.0);
  EXPECT_EQ(c.samples, 4.0);
  EXPECT_DOUBLE_EQ(c.time_s, 0.4);
  EXPECT_EQ(convergenceBelow(t, e, 2.5).samples, 2.0);
  EXPECT_EQ(convergenceBelow(t, e, 5.0).samples, 1.0);  // 5 is not below 5
  EXPECT_EQ(convergenceBelow(t, e, 6.0).samples, 0.0);
  c = convergenceBelow(t, e, 0.6);  // the last value is above: never
  EXPECT_TRUE(std::isnan(c.samples));
  EXPECT_TRUE(std::isnan(c.time_s));
  // NaN is not below
  EXPECT_EQ(convergenceBelow(std::vector<double>{0, 1, 2}, std::vector<double>{0.5, kNaN, 0.5}, 1.0).samples, 2.0);
}

TEST(ScoreCalibration, FinalEstimateFiguresAndPerSampleErrors) {
  const MagCalibration truth{Eigen::Vector3d(1.1, 0.9, 1.0).asDiagonal(), {10, -5, 3}};
  // an uncalibrated first estimate, then the truth
  const std::vector<MagCalibration> estimates = {MagCalibration{}, truth};
  const std::vector<Eigen::Vector3d> h = {{50, 0, 0}, {0, 50, 0}};
  const std::vector<Eigen::Vector3d> m = {{65, -5, 3}, {10, 40, 3}};  // W h + V
  const std::vector<double> t = {0.0, 0.01};
  const CalibrationScore c = scoreCalibration(t, estimates, truth, h, m, {}, std::vector<std::uint8_t>{0, 1});
  ASSERT_EQ(c.direction_error_deg.size(), 2u);
  // (65, -5, 3) against (50, 0, 0): atan(sqrt(34) / 65) = 5.13 deg
  EXPECT_NEAR(c.direction_error_deg[0], std::atan(std::sqrt(34.0) / 65.0) / kDeg, 1e-10);
  EXPECT_NEAR(c.direction_error_deg[1], 0.0, 1e-10);
  EXPECT_NEAR(c.direction_error_rmse_deg, 0.0, 1e-10);  // the first sample is masked out
  EXPECT_NEAR(c.hard_iron_error_uT, 0.0, 1e-12);
  EXPECT_NEAR(c.soft_iron_error_scale_free, 0.0, 1e-12);
  EXPECT_NEAR(c.soft_iron_shape_error, 0.0, 1e-12);
  // over the mask: one reading, so no spread
  EXPECT_EQ(c.raw.count, 1u);
  EXPECT_NEAR(c.raw.mean_norm_uT, std::sqrt(1709.0), 1e-12);
  EXPECT_NEAR(c.calibrated.mean_norm_uT, 50.0, 1e-12);
  EXPECT_NEAR(c.calibrated.std_rel, 0.0, 1e-12);
  EXPECT_TRUE(std::isnan(c.paper_convergence.samples));  // no field_norm series
  EXPECT_EQ(c.below_5deg.samples, 1.0);
  EXPECT_DOUBLE_EQ(c.below_5deg.time_s, 0.01);
  EXPECT_EQ(c.below_1deg.samples, 1.0);
}

TEST(ScoreCalibration, RawSphericityOfTwoReadings) {
  const MagCalibration truth{Eigen::Vector3d(1.1, 0.9, 1.0).asDiagonal(), {10, -5, 3}};
  const std::vector<Eigen::Vector3d> h = {{50, 0, 0}, {0, 50, 0}};
  const std::vector<Eigen::Vector3d> m = {{65, -5, 3}, {10, 40, 3}};
  const std::vector<double> t = {0.0, 0.01};
  const CalibrationScore c = scoreCalibration(t, std::span(&truth, 1), truth, h, m, {});
  // two norms a, b: mean (a + b) / 2, population std |a - b| / 2
  const double a = std::sqrt(4259.0), b = std::sqrt(1709.0);
  EXPECT_NEAR(c.raw.std_rel, (a - b) / (a + b), 1e-12);
  EXPECT_NEAR(c.raw.max_rel, (a - b) / (a + b), 1e-12);
  EXPECT_NEAR(c.calibrated.std_rel, 0.0, 1e-12);
  EXPECT_EQ(c.below_1deg.samples, 0.0);  // a single exact estimate is converged from the start
}

TEST(ScoreCalibration, EstimatesReadFromRowsScoreAsTheCalibrationsDo) {
  // rows as a run keeps an estimator's channels: 14 values, V^ and W^ at scattered columns
  const std::array<std::size_t, 12> columns = {13, 0, 7, 1, 2, 3, 5, 6, 8, 9, 10, 12};
  constexpr std::size_t kRow = 14, kSamples = 200;
  std::vector<double> rows(kRow * kSamples, -1.0);
  std::vector<MagCalibration> estimates(kSamples), truth(kSamples);
  std::vector<Eigen::Vector3d> h(kSamples), m(kSamples);
  std::vector<double> t(kSamples), field_norm(kSamples);
  for (std::size_t k = 0; k < kSamples; ++k) {
    const double x = static_cast<double>(k);
    truth[k] = {Eigen::Vector3d(1.0, 0.95, 1.02).asDiagonal(), {10, k < 120 ? -4.0 : 6.0, 2.5}};  // V steps
    // converging from a rotated, offset start; the step is caught 10 samples late
    estimates[k].W = rotZ(0.3 / (1.0 + x)) * truth[k].W;
    estimates[k].V_uT = truth[k < 130 ? std::min<std::size_t>(k, 119) : k].V_uT + Eigen::Vector3d(5.0 / (1.0 + x), 0, 0);
    for (std::size_t i = 0; i < 3; ++i) {
      rows[k * kRow + columns[i]] = estimates[k].V_uT(static_cast<Eigen::Index>(i));
      for (std::size_t j = 0; j < 3; ++j) {
        rows[k * kRow + columns[3 + 3 * i + j]] = estimates[k].W(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
      }
    }
    h[k] = Eigen::Vector3d(50.0 * std::cos(0.05 * x), 50.0 * std::sin(0.05 * x), 20.0);
    m[k] = truth[k].W * h[k] + truth[k].V_uT;
    t[k] = 0.01 * x;
    field_norm[k] = 70.0 - 23.0 / (1.0 + 0.1 * x);  // rises through the level (about 60)
  }
  const std::vector<double> heading(kSamples, 0.01);
  const std::vector<std::uint8_t> mask(kSamples, 1);
  const CalibrationScoring scoring{mask, 10, 3, heading};
  const CalibrationRows from_rows(rows, kRow, columns);
  ASSERT_EQ(from_rows.size(), kSamples);
  EXPECT_EQ(from_rows[57].W, estimates[57].W);
  EXPECT_EQ(from_rows[57].V_uT, estimates[57].V_uT);
  const CalibrationScore a = scoreCalibration(t, estimates, truth, h, m, field_norm, scoring);
  const CalibrationScore b = scoreCalibration(t, from_rows, truth, h, m, field_norm, scoring);
  EXPECT_EQ(a.direction_error_deg, b.direction_error_deg);  // bit for bit
  EXPECT_EQ(a.direction_error_rmse_deg, b.direction_error_rmse_deg);
  EXPECT_EQ(a.hard_iron_error_uT, b.hard_iron_error_uT);
  EXPECT_EQ(a.soft_iron_error_scale_free, b.soft_iron_error_scale_free);
  EXPECT_EQ(a.calibrated.std_rel, b.calibrated.std_rel);
  EXPECT_EQ(a.paper_convergence.samples, b.paper_convergence.samples);
  EXPECT_EQ(a.below_2deg.samples, b.below_2deg.samples);
  EXPECT_TRUE(std::isfinite(a.paper_convergence.samples));
  EXPECT_TRUE(std::isfinite(a.below_2deg.samples));
  EXPECT_TRUE(std::isfinite(a.hard_iron_step.below_2deg.samples));
  EXPECT_EQ(a.hard_iron_step.below_2deg.samples, b.hard_iron_step.below_2deg.samples);
  EXPECT_GT(a.direction_error_deg.front(), a.direction_error_deg[100]);  // not a constant series
}

}  // namespace
}  // namespace imubench::eval

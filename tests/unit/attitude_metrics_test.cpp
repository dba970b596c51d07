// Attitude error definitions (evaluation.md, BROAD's world-frame error quaternion), RMSE scoring
// over masks, and the summary statistics, against hand-worked values.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "imubench/core/params.hpp"
#include "imubench/eval/attitude_error.hpp"
#include "imubench/eval/statistics.hpp"

namespace imubench::eval {
namespace {

constexpr double kTol = 1e-9;
const double kNaN = std::numeric_limits<double>::quiet_NaN();

Eigen::Quaterniond rotation(double angle_deg, const Eigen::Vector3d& axis) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle_deg * kDegToRad, axis.normalized()));
}

/// A truth attitude far from identity, so that a body-frame error definition would give other numbers.
Eigen::Quaterniond someTruth() {
  return rotation(70.0, Eigen::Vector3d::UnitZ()) * rotation(-25.0, Eigen::Vector3d::UnitY()) *
         rotation(40.0, Eigen::Vector3d::UnitX());
}

double deg(double rad) { return rad * kRadToDeg; }

TEST(AttitudeError, WorldYawIsPureHeading) {
  const Eigen::Quaterniond q_true = someTruth();
  const AttitudeError e = attitudeError(rotation(10.0, Eigen::Vector3d::UnitZ()) * q_true, q_true);
  EXPECT_NEAR(deg(e.heading_rad), 10.0, kTol);
  EXPECT_NEAR(deg(e.inclination_rad), 0.0, 1e-6);  // acos near 1 loses half the digits
  EXPECT_NEAR(deg(e.total_rad), 10.0, kTol);
  EXPECT_NEAR(deg(e.heading_signed_rad), 10.0, kTol);
}

TEST(AttitudeError, WorldRollIsPureInclination) {
  const Eigen::Quaterniond q_true = someTruth();
  const AttitudeError e = attitudeError(rotation(10.0, Eigen::Vector3d::UnitX()) * q_true, q_true);
  EXPECT_NEAR(deg(e.inclination_rad), 10.0, kTol);
  EXPECT_NEAR(deg(e.heading_rad), 0.0, kTol);
  EXPECT_NEAR(deg(e.total_rad), 10.0, kTol);
  EXPECT_NEAR(deg(e.heading_signed_rad), 0.0, kTol);
}

TEST(AttitudeError, BodyFrameRotationIsNotMistakenForHeading) {
  // truth pitched 90 deg about world y: its body x axis points down, so a 10 deg turn about body x
  // is a 10 deg turn about world z (q_est = q_true (x) Rx = Rz (x) q_true)
  const Eigen::Quaterniond q_true = rotation(90.0, Eigen::Vector3d::UnitY());
  const AttitudeError e = attitudeError(q_true * rotation(10.0, Eigen::Vector3d::UnitX()), q_true);
  EXPECT_NEAR(deg(e.heading_rad), 10.0, kTol);
  EXPECT_NEAR(deg(e.inclination_rad), 0.0, 1e-6);
  EXPECT_NEAR(deg(e.heading_signed_rad), -10.0, kTol);  // body +x = world -z
}

TEST(AttitudeError, CombinedYawAndTiltByHand) {
  // q_e = Rz(30) (x) Rx(20) = (c15 c10, c15 s10, s15 s10, s15 c10):
  // w^2 + z^2 = c10^2 -> inclination 20; |z/w| = tan 15 -> heading 30;
  // total = 2 acos(c15 c10) = 2 acos(0.965925826 * 0.984807753) = 2 acos(0.951251242) = 35.93 deg
  const Eigen::Quaterniond q_true = someTruth();
  const Eigen::Quaterniond q_e = rotation(30.0, Eigen::Vector3d::UnitZ()) * rotation(20.0, Eigen::Vector3d::UnitX());
  const AttitudeError e = attitudeError(q_e * q_true, q_true);
  EXPECT_NEAR(deg(e.heading_rad), 30.0, kTol);
  EXPECT_NEAR(deg(e.inclination_rad), 20.0, kTol);
  EXPECT_NEAR(deg(e.total_rad), 2.0 * std::acos(std::cos(15.0 * kDegToRad) * std::cos(10.0 * kDegToRad)) * kRadToDeg,
              kTol);
  EXPECT_NEAR(deg(e.total_rad), 35.93, 0.01);
  EXPECT_NEAR(deg(e.heading_signed_rad), 30.0, kTol);  // ZYX yaw of Rz(30) Rx(20) is 30
}

TEST(AttitudeError, SignedHeadingSignAndQuaternionSign) {
  const Eigen::Quaterniond q_true = someTruth();
  const Eigen::Quaterniond q_est = rotation(5.0, Eigen::Vector3d::UnitZ()) * q_true;
  EXPECT_NEAR(deg(attitudeError(q_est, q_true).heading_signed_rad), 5.0, kTol);
  EXPECT_NEAR(deg(attitudeError(q_true, q_est).heading_signed_rad), -5.0, kTol);
  // -q is the same rotation
  const Eigen::Quaterniond minus_est(-q_est.w(), -q_est.x(), -q_est.y(), -q_est.z());
  const AttitudeError e = attitudeError(minus_est, q_true);
  EXPECT_NEAR(deg(e.heading_signed_rad), 5.0, kTol);
  EXPECT_NEAR(deg(e.heading_rad), 5.0, kTol);
  EXPECT_NEAR(deg(e.total_rad), 5.0, kTol);
}

TEST(AttitudeError, HalfTurnHeadingWraps) {
  const Eigen::Quaterniond q_true = someTruth();
  const AttitudeError e = attitudeError(rotation(180.0, Eigen::Vector3d::UnitZ()) * q_true, q_true);
  EXPECT_NEAR(deg(e.heading_rad), 180.0, 1e-6);
  EXPECT_NEAR(std::abs(deg(e.heading_signed_rad)), 180.0, 1e-6);
  EXPECT_GT(e.heading_signed_rad, -kPi);  // (-pi, pi]
}

TEST(AttitudeError, NaNGivesNaN) {
  const Eigen::Quaterniond nan_q(kNaN, kNaN, kNaN, kNaN);
  EXPECT_TRUE(std::isnan(attitudeError(someTruth(), nan_q).total_rad));
  EXPECT_TRUE(std::isnan(attitudeError(nan_q, someTruth()).heading_signed_rad));
}

TEST(ScoreAttitude, RmseOverMaskSkipsNaNTruth) {
  const Eigen::Quaterniond q = someTruth();
  const Eigen::Quaterniond nan_q(kNaN, kNaN, kNaN, kNaN);
  const std::vector<Eigen::Quaterniond> truth{q, q, q, nan_q, q};
  const std::vector<Eigen::Quaterniond> est{
      rotation(3.0, Eigen::Vector3d::UnitZ()) * q, rotation(-4.0, Eigen::Vector3d::UnitZ()) * q,
      rotation(100.0, Eigen::Vector3d::UnitZ()) * q,  // masked out
      q, rotation(6.0, Eigen::Vector3d::UnitX()) * q};
  const std::vector<std::uint8_t> mask{1, 1, 0, 1, 1};
  const AttitudeMetrics m = scoreAttitude(est, truth, mask);
  EXPECT_EQ(m.samples_scored, 3u);
  EXPECT_EQ(m.samples_skipped_nan, 1u);
  // heading 3, 4, 0 -> sqrt(25/3); inclination 0, 0, 6 -> sqrt(36/3); total 3, 4, 6 -> sqrt(61/3)
  EXPECT_NEAR(m.heading_rmse_deg, std::sqrt(25.0 / 3.0), 1e-6);
  EXPECT_NEAR(m.inclination_rmse_deg, std::sqrt(12.0), 1e-6);
  EXPECT_NEAR(m.total_rmse_deg, std::sqrt(61.0 / 3.0), 1e-6);
  EXPECT_NEAR(m.heading_max_deg, 4.0, 1e-6);
  EXPECT_NEAR(m.inclination_max_deg, 6.0, 1e-6);

  // an empty mask scores every sample: the masked 100 deg sample now counts
  const AttitudeMetrics all = scoreAttitude(est, truth);
  EXPECT_EQ(all.samples_scored, 4u);
  EXPECT_NEAR(all.heading_rmse_deg, std::sqrt((9.0 + 16.0 + 10000.0) / 4.0), 1e-6);
}

TEST(ScoreAttitude, NaNEstimateIsNotHidden) {
  const Eigen::Quaterniond q = someTruth();
  const std::vector<Eigen::Quaterniond> truth{q, q};
  const std::vector<Eigen::Quaterniond> est{q, Eigen::Quaterniond(kNaN, kNaN, kNaN, kNaN)};
  const AttitudeMetrics m = scoreAttitude(est, truth);
  EXPECT_TRUE(std::isnan(m.heading_rmse_deg));
  EXPECT_TRUE(std::isnan(m.heading_max_deg));
}

TEST(AttitudeError, InvalidEstimatesAreNaNNeverZeroError) {
  const Eigen::Quaterniond q = someTruth();
  // a zero quaternion used to normalise to itself and score a heading error of exactly 0
  const Eigen::Quaterniond zero(0.0, 0.0, 0.0, 0.0);
  const Eigen::Quaterniond doubled(2.0 * q.w(), 2.0 * q.x(), 2.0 * q.y(), 2.0 * q.z());  // right axis, norm 2
  const Eigen::Quaterniond infinite(std::numeric_limits<double>::infinity(), 0.0, 0.0, 0.0);
  const Eigen::Quaterniond slightly(q.w() * (1.0 + 1e-3), q.x(), q.y(), q.z());
  for (const auto& bad : {zero, doubled, infinite, slightly, Eigen::Quaterniond(kNaN, 0.0, 0.0, 0.0)}) {
    EXPECT_FALSE(isValidEstimate(bad)) << bad.coeffs().transpose();
    const AttitudeError e = attitudeError(bad, q);
    EXPECT_TRUE(std::isnan(e.heading_rad) && std::isnan(e.inclination_rad) && std::isnan(e.total_rad) &&
                std::isnan(e.heading_signed_rad))
        << bad.coeffs().transpose();
  }
  // the rounding of a normalised double quaternion, or of a single-precision one, is not invalid
  EXPECT_TRUE(isValidEstimate(q));
  const Eigen::Quaterniond rounded(q.w() * (1.0 + 1e-9), q.x(), q.y(), q.z());
  EXPECT_TRUE(isValidEstimate(rounded));
  EXPECT_TRUE(isValidEstimate(q.cast<float>().cast<double>()));
}

TEST(ScoreAttitude, InvalidEstimatesAreCountedAndMakeEveryFigureNaN) {
  const Eigen::Quaterniond q = someTruth();
  const Eigen::Quaterniond zero(0.0, 0.0, 0.0, 0.0);
  const Eigen::Quaterniond doubled(2.0 * q.w(), 2.0 * q.x(), 2.0 * q.y(), 2.0 * q.z());
  const std::vector<Eigen::Quaterniond> truth{q, q, q, q};
  const std::vector<Eigen::Quaterniond> est{q, zero, doubled, q};
  const AttitudeMetrics m = scoreAttitude(est, truth);
  EXPECT_EQ(m.samples_scored, 4u);
  EXPECT_EQ(m.samples_invalid, 2u);
  for (double figure : {m.heading_rmse_deg, m.inclination_rmse_deg, m.total_rmse_deg, m.heading_max_deg,
                        m.inclination_max_deg, m.total_max_deg}) {
    EXPECT_TRUE(std::isnan(figure));
  }
  // outside the mask they are not scored, but the run still counts them
  const std::vector<std::uint8_t> mask{1, 0, 0, 1};
  EXPECT_EQ(scoreAttitude(est, truth, mask).samples_invalid, 0u);
  EXPECT_NEAR(scoreAttitude(est, truth, mask).heading_rmse_deg, 0.0, 1e-6);
  // nor does the heading offset: the zero quaternion's heading is 0, which would look like a fit
  const HeadingOffsetRemoved removed = scoreAttitudeHeadingOffsetRemoved(est, truth);
  EXPECT_TRUE(std::isnan(removed.heading_offset_deg));
  EXPECT_TRUE(std::isnan(removed.attitude.heading_rmse_deg));
  EXPECT_NEAR(scoreAttitudeHeadingOffsetRemoved(est, truth, mask).heading_offset_deg, 0.0, 1e-6);
  const InvalidEstimates invalid = countInvalidEstimates(est);
  EXPECT_EQ(invalid.samples, 2u);
  EXPECT_EQ(invalid.first, 1u);
  EXPECT_EQ(countInvalidEstimates(truth).samples, 0u);
}

TEST(ScoreAttitude, NothingScoredIsNaN) {
  const std::vector<Eigen::Quaterniond> q{someTruth()};
  const std::vector<std::uint8_t> mask{0};
  const AttitudeMetrics m = scoreAttitude(q, q, mask);
  EXPECT_EQ(m.samples_scored, 0u);
  EXPECT_TRUE(std::isnan(m.total_rmse_deg));
}

TEST(HeadingComponent, IsBroadsHeadingWithItsSign) {
  // q_e = Rz(30) (x) Rx(20): psi = 30; the other sign of the same rotation gives the same psi
  const Eigen::Quaterniond q_e = rotation(30.0, Eigen::Vector3d::UnitZ()) * rotation(20.0, Eigen::Vector3d::UnitX());
  EXPECT_NEAR(deg(headingComponentRad(q_e)), 30.0, kTol);
  EXPECT_NEAR(deg(headingComponentRad(Eigen::Quaterniond(-q_e.coeffs()))), 30.0, kTol);
  EXPECT_NEAR(deg(headingComponentRad(rotation(-170.0, Eigen::Vector3d::UnitZ()))), -170.0, kTol);
  EXPECT_TRUE(std::isnan(headingComponentRad(Eigen::Quaterniond(kNaN, 0, 0, 0))));
}

TEST(HeadingOffsetRemoved, AConstantOffsetLeavesTheInclinationAndTheSpread) {
  // estimate = Rz(40 + d_i) (x) Rx(5) (x) truth with d = (-2, 0, +2): offset 40, heading errors
  // after removal (2, 0, 2) -> RMSE sqrt(8/3); inclination 5 everywhere
  std::vector<Eigen::Quaterniond> q_est, q_true;
  for (double d : {-2.0, 0.0, 2.0}) {
    const Eigen::Quaterniond truth = rotation(25.0 * d, Eigen::Vector3d::UnitZ()) * someTruth();
    q_true.push_back(truth);
    q_est.push_back(rotation(40.0 + d, Eigen::Vector3d::UnitZ()) * rotation(5.0, Eigen::Vector3d::UnitX()) * truth);
  }
  const AttitudeMetrics plain = scoreAttitude(q_est, q_true);
  const HeadingOffsetRemoved removed = scoreAttitudeHeadingOffsetRemoved(q_est, q_true);
  EXPECT_NEAR(removed.heading_offset_deg, 40.0, kTol);
  EXPECT_NEAR(removed.attitude.heading_rmse_deg, std::sqrt(8.0 / 3.0), kTol);
  EXPECT_NEAR(removed.attitude.inclination_rmse_deg, 5.0, 1e-7);
  EXPECT_NEAR(plain.inclination_rmse_deg, 5.0, 1e-7);
  EXPECT_GT(plain.heading_rmse_deg, 38.0);
  EXPECT_EQ(removed.attitude.samples_scored, 3u);
}

TEST(HeadingOffsetRemoved, AnOffsetAcrossTheWrapAndTheMask) {
  // headings 179, -179 (i.e. 181) and a masked-out sample at 0: offset 180, errors 1 and 1
  const Eigen::Quaterniond truth = someTruth();
  const std::vector<Eigen::Quaterniond> q_true(3, truth);
  const std::vector<Eigen::Quaterniond> q_est = {rotation(179.0, Eigen::Vector3d::UnitZ()) * truth,
                                                 rotation(-179.0, Eigen::Vector3d::UnitZ()) * truth, truth};
  const std::vector<std::uint8_t> mask = {1, 1, 0};
  const HeadingOffsetRemoved removed = scoreAttitudeHeadingOffsetRemoved(q_est, q_true, mask);
  EXPECT_NEAR(std::abs(removed.heading_offset_deg), 180.0, kTol);
  EXPECT_NEAR(removed.attitude.heading_rmse_deg, 1.0, 1e-7);
  EXPECT_EQ(removed.attitude.samples_scored, 2u);
}

TEST(HeadingOffsetRemoved, NaNEstimateIsNotHiddenAndNothingScoredIsNaN) {
  const Eigen::Quaterniond truth = someTruth();
  const std::vector<Eigen::Quaterniond> q_true(2, truth);
  const std::vector<Eigen::Quaterniond> q_est = {truth, Eigen::Quaterniond(kNaN, 0, 0, 0)};
  EXPECT_TRUE(std::isnan(scoreAttitudeHeadingOffsetRemoved(q_est, q_true).attitude.total_rmse_deg));
  const std::vector<std::uint8_t> none = {0, 0};
  EXPECT_TRUE(std::isnan(scoreAttitudeHeadingOffsetRemoved(q_est, q_true, none).heading_offset_deg));
}

TEST(ScoringMask, WarmupFromFirstSampleAndMovement) {
  const std::vector<double> t{10.0, 10.5, 11.0, 11.5, 12.0};
  EXPECT_EQ(scoringMask(t, 1.0), (std::vector<std::uint8_t>{0, 0, 1, 1, 1}));
  const std::vector<std::uint8_t> movement{1, 1, 1, 0, 1};
  EXPECT_EQ(scoringMask(t, 0.5, movement), (std::vector<std::uint8_t>{0, 1, 1, 0, 1}));
}

TEST(EulerZyx, KnownAngles) {
  // Rz(yaw) Ry(pitch) Rx(roll) is the ZYX convention
  const Eigen::Quaterniond q = rotation(-120.0, Eigen::Vector3d::UnitZ()) * rotation(30.0, Eigen::Vector3d::UnitY()) *
                               rotation(15.0, Eigen::Vector3d::UnitX());
  const Eigen::Vector3d e = eulerZyxRad(q) * kRadToDeg;
  EXPECT_NEAR(e.x(), 15.0, kTol);
  EXPECT_NEAR(e.y(), 30.0, kTol);
  EXPECT_NEAR(e.z(), -120.0, kTol);
}

TEST(Statistics, HandWorked) {
  // sorted 1..10 plus a NaN that is skipped: mean 5.5, sample std sqrt(82.5/9),
  // median at rank 4.5 -> 5.5, p5 at rank 0.45 -> 1.45, p95 at rank 8.55 -> 9.55
  const std::vector<double> v{4, 9, 1, 7, kNaN, 2, 10, 3, 8, 5, 6};
  const Statistics s = summarize(v);
  EXPECT_EQ(s.count, 10u);
  EXPECT_NEAR(s.mean, 5.5, kTol);
  EXPECT_NEAR(s.stddev, std::sqrt(82.5 / 9.0), kTol);
  EXPECT_NEAR(s.median, 5.5, kTol);
  EXPECT_NEAR(s.p5, 1.45, kTol);
  EXPECT_NEAR(s.p95, 9.55, kTol);
  EXPECT_EQ(s.min, 1.0);
  EXPECT_EQ(s.max, 10.0);
  EXPECT_TRUE(std::isnan(summarize(std::vector<double>{}).mean));
  EXPECT_EQ(summarize(std::vector<double>{2.0}).stddev, 0.0);
}

}  // namespace
}  // namespace imubench::eval

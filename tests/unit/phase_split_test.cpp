// scoreRunAttitude(): inclination RMSE and peak inside and outside the free-acceleration phases,
// after the warm-up, against hand-worked values, and its one pass against scoreAttitude() and
// attitudeError() bit for bit; scoreByLabel() per phase label.

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "imubench/core/params.hpp"
#include "imubench/eval/phase_split.hpp"

namespace imubench::eval {
namespace {

/// 4 Hz (exact sample times), t = 0 .. 10 s: rest [0, 2), pause [2, 4), free acceleration [4, 8),
/// pause [8, 10]. The estimate is tilted about body x by 30 deg in the rest (the warm-up), 2 deg
/// in the free acceleration (4 deg at t = 5 s) and 1 deg in the pauses; the truth yaws.
struct Streams {
  TruthStream truth;
  std::vector<Eigen::Quaterniond> q_est;
};

Streams makeRun(bool with_free_acceleration) {
  constexpr double kDt = 0.25;
  Streams run;
  for (int k = 0; k * kDt <= 10.0; ++k) {
    TruthSample s;
    s.t_s = k * kDt;
    s.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(0.2 * s.t_s, Eigen::Vector3d::UnitZ()));
    double tilt_deg = 1.0;
    s.phase = Phase::kPause;
    if (s.t_s < 2.0) {
      s.phase = Phase::kRest;
      tilt_deg = 30.0;
    } else if (s.t_s >= 4.0 && s.t_s < 8.0) {
      s.phase = with_free_acceleration ? Phase::kFreeAcceleration : Phase::kTurntable;
      tilt_deg = k == 20 ? 4.0 : 2.0;
    }
    run.truth.push_back(s);
    run.q_est.push_back(s.q_WB * Eigen::AngleAxisd(tilt_deg * kDegToRad, Eigen::Vector3d::UnitX()));
  }
  return run;
}

TEST(FreeAccelerationSplit, InsideAndOutsideAfterTheWarmup) {
  const Streams run = makeRun(true);
  const FreeAccelerationSplit split = scoreRunAttitude(run.truth, run.q_est, 2.0).free_accel;
  // inside: 16 samples (4 .. 7.75 s), one at 4 deg, 15 at 2 deg
  EXPECT_EQ(split.inside.samples_scored, 16u);
  EXPECT_NEAR(split.inside.inclination_rmse_deg, std::sqrt((16.0 + 15.0 * 4.0) / 16.0), 1e-9);
  EXPECT_NEAR(split.inside.inclination_max_deg, 4.0, 1e-9);
  // outside: 8 samples in [2, 4) and 9 in [8, 10], all 1 deg; the 30 deg warm-up is not scored
  EXPECT_EQ(split.outside.samples_scored, 17u);
  EXPECT_NEAR(split.outside.inclination_rmse_deg, 1.0, 1e-9);
  EXPECT_NEAR(split.outside.inclination_max_deg, 1.0, 1e-9);
  EXPECT_NEAR(split.outside.heading_rmse_deg, 0.0, 1e-6);
}

TEST(FreeAccelerationSplit, WarmupAppliesInsideToo) {
  const Streams run = makeRun(true);
  const FreeAccelerationSplit split = scoreRunAttitude(run.truth, run.q_est, 5.0).free_accel;
  // inside: 12 samples (5 .. 7.75 s), the 4 deg one at t = 5 s included; outside: [8, 10] only
  EXPECT_EQ(split.inside.samples_scored, 12u);
  EXPECT_NEAR(split.inside.inclination_rmse_deg, std::sqrt((16.0 + 11.0 * 4.0) / 12.0), 1e-9);
  EXPECT_EQ(split.outside.samples_scored, 9u);
}

TEST(FreeAccelerationSplit, NoFreeAccelerationScoresNothingInside) {
  const Streams run = makeRun(false);
  const FreeAccelerationSplit split = scoreRunAttitude(run.truth, run.q_est, 2.0).free_accel;
  EXPECT_EQ(split.inside.samples_scored, 0u);
  EXPECT_TRUE(std::isnan(split.inside.inclination_rmse_deg));
  EXPECT_EQ(split.outside.samples_scored, 33u);
}

TEST(FreeAccelerationSplit, ShorterEstimateRules) {
  const Streams run = makeRun(true);
  const std::vector<Eigen::Quaterniond> first(run.q_est.begin(), run.q_est.begin() + 24);  // t < 6 s
  const FreeAccelerationSplit split = scoreRunAttitude(run.truth, first, 2.0).free_accel;
  EXPECT_EQ(split.inside.samples_scored, 8u);
  EXPECT_NEAR(split.inside.inclination_rmse_deg, std::sqrt((16.0 + 7.0 * 4.0) / 8.0), 1e-9);
  EXPECT_EQ(split.outside.samples_scored, 8u);
}

TEST(RunAttitudeScore, OnePassGivesTheSeparateScoresBitForBit) {
  Streams run = makeRun(true);
  run.q_est[30] = Eigen::Quaterniond(0.0, 0.0, 0.0, 0.0);  // an invalid estimate after the warm-up
  run.truth[3].q_WB.w() = std::nan("");                   // a truth gap in the warm-up
  const RunAttitudeScore score = scoreRunAttitude(run.truth, run.q_est, 2.0);
  std::vector<double> t_s;
  std::vector<Eigen::Quaterniond> q_true;
  for (const TruthSample& s : run.truth) {
    t_s.push_back(s.t_s);
    q_true.push_back(s.q_WB);
  }
  const AttitudeMetrics all = scoreAttitude(run.q_est, q_true, scoringMask(t_s, 2.0));
  EXPECT_EQ(score.all.samples_scored, all.samples_scored);
  EXPECT_EQ(score.all.samples_invalid, 1u);
  EXPECT_TRUE(std::isnan(score.all.total_rmse_deg));  // the invalid sample is scored, as NaN
  run.q_est[30] = run.q_est[29];
  const RunAttitudeScore valid = scoreRunAttitude(run.truth, run.q_est, 2.0);
  const AttitudeMetrics expected = scoreAttitude(run.q_est, q_true, scoringMask(t_s, 2.0));
  EXPECT_EQ(valid.all.total_rmse_deg, expected.total_rmse_deg);
  EXPECT_EQ(valid.all.heading_rmse_deg, expected.heading_rmse_deg);
  EXPECT_EQ(valid.all.inclination_max_deg, expected.inclination_max_deg);
  ASSERT_EQ(valid.heading_signed_rad.size(), run.q_est.size());
  EXPECT_TRUE(std::isnan(valid.heading_signed_rad[3]));
  for (std::size_t i = 4; i < run.q_est.size(); ++i) {
    EXPECT_EQ(valid.heading_signed_rad[i], attitudeError(run.q_est[i], q_true[i]).heading_signed_rad) << i;
  }
}

TEST(ScoreByLabel, OneEntryPerLabelInOrderOfAppearance) {
  // rows labelled b, a, b, a, c with roll errors 1, 2, 3, 4, 5 deg; the mask drops the last b
  std::vector<Eigen::Quaterniond> q_true, q_est;
  for (int i = 1; i <= 5; ++i) {
    q_true.push_back(Eigen::Quaterniond(Eigen::AngleAxisd(0.3 * i, Eigen::Vector3d::UnitZ())));
    q_est.push_back(Eigen::Quaterniond(Eigen::AngleAxisd(i * kDegToRad, Eigen::Vector3d::UnitX())) * q_true.back());
  }
  const std::vector<std::string> labels = {"b", "a", "b", "a", "c"};
  const std::vector<LabelledMetrics> all = scoreByLabel(q_est, q_true, labels);
  ASSERT_EQ(all.size(), 3u);
  EXPECT_EQ(all[0].label, "b");
  EXPECT_EQ(all[1].label, "a");
  EXPECT_EQ(all[2].label, "c");
  EXPECT_NEAR(all[0].attitude.inclination_rmse_deg, std::sqrt((1.0 + 9.0) / 2.0), 1e-7);
  EXPECT_NEAR(all[1].attitude.inclination_rmse_deg, std::sqrt((4.0 + 16.0) / 2.0), 1e-7);
  EXPECT_EQ(all[2].attitude.samples_scored, 1u);
  const std::vector<std::uint8_t> mask = {1, 1, 0, 1, 1};
  const std::vector<LabelledMetrics> masked = scoreByLabel(q_est, q_true, labels, mask);
  EXPECT_NEAR(masked[0].attitude.inclination_rmse_deg, 1.0, 1e-7);
  EXPECT_EQ(masked[0].attitude.samples_scored, 1u);
}

}  // namespace
}  // namespace imubench::eval

// scoreRun(): warm-up mask and stop deviation wired from a truth stream, against hand-worked values.

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "imubench/core/params.hpp"
#include "imubench/eval/score.hpp"

namespace imubench::eval {
namespace {

TEST(ScoreRun, WarmupAndStopsFromTruthStream) {
  // 64 Hz (exact sample times); shake [0, 5), stop [5, 10), rotation [10, 20), stop [20, 25];
  // the estimate is yawed by 1, 5 and 3 deg in those last three phases, 40 deg during the shake
  constexpr double kDt = 1.0 / 64.0;
  TruthStream truth;
  std::vector<Eigen::Quaterniond> q_est;
  for (int k = 0; k * kDt <= 25.0; ++k) {
    TruthSample s;
    s.t_s = k * kDt;
    s.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(0.3 * s.t_s, Eigen::Vector3d::UnitZ()));
    double err_deg = 40.0;
    s.phase = Phase::kHandheld;
    if (s.t_s >= 5.0) {
      s.phase = s.t_s < 10.0 ? Phase::kPause : s.t_s < 20.0 ? Phase::kDeskRotation : Phase::kPause;
      err_deg = s.t_s < 10.0 ? 1.0 : s.t_s < 20.0 ? 5.0 : 3.0;
    }
    truth.push_back(s);
    q_est.push_back(Eigen::AngleAxisd(err_deg * kDegToRad, Eigen::Vector3d::UnitZ()) * s.q_WB);
  }
  EvalParams params;
  params.warmup_s = 5.0;
  const EstimatorScore score = scoreRun(truth, q_est, params);

  // scored: 320 samples of 1 deg, 640 of 5 deg, 321 of 3 deg (t = 25 included)
  EXPECT_EQ(score.attitude.samples_scored, 1281u);
  EXPECT_NEAR(score.attitude.heading_rmse_deg, std::sqrt((320.0 * 1.0 + 640.0 * 25.0 + 321.0 * 9.0) / 1281.0), 1e-6);
  EXPECT_NEAR(score.attitude.inclination_rmse_deg, 0.0, 1e-5);

  ASSERT_TRUE(score.stops.valid) << score.stops.note;
  ASSERT_EQ(score.stops.stops.size(), 2u);
  EXPECT_NEAR(score.stops.final_deviation_deg, 2.0, 1e-9);
  // two stops, mids (5 + 10 - 1/64) / 2 and 22.5 s: slope = 2 deg over their distance in minutes
  const double mid0 = (5.0 + 10.0 - kDt) / 2.0, mid1 = 22.5;
  EXPECT_NEAR(score.stops.drift_rate_deg_per_min, 2.0 / ((mid1 - mid0) / 60.0), 1e-9);
}

}  // namespace
}  // namespace imubench::eval

// The motion script: timeline expansion (the paper's 117 and 105 turns), repeat filling, the
// desk rotation's sense and net turn, the smoothness of the reference, and the seeded shake.
#include <gtest/gtest.h>

#include <cmath>
#include <variant>

#include "imubench/estimator/quaternion.hpp"
#include "imubench/sim/environment.hpp"
#include "imubench/sim/motion.hpp"

namespace imubench::sim {
namespace {

const Eigen::Vector3d kDesk_W(0.1, -0.2, 0.754);

double segmentDuration(const TimedSegment& s) { return s.t_end_s - s.t_start_s; }

void expectContiguousFromZero(const std::vector<TimedSegment>& timeline) {
  ASSERT_FALSE(timeline.empty());
  EXPECT_EQ(timeline.front().t_start_s, 0.0);
  for (std::size_t i = 1; i < timeline.size(); ++i) {
    EXPECT_DOUBLE_EQ(timeline[i].t_start_s, timeline[i - 1].t_end_s) << "segment " << i;
  }
}

TEST(MotionTimeline, PaperNineAxisScriptGives39CyclesAnd117Turns) {
  const MotionScript script = paperDeskRotationScript(670.0);
  const auto timeline = expandTimeline(script);
  expectContiguousFromZero(timeline);
  // rest 5, shake 5, place 3, reference pause 10, then 39 x (rotation 10, pause 6.5)
  ASSERT_EQ(timeline.size(), 4u + 2u * 39u);
  const Phase head[] = {Phase::kRest, Phase::kHandheld, Phase::kPlace, Phase::kPause};
  const double head_s[] = {5.0, 5.0, 3.0, 10.0};
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(timeline[i].phase, head[i]);
    EXPECT_DOUBLE_EQ(segmentDuration(timeline[i]), head_s[i]);
  }
  EXPECT_EQ(timeline[4].phase, Phase::kDeskRotation);
  EXPECT_EQ(timeline[4].cycle, 0);
  EXPECT_EQ(timeline.back().cycle, 38);
  // the 39th cycle ends at 23 + 39 * 16.5 = 666.5 s; its pause is stretched to end at 670 s
  EXPECT_EQ(timeline.back().phase, Phase::kPause);
  EXPECT_NEAR(timeline.back().t_start_s, 660.0, 1e-9);
  EXPECT_DOUBLE_EQ(timeline.back().t_end_s, 670.0);
  EXPECT_NEAR(std::get<PausePhase>(timeline.back().spec).duration_s, 10.0, 1e-9);
  EXPECT_EQ(totalTurns(script), 117);
  EXPECT_DOUBLE_EQ(totalDuration(script), 670.0);
}

TEST(MotionTimeline, PaperSixAxisScriptGives35CyclesAnd105Turns) {
  const MotionScript script = paperDeskRotationScript(615.0);
  const auto timeline = expandTimeline(script);
  expectContiguousFromZero(timeline);
  ASSERT_EQ(timeline.size(), 4u + 2u * 35u);
  // 23 + 35 * 16.5 = 600.5 s: the last pause runs from 594 s to 615 s
  EXPECT_NEAR(segmentDuration(timeline.back()), 21.0, 1e-9);
  EXPECT_DOUBLE_EQ(timeline.back().t_end_s, 615.0);
  EXPECT_EQ(totalTurns(script), 105);
}

TEST(MotionTimeline, RepeatAppendsAPauseWhenTheCycleDoesNotEndWithOne) {
  MotionScript script;
  RepeatBlock block;
  block.phases = {DeskRotationPhase{1.0, 10.0}};
  block.until_s = 38.0;
  script.steps = {RestPhase{5.0}, block};
  auto timeline = expandTimeline(script);
  expectContiguousFromZero(timeline);
  // 5 + 3 x 10 = 35 s, a fourth cycle would end at 45 s > 38 s: a 3 s pause fills the gap
  ASSERT_EQ(timeline.size(), 5u);
  EXPECT_EQ(timeline.back().phase, Phase::kPause);
  EXPECT_DOUBLE_EQ(timeline.back().t_start_s, 35.0);
  EXPECT_DOUBLE_EQ(timeline.back().t_end_s, 38.0);
  EXPECT_EQ(totalTurns(script), 3);

  // a cycle that ends exactly at until_s counts, and nothing is appended
  std::get<RepeatBlock>(script.steps[1]).until_s = 35.0;
  timeline = expandTimeline(script);
  ASSERT_EQ(timeline.size(), 4u);
  EXPECT_DOUBLE_EQ(timeline.back().t_end_s, 35.0);

  // steps after a repeat block continue from until_s
  script.steps.push_back(PausePhase{2.0});
  EXPECT_DOUBLE_EQ(totalDuration(script), 37.0);
}

TEST(MotionTimeline, ValidateRejectsEmptyScriptsEmptyRepeatsAndUntilBeforeTheStart) {
  std::vector<std::string> errors;
  MotionScript{}.validate("motion", errors);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0], "motion.steps: must list at least one phase");

  errors.clear();
  MotionScript script;
  RepeatBlock block;
  block.until_s = 4.0;
  script.steps = {RestPhase{5.0}, block};
  script.validate("motion", errors);
  ASSERT_EQ(errors.size(), 2u);
  EXPECT_EQ(errors[0], "motion.steps[1].phases: must list at least one phase");
  EXPECT_NE(errors[1].find("motion.steps[1].until_s = 4"), std::string::npos) << errors[1];

  errors.clear();
  paperDeskRotationScript(670.0).validate("motion", errors);
  EXPECT_TRUE(errors.empty());
}

// heading of the reference, unwrapped, from t0 to t1
double netYaw(const Trajectory& trajectory, double t0, double t1) {
  double total = 0.0, last = headingRad(trajectory.at(t0).q_WB);
  for (double t = t0; t <= t1; t += 1e-3) {
    const double h = headingRad(trajectory.at(t).q_WB);
    total += wrapPi(h - last);
    last = h;
  }
  return total;
}

TEST(MotionTrajectory, ClockwiseDeskRotationIsANegativeRateAboutWorldUp) {
  MotionScript script;
  script.steps = {RestPhase{1.0}, DeskRotationPhase{2.0, 4.0}, PausePhase{1.0}};
  const Trajectory trajectory(script, 1, kDesk_W);
  // raised cosine: peak rate at mid-phase = 2 x mean = 2 x 2 turns / 4 s = 2 pi rad/s
  const ReferenceState mid = trajectory.at(3.0);
  const Eigen::Vector3d omega_W = mid.q_WB * mid.omega_B;
  EXPECT_NEAR(omega_W.z(), -2.0 * kPi, 1e-9);
  EXPECT_NEAR(omega_W.head<2>().norm(), 0.0, 1e-12);
  EXPECT_NEAR((mid.p_W - kDesk_W).norm(), 0.0, 1e-15);
  // two whole turns: back at the start yaw, net -4 pi
  EXPECT_LT(trajectory.at(6.0).q_WB.angularDistance(Eigen::Quaterniond::Identity()), 1e-12);
  EXPECT_NEAR(netYaw(trajectory, 1.0, 6.0), -4.0 * kPi, 1e-9);

  std::get<DeskRotationPhase>(script.steps[1]).direction = DeskRotationPhase::Direction::kCounterclockwise;
  EXPECT_NEAR(netYaw(Trajectory(script, 1, kDesk_W), 1.0, 6.0), 4.0 * kPi, 1e-9);
}

TEST(MotionTrajectory, PlaceEndsFlatOnTheDeskAtTheReferenceYaw) {
  MotionScript script;
  script.steps = {RestPhase{1.0}, HandheldShakePhase{}, PlacePhase{3.0, 30.0 * kDegToRad}, PausePhase{1.0}};
  const Trajectory trajectory(script, 3, kDesk_W);
  EXPECT_NEAR((trajectory.at(0.5).p_W - kDesk_W).norm(), 0.0, 0.0);
  EXPECT_GT(trajectory.at(6.0).p_W.z() - kDesk_W.z(), 0.05);  // in the air at the end of the shake
  const ReferenceState placed = trajectory.at(9.5);
  EXPECT_NEAR((placed.p_W - kDesk_W).norm(), 0.0, 1e-12);
  const Eigen::Quaterniond flat_at_30(Eigen::AngleAxisd(30.0 * kDegToRad, Eigen::Vector3d::UnitZ()));
  EXPECT_LT(placed.q_WB.angularDistance(flat_at_30), 1e-9);
  EXPECT_NEAR(placed.omega_B.norm() + placed.v_W.norm(), 0.0, 0.0);
}

// Over the whole timeline: every quantity moves by no more than (bound of its derivative) x h
// between samples h apart (no jumps), the analytic rates match finite differences, and every
// phase joins at rest (zero velocity and acceleration on both sides: C2 at the joins).
TEST(MotionTrajectory, ReferenceIsSmoothAndItsDerivativesAreConsistent) {
  MotionScript script;
  RepeatBlock block;
  block.phases = {DeskRotationPhase{}, PausePhase{2.0}};
  block.until_s = 40.0;
  script.steps = {RestPhase{1.0}, HandheldShakePhase{}, PlacePhase{}, PausePhase{1.0}, block};
  const Trajectory trajectory(script, 11, kDesk_W);
  const double h = 2.5e-4, d = 1e-6;
  double max_rate_error = 0.0, max_acc_error = 0.0;
  for (double t = d; t < trajectory.duration() - h; t += h) {
    const ReferenceState a = trajectory.at(t), b = trajectory.at(t + h);
    // no jumps: |omega| < 10 rad/s, |alpha| < 200 rad/s^2, |v| < 2 m/s, |a| < 50 m/s^2
    ASSERT_LT(a.q_WB.angularDistance(b.q_WB), 10.0 * h) << "t = " << t;
    ASSERT_LT((a.omega_B - b.omega_B).norm(), 200.0 * h) << "t = " << t;
    ASSERT_LT((a.p_W - b.p_W).norm(), 2.0 * h) << "t = " << t;
    ASSERT_LT((a.v_W - b.v_W).norm(), 50.0 * h) << "t = " << t;
    // central differences of the analytic pose
    const ReferenceState lo = trajectory.at(t - d), hi = trajectory.at(t + d);
    const Eigen::AngleAxisd step(lo.q_WB.conjugate() * hi.q_WB);
    max_rate_error = std::max(max_rate_error, (step.angle() * step.axis() / (2.0 * d) - a.omega_B).norm());
    max_rate_error = std::max(max_rate_error, ((hi.p_W - lo.p_W) / (2.0 * d) - a.v_W).norm());
    max_acc_error = std::max(max_acc_error, ((hi.omega_B - lo.omega_B) / (2.0 * d) - a.alpha_B).norm());
    max_acc_error = std::max(max_acc_error, ((hi.v_W - lo.v_W) / (2.0 * d) - a.a_W).norm());
  }
  EXPECT_LT(max_rate_error, 1e-6);
  EXPECT_LT(max_acc_error, 1e-5);
  for (const TimedSegment& segment : trajectory.timeline()) {
    for (double t : {segment.t_start_s + 1e-9, segment.t_end_s - 1e-9}) {
      const ReferenceState s = trajectory.at(t);
      EXPECT_LT(s.omega_B.norm() + s.alpha_B.norm() + s.v_W.norm() + s.a_W.norm(), 1e-6) << "t = " << t;
    }
  }
}

TEST(MotionShake, IsReproducibleForASeedAndDiffersForAnother) {
  MotionScript script;
  script.steps = {RestPhase{1.0}, HandheldShakePhase{}, HandheldShakePhase{}};
  const Trajectory a(script, 42, kDesk_W), b(script, 42, kDesk_W), c(script, 43, kDesk_W);
  double max_ab = 0.0, max_ac = 0.0;
  for (double t = 0.0; t <= 11.0; t += 0.01) {
    max_ab = std::max(max_ab, a.at(t).q_WB.angularDistance(b.at(t).q_WB) + (a.at(t).p_W - b.at(t).p_W).norm());
    max_ac = std::max(max_ac, a.at(t).q_WB.angularDistance(c.at(t).q_WB));
  }
  EXPECT_EQ(max_ab, 0.0);
  EXPECT_GT(max_ac, 0.5);
  // the two shakes of one run draw from different streams: their relative motions differ
  const auto relative = [&a](double t0, double t) { return a.at(t0).q_WB.conjugate() * a.at(t0 + t).q_WB; };
  EXPECT_GT(relative(1.0, 2.0).angularDistance(relative(6.0, 2.0)), 0.1);
}

// The calibration shake must show the magnetometer many directions of the field: for each of ten
// seeds the field in B visits at least 6 of the 8 octants, the module tilts past 85 deg, stays
// within 8 cm of the lifted point and moves at about the requested RMS rate.
TEST(MotionShake, CoversManyDirectionsOfTheField) {
  MotionScript script;
  script.steps = {RestPhase{1.0}, HandheldShakePhase{}};
  const Eigen::Vector3d m_W = Environment{}.m_W();
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const Trajectory trajectory(script, seed, kDesk_W);
    bool octant[8] = {};
    double min_up = 1.0, max_offset = 0.0, rate2 = 0.0;
    int n = 0;
    for (double t = 1.5; t < 5.5; t += 0.01, ++n) {
      const ReferenceState s = trajectory.at(t);
      const Eigen::Vector3d h_B = s.q_WB.conjugate() * m_W;
      octant[(h_B.x() > 0) + 2 * (h_B.y() > 0) + 4 * (h_B.z() > 0)] = true;
      min_up = std::min(min_up, (s.q_WB * Eigen::Vector3d::UnitZ()).z());
      max_offset = std::max(max_offset, (s.p_W - kDesk_W - Eigen::Vector3d(0.0, 0.0, 0.15)).norm());
      rate2 += s.omega_B.squaredNorm();
    }
    int visited = 0;
    for (bool o : octant) visited += o;
    EXPECT_GE(visited, 6) << "seed " << seed;
    EXPECT_LT(min_up, std::cos(85.0 * kDegToRad)) << "seed " << seed;
    EXPECT_LT(max_offset, 0.08) << "seed " << seed;
    const double rate_rms_dps = std::sqrt(rate2 / n) * kRadToDeg;
    EXPECT_GT(rate_rms_dps, 120.0) << "seed " << seed;
    EXPECT_LT(rate_rms_dps, 260.0) << "seed " << seed;
  }
}

}  // namespace
}  // namespace imubench::sim

// The motion script: timeline expansion (the paper's 117 and 105 turns), repeat filling, the
// desk rotation's sense and net turn, the smoothness of the reference, the seeded shake, and the
// seeded random handling (determinism, labels, durations, continuity).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <variant>
#include <vector>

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
  const auto timeline = expandTimeline(script, 1);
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
  EXPECT_EQ(totalTurns(script, 1), 117);
  EXPECT_DOUBLE_EQ(totalDuration(script), 670.0);
}

TEST(MotionTimeline, PaperSixAxisScriptGives35CyclesAnd105Turns) {
  const MotionScript script = paperDeskRotationScript(615.0);
  const auto timeline = expandTimeline(script, 1);
  expectContiguousFromZero(timeline);
  ASSERT_EQ(timeline.size(), 4u + 2u * 35u);
  // 23 + 35 * 16.5 = 600.5 s: the last pause runs from 594 s to 615 s
  EXPECT_NEAR(segmentDuration(timeline.back()), 21.0, 1e-9);
  EXPECT_DOUBLE_EQ(timeline.back().t_end_s, 615.0);
  EXPECT_EQ(totalTurns(script, 1), 105);
}

TEST(MotionTimeline, RepeatAppendsAPauseWhenTheCycleDoesNotEndWithOne) {
  MotionScript script;
  RepeatBlock block;
  block.phases = {DeskRotationPhase{1.0, 10.0}};
  block.until_s = 38.0;
  script.steps = {RestPhase{5.0}, block};
  auto timeline = expandTimeline(script, 1);
  expectContiguousFromZero(timeline);
  // 5 + 3 x 10 = 35 s, a fourth cycle would end at 45 s > 38 s: a 3 s pause fills the gap
  ASSERT_EQ(timeline.size(), 5u);
  EXPECT_EQ(timeline.back().phase, Phase::kPause);
  EXPECT_DOUBLE_EQ(timeline.back().t_start_s, 35.0);
  EXPECT_DOUBLE_EQ(timeline.back().t_end_s, 38.0);
  EXPECT_EQ(totalTurns(script, 1), 3);

  // a cycle that ends exactly at until_s counts, and nothing is appended
  std::get<RepeatBlock>(script.steps[1]).until_s = 35.0;
  timeline = expandTimeline(script, 1);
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
void expectSmoothAndJoinedAtRest(const Trajectory& trajectory) {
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

TEST(MotionTrajectory, ReferenceIsSmoothAndItsDerivativesAreConsistent) {
  MotionScript script;
  RepeatBlock block;
  block.phases = {DeskRotationPhase{}, PausePhase{2.0}};
  block.until_s = 40.0;
  script.steps = {RestPhase{1.0}, HandheldShakePhase{}, PlacePhase{}, PausePhase{1.0}, block};
  expectSmoothAndJoinedAtRest(Trajectory(script, 11, kDesk_W));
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

// rest, then each new phase type once: the labels and lengths of the timeline
TEST(MotionTimeline, NewPhaseTypesCarryTheirLabels) {
  MotionScript script;
  script.steps = {RestPhase{1.0}, TurntablePhase{}, FreeAccelerationPhase{}, DeskTranslationPhase{},
                  TiltPhase{}, Figure8Phase{}};
  const auto timeline = expandTimeline(script, 1);
  expectContiguousFromZero(timeline);
  ASSERT_EQ(timeline.size(), 6u);
  const Phase labels[] = {Phase::kRest, Phase::kTurntable, Phase::kFreeAcceleration,
                          Phase::kFreeAcceleration, Phase::kTilt, Phase::kFigure8};
  const double lengths_s[] = {1.0, 60.0, 10.0, 10.0, 20.0, 20.0};
  for (std::size_t i = 0; i < timeline.size(); ++i) {
    EXPECT_EQ(timeline[i].phase, labels[i]) << "segment " << i;
    EXPECT_DOUBLE_EQ(segmentDuration(timeline[i]), lengths_s[i]) << "segment " << i;
  }
  EXPECT_EQ(phaseName(Phase::kFreeAcceleration), "free_acceleration");
  EXPECT_DOUBLE_EQ(totalDuration(script), 121.0);
  std::vector<std::string> errors;
  script.validate("motion", errors);
  EXPECT_TRUE(errors.empty()) << errors.front();
}

TEST(MotionTimeline, ValidateRejectsPeriodsLongerThanHalfThePhaseAndExcursionsBelowTheLift) {
  MotionScript script;
  FreeAccelerationPhase accel;
  accel.accel_rms_mps2 = 20.0;
  accel.bandwidth_hz = 1.0;
  RepeatBlock block;
  block.until_s = 100.0;
  block.phases = {TiltPhase{20.0, 30.0 * kDegToRad, 10.0}, TiltPhase{20.0, 30.0 * kDegToRad, 10.5}};
  script.steps = {DeskTranslationPhase{3.0, 0.1, 2.0}, accel, block};
  std::vector<std::string> errors;
  script.validate("motion", errors);
  ASSERT_EQ(errors.size(), 3u);
  EXPECT_EQ(errors[0].rfind("motion.steps[0].period_s = 2: must be <= duration_s / 2 = 1.5 s", 0), 0u)
      << errors[0];
  // bound 2 x 4 x (20 / sqrt 3 x sqrt(1/2)) / pi^2 = 6.62 m above a 0.2 m lift
  EXPECT_EQ(errors[1].rfind("motion.steps[1].accel_rms_mps2 = 20 at bandwidth_hz = 1 can move the module 6.6", 0), 0u)
      << errors[1];
  EXPECT_EQ(errors[2].rfind("motion.steps[2].phases[1].period_s = 10.5", 0), 0u) << errors[2];
}

TEST(MotionTrajectory, TurntableSpinsAtTheConfiguredRateAboutWorldUp) {
  MotionScript script;
  script.steps = {RestPhase{1.0}, PlacePhase{1.0, 40.0 * kDegToRad}, TurntablePhase{20.0, -30.0 * kDegToRad, 2.0},
                  PausePhase{1.0}};
  const Trajectory trajectory(script, 1, kDesk_W);
  for (double t = 5.0; t <= 20.0; t += 0.5) {  // between the ramps (2 s to 20 s)
    const ReferenceState s = trajectory.at(t);
    const Eigen::Vector3d omega_W = s.q_WB * s.omega_B;
    ASSERT_NEAR(omega_W.z(), -30.0 * kDegToRad, 1e-12) << "t = " << t;
    ASSERT_NEAR(omega_W.head<2>().norm() + s.alpha_B.norm(), 0.0, 1e-12) << "t = " << t;
    ASSERT_NEAR((s.p_W - kDesk_W).norm(), 0.0, 1e-15);
  }
  // net angle = rate x (duration - ramp) (the ramps are symmetric): -30 x 18 = -540 deg
  EXPECT_NEAR(netYaw(trajectory, 2.0, 22.0), -540.0 * kDegToRad, 1e-9);
}

// RMS of |a| over [t0, t1] sampled at 1 ms, and the largest |omega|
struct MotionStats {
  double accel_rms_mps2 = 0.0, rate_max_rad_s = 0.0;
};
MotionStats statsOver(const Trajectory& trajectory, double t0, double t1) {
  MotionStats out;
  int n = 0;
  for (double t = t0; t < t1; t += 1e-3, ++n) {
    const ReferenceState s = trajectory.at(t);
    out.accel_rms_mps2 += s.a_W.squaredNorm();
    out.rate_max_rad_s = std::max(out.rate_max_rad_s, s.omega_B.norm());
  }
  out.accel_rms_mps2 = std::sqrt(out.accel_rms_mps2 / n);
  return out;
}

TEST(MotionTrajectory, FreeAccelerationHasTheConfiguredRmsLittleRotationAndReturnsToTheStart) {
  FreeAccelerationPhase accel;
  accel.duration_s = 32.0;
  accel.accel_rms_mps2 = 4.0;
  MotionScript script;
  script.steps = {RestPhase{1.0}, accel, PausePhase{1.0}};
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const Trajectory trajectory(script, seed, kDesk_W);
    const MotionStats stats = statsOver(trajectory, 2.0, 32.0);
    // the plateau between the 1 s ramps is 2 s to 32 s: RMS exact up to the 1 ms sampling
    EXPECT_NEAR(stats.accel_rms_mps2, 4.0, 1e-3) << "seed " << seed;
    EXPECT_LT(stats.rate_max_rad_s, 4.0 * accel.rotation_rms) << "seed " << seed;
    double min_height = 1.0;
    for (double t = 1.0; t < 33.0; t += 1e-2) min_height = std::min(min_height, trajectory.at(t).p_W.z() - kDesk_W.z());
    EXPECT_GE(min_height, -1e-12) << "seed " << seed;
    const ReferenceState end = trajectory.at(33.5);
    EXPECT_NEAR((end.p_W - kDesk_W).norm(), 0.0, 1e-12);
    EXPECT_LT(end.q_WB.angularDistance(Eigen::Quaterniond::Identity()), 1e-12);
  }
  // another seed, another shake; the same seed, the same one
  const Trajectory a(script, 7, kDesk_W), b(script, 7, kDesk_W), c(script, 8, kDesk_W);
  EXPECT_EQ((a.at(10.0).p_W - b.at(10.0).p_W).norm(), 0.0);
  EXPECT_GT((a.at(10.0).p_W - c.at(10.0).p_W).norm(), 1e-3);
}

TEST(MotionTrajectory, DeskTranslationSlidesFlatAlongItsDirectionAndReturns) {
  MotionScript script;
  script.steps = {RestPhase{1.0}, DeskTranslationPhase{10.0, 0.1, 2.0, 90.0 * kDegToRad}, PausePhase{1.0}};
  const Trajectory trajectory(script, 1, kDesk_W);
  double max_y = 0.0;
  for (double t = 1.0; t <= 11.0; t += 1e-3) {
    const ReferenceState s = trajectory.at(t);
    ASSERT_LT(s.q_WB.angularDistance(Eigen::Quaterniond::Identity()) + s.omega_B.norm(), 1e-15);
    ASSERT_NEAR(s.p_W.x() - kDesk_W.x(), 0.0, 1e-15);
    ASSERT_NEAR(s.p_W.z() - kDesk_W.z(), 0.0, 1e-15);
    max_y = std::max(max_y, s.p_W.y() - kDesk_W.y());
  }
  // full amplitude between the ramps: at t = 1 + 2.5 s, sin(2 pi 2.5 / 2) = 1
  EXPECT_NEAR(max_y, 0.1, 1e-6);
  EXPECT_NEAR(trajectory.at(3.5).p_W.y() - kDesk_W.y(), 0.1, 1e-12);
  EXPECT_NEAR((trajectory.at(11.5).p_W - kDesk_W).norm(), 0.0, 1e-12);
}

double tiltFromUp(const Eigen::Quaterniond& q_WB) {
  return std::acos(std::clamp((q_WB * Eigen::Vector3d::UnitZ()).z(), -1.0, 1.0));
}

TEST(MotionTrajectory, TiltReachesMaxTiltInEveryDirectionAndReturnsLevel) {
  MotionScript script;
  script.steps = {RestPhase{1.0}, TiltPhase{40.0, 30.0 * kDegToRad, 10.0}, PausePhase{1.0}};
  const Trajectory trajectory(script, 1, kDesk_W);
  double max_tilt = 0.0, min_tilt = kPi;
  bool quadrant[4] = {};
  for (double t = 11.0; t <= 31.0; t += 1e-2) {  // between the ramps
    const Eigen::Vector3d up_B = trajectory.at(t).q_WB * Eigen::Vector3d::UnitZ();
    const double tilt = tiltFromUp(trajectory.at(t).q_WB);
    max_tilt = std::max(max_tilt, tilt);
    min_tilt = std::min(min_tilt, tilt);
    quadrant[(up_B.x() > 0) + 2 * (up_B.y() > 0)] = true;
  }
  // cos(tilt) = cos(c cos u) cos(c sin u): c on the axes, acos(cos^2(c / sqrt 2)) = 29.6 deg between
  EXPECT_NEAR(max_tilt * kRadToDeg, 30.0, 1e-3);
  EXPECT_NEAR(min_tilt * kRadToDeg, std::acos(std::pow(std::cos(30.0 / std::sqrt(2.0) * kDegToRad), 2)) * kRadToDeg,
              1e-2);
  for (bool q : quadrant) EXPECT_TRUE(q);
  EXPECT_LT(tiltFromUp(trajectory.at(41.5).q_WB), 1e-12);
  EXPECT_NEAR((trajectory.at(20.0).p_W - kDesk_W).norm(), 0.0, 1e-15);
}

TEST(MotionTrajectory, Figure8ShowsTheFieldFromAllOctantsAndEndsOnTheStartPoint) {
  MotionScript script;
  script.steps = {RestPhase{1.0}, Figure8Phase{}, PausePhase{1.0}};
  const Trajectory trajectory(script, 1, kDesk_W);
  const Eigen::Vector3d m_W = Environment{}.m_W();
  bool octant[8] = {};
  double max_offset = 0.0;
  for (double t = 1.0; t <= 21.0; t += 1e-2) {
    const ReferenceState s = trajectory.at(t);
    const Eigen::Vector3d h_B = s.q_WB.conjugate() * m_W;
    octant[(h_B.x() > 0) + 2 * (h_B.y() > 0) + 4 * (h_B.z() > 0)] = true;
    max_offset = std::max(max_offset, (s.p_W - kDesk_W).norm());
  }
  for (int o = 0; o < 8; ++o) EXPECT_TRUE(octant[o]) << "octant " << o;
  // centre 0.25 m up, half-width 0.2 m, half-height 0.1 m
  EXPECT_LT(max_offset, std::hypot(0.2, 0.35) + 1e-9);
  EXPECT_GT(max_offset, 0.3);
  const ReferenceState end = trajectory.at(21.5);
  EXPECT_NEAR((end.p_W - kDesk_W).norm(), 0.0, 1e-12);
  EXPECT_LT(tiltFromUp(end.q_WB), 1e-12);  // level again, turned about the vertical only
}

TEST(MotionTrajectory, VibrationAddsASinusoidOfTheConfiguredPeakAccelerationAlongItsAxis) {
  PausePhase shaken{4.0};
  shaken.vibration.accel_amplitude_mps2 = 2.0;
  shaken.vibration.frequency_hz = 25.0;
  shaken.vibration.axis = Vibration::Axis::kY;
  MotionScript script;
  script.steps = {RestPhase{1.0}, shaken, PausePhase{1.0}};
  const Trajectory trajectory(script, 1, kDesk_W);
  double peak = 0.0;
  for (double t = 1.2; t < 4.8; t += 1e-4) {  // between the 0.2 s fades
    const ReferenceState s = trajectory.at(t);
    peak = std::max(peak, std::abs(s.a_W.y()));
    ASSERT_NEAR(std::abs(s.a_W.x()) + std::abs(s.a_W.z()) + s.omega_B.norm(), 0.0, 1e-15);
  }
  EXPECT_NEAR(peak, 2.0, 1e-3);
  // displacement amplitude a / w^2 = 2 / (50 pi)^2 = 81 um
  EXPECT_NEAR(trajectory.at(1.41).p_W.y() - kDesk_W.y(), 2.0 / std::pow(50.0 * kPi, 2), 1e-12);  // sin = 1
  EXPECT_EQ(trajectory.phaseAt(3.0), Phase::kPause);
  EXPECT_NEAR((trajectory.at(5.5).p_W - kDesk_W).norm(), 0.0, 1e-15);
}

// The smoothness check of the reference over a script of every new phase type, one vibrating.
TEST(MotionTrajectory, NewPhasesAreSmoothAndJoinAtRest) {
  MotionScript script;
  TiltPhase tilt{6.0, 30.0 * kDegToRad, 2.0};
  tilt.vibration.accel_amplitude_mps2 = 1.0;
  script.steps = {RestPhase{0.5}, TurntablePhase{6.0, 90.0 * kDegToRad, 1.0}, FreeAccelerationPhase{6.0},
                  DeskTranslationPhase{4.0, 0.1, 1.0}, tilt, Figure8Phase{8.0}, PausePhase{0.5}};
  expectSmoothAndJoinedAtRest(Trajectory(script, 4, kDesk_W));
}

// ---- random_handling: a seeded mixture of the phases above ----

MotionScript handlingScript(double duration_s, std::uint64_t seed_offset = 0) {
  RandomHandlingBlock handling;
  handling.duration_s = duration_s;
  handling.seed_offset = seed_offset;
  MotionScript script;
  script.steps = {RestPhase{1.0}, handling, PausePhase{1.0}};
  return script;
}

// the label each phase type must carry (written out here, not taken from the code under test)
Phase expectedLabel(const BasicPhase& spec) {
  switch (spec.index()) {
    case 0: return Phase::kRest;
    case 1: return Phase::kHandheld;
    case 2: return Phase::kPlace;
    case 3: return Phase::kDeskRotation;
    case 4: return Phase::kPause;
    case 5: return Phase::kTurntable;
    case 6: return Phase::kFreeAcceleration;  // free_acceleration
    case 7: return Phase::kFreeAcceleration;  // desk_translation
    case 8: return Phase::kTilt;
    default: return Phase::kFigure8;
  }
}

TEST(MotionRandomHandling, DurationsAddUpAndEverySegmentCarriesItsLabel) {
  const MotionScript script = handlingScript(600.0);
  const auto timeline = expandTimeline(script, 7);
  expectContiguousFromZero(timeline);
  EXPECT_NEAR(timeline.back().t_end_s, 602.0, 1e-9);
  EXPECT_DOUBLE_EQ(totalDuration(script), 602.0);  // the seed does not change the length
  const Trajectory trajectory(script, 7, kDesk_W);
  ASSERT_EQ(trajectory.timeline().size(), timeline.size());
  bool seen[10] = {};
  double drawn_s = 0.0;
  std::size_t drawn = 0;
  for (std::size_t i = 0; i < timeline.size(); ++i) {
    const TimedSegment& s = timeline[i];
    EXPECT_EQ(s.phase, expectedLabel(s.spec)) << "segment " << i;
    EXPECT_EQ(trajectory.phaseAt(0.5 * (s.t_start_s + s.t_end_s)), s.phase) << "segment " << i;
    if (s.step_index != 1) continue;
    drawn_s += segmentDuration(s);
    seen[s.spec.index()] = true;
    if (std::holds_alternative<PlacePhase>(s.spec)) {  // a place follows every shake, and only a shake
      ASSERT_GT(i, 0u);
      EXPECT_TRUE(std::holds_alternative<HandheldShakePhase>(timeline[i - 1].spec)) << "segment " << i;
      EXPECT_DOUBLE_EQ(segmentDuration(s), 3.0);
      continue;
    }
    if (std::holds_alternative<HandheldShakePhase>(s.spec)) {
      ASSERT_LT(i + 1, timeline.size());
      EXPECT_TRUE(std::holds_alternative<PlacePhase>(timeline[i + 1].spec)) << "segment " << i;
    }
    ++drawn;
    // drawn lengths within [5, 15] s; the last one absorbs the rest, up to 15 + 5 s
    const bool last = i + 2 == timeline.size() || (i + 3 == timeline.size() && std::holds_alternative<PlacePhase>(timeline[i + 1].spec));
    EXPECT_GE(segmentDuration(s), last ? 0.0 : 5.0 - 1e-12) << "segment " << i;
    EXPECT_LE(segmentDuration(s), last ? 20.0 : 15.0 + 1e-12) << "segment " << i;
  }
  EXPECT_NEAR(drawn_s, 600.0, 1e-9);
  EXPECT_GT(drawn, 600u / 15u);
  // with equal weights, 60-odd draws show every motion (rest is not one of them)
  for (std::size_t k = 1; k < 10; ++k) EXPECT_TRUE(seen[k]) << "phase type " << k;
  EXPECT_FALSE(seen[0]);
}

TEST(MotionRandomHandling, SameSeedSameBitsAnotherSeedOrOffsetAnotherMotion) {
  const MotionScript script = handlingScript(60.0), shifted = handlingScript(60.0, 1);
  const Trajectory a(script, 42, kDesk_W), b(script, 42, kDesk_W), c(script, 43, kDesk_W), d(shifted, 42, kDesk_W);
  double max_ab = 0.0, max_ac = 0.0, max_ad = 0.0;
  for (double t = 0.0; t <= 62.0; t += 0.01) {
    const ReferenceState sa = a.at(t), sb = b.at(t);
    max_ab = std::max({max_ab, (sa.q_WB.coeffs() - sb.q_WB.coeffs()).cwiseAbs().maxCoeff(),
                       (sa.p_W - sb.p_W).cwiseAbs().maxCoeff(),
                       (sa.a_W - sb.a_W).cwiseAbs().maxCoeff(), (sa.alpha_B - sb.alpha_B).cwiseAbs().maxCoeff()});
    max_ac = std::max(max_ac, sa.q_WB.angularDistance(c.at(t).q_WB) + (sa.p_W - c.at(t).p_W).norm());
    max_ad = std::max(max_ad, sa.q_WB.angularDistance(d.at(t).q_WB) + (sa.p_W - d.at(t).p_W).norm());
  }
  EXPECT_EQ(max_ab, 0.0);
  EXPECT_GT(max_ac, 0.5);
  EXPECT_GT(max_ad, 0.5);
  ASSERT_EQ(a.timeline().size(), b.timeline().size());
  for (std::size_t i = 0; i < a.timeline().size(); ++i) {
    EXPECT_EQ(a.timeline()[i].t_end_s, b.timeline()[i].t_end_s);
    EXPECT_EQ(a.timeline()[i].phase, b.timeline()[i].phase);
  }
}

// Every drawn segment starts and ends at rest, flat on the desk, so any order is reachable; the
// reference has no jumps and is C2 at the joins.
TEST(MotionRandomHandling, IsSmoothAndEverySegmentJoinsFlatOnTheDesk) {
  const MotionScript script = handlingScript(90.0, 3);
  const Trajectory trajectory(script, 5, kDesk_W);
  for (const TimedSegment& segment : trajectory.timeline()) {
    if (segment.phase == Phase::kHandheld) continue;  // ends in the air; the place after it sets it down
    const ReferenceState s = trajectory.at(segment.t_end_s);
    EXPECT_LT((s.p_W - kDesk_W).norm(), 1e-9) << "t = " << segment.t_end_s;
    EXPECT_LT(tiltFromUp(s.q_WB), 1e-9) << "t = " << segment.t_end_s;
  }
  expectSmoothAndJoinedAtRest(trajectory);
}

TEST(MotionRandomHandling, WeightsSelectTheMotionsAndShortBlocksArePauses) {
  RandomHandlingBlock only_tilts;
  only_tilts.duration_s = 50.0;
  only_tilts.weights = HandlingMix{0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0};
  MotionScript script;
  script.steps = {only_tilts};
  const auto timeline = expandTimeline(script, 3);
  ASSERT_GE(timeline.size(), 3u);
  for (const TimedSegment& s : timeline) {
    const auto* tilt = std::get_if<TiltPhase>(&s.spec);
    ASSERT_NE(tilt, nullptr);
    EXPECT_LE(tilt->period_s, 0.5 * tilt->duration_s);  // the tilt's own rule holds
    EXPECT_GE(tilt->max_tilt, 10.0 * kDegToRad);
    EXPECT_LE(tilt->max_tilt, 30.0 * kDegToRad);
  }
  std::vector<std::string> errors;
  script.validate("motion", errors);
  EXPECT_TRUE(errors.empty());
  // shorter than one segment: a single pause
  only_tilts.duration_s = 3.0;
  script.steps = {only_tilts};
  const auto short_timeline = expandTimeline(script, 3);
  ASSERT_EQ(short_timeline.size(), 1u);
  EXPECT_EQ(short_timeline[0].phase, Phase::kPause);
  EXPECT_DOUBLE_EQ(short_timeline[0].t_end_s, 3.0);
}

TEST(MotionRandomHandling, ValidateRejectsNoWeightAndMaxBelowMin) {
  RandomHandlingBlock bad;
  bad.weights = HandlingMix{0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  bad.min_segment_s = 10.0;
  bad.max_segment_s = 8.0;
  MotionScript script;
  script.steps = {bad};
  std::vector<std::string> errors;
  script.validate("motion", errors);
  ASSERT_EQ(errors.size(), 2u);
  EXPECT_NE(errors[0].find("motion.steps[0].max_segment_s = 8: must be >= min_segment_s = 10"), std::string::npos)
      << errors[0];
  EXPECT_NE(errors[1].find("motion.steps[0].weights"), std::string::npos) << errors[1];
}

}  // namespace
}  // namespace imubench::sim

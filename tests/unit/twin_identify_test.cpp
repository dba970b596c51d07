// What twin/ identifies from a log, on hand-made streams whose answer is known: the rest segments,
// the white noise, bias, quantisation and held-magnetometer rate at rest, the field against
// gravity, the magnetometer's iron against a reference, the reference's clock offset, rotation and
// lever arm, the magnetometer's latency, a magnet attached for a while (a hard-iron window), a
// dipole in the residual field, and the reference's own noise at rest.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "imubench/core/params.hpp"
#include "imubench/twin/dipole_fit.hpp"
#include "imubench/twin/hard_iron_window.hpp"
#include "imubench/twin/mag_latency.hpp"
#include "imubench/twin/mag_reference_fit.hpp"
#include "imubench/twin/noise_profile.hpp"
#include "imubench/twin/reference_alignment.hpp"
#include "imubench/twin/reference_noise.hpp"
#include "imubench/twin/rest_segments.hpp"
#include "imubench/twin/still_at_rest.hpp"

namespace imubench::twin {
namespace {

constexpr double kRate_hz = 2000.0 / 7.0;  // BROAD's
constexpr double kDt_s = 1.0 / kRate_hz;
const Eigen::Vector3d kGravity_W(0.0, 0.0, -9.81);

/// Three independent normal draws of standard deviation std, in order.
Eigen::Vector3d gaussian(std::mt19937_64& rng, double std) {
  std::normal_distribution<double> unit(0.0, std);
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) v[i] = unit(rng);
  return v;
}

/// rest (rows < a), a fast rotation about z (a <= rows < b), rest again: white noise of known std,
/// a gyro bias, a field of 48 uT at 60 deg inclination held for 3 rows of 4 (71.4 Hz).
struct RestStream {
  std::vector<ImuSample> imu;
  Eigen::Vector3d gyro_bias{0.01, -0.02, 0.005};
  double gyro_std = 0.004, acc_std = 0.03, mag_std = 0.4;
  std::size_t a = 0, b = 0;
};
RestStream restStream(double rest1_s, double motion_s, double rest2_s) {
  RestStream s;
  s.a = static_cast<std::size_t>(rest1_s * kRate_hz);
  s.b = s.a + static_cast<std::size_t>(motion_s * kRate_hz);
  const std::size_t n = s.b + static_cast<std::size_t>(rest2_s * kRate_hz);
  std::mt19937_64 rng(7);
  const auto noise = [&](double std) { return gaussian(rng, std); };
  const double incl = 60.0 * kDegToRad;
  const Eigen::Vector3d h_W(0.0, 48.0 * std::cos(incl), -48.0 * std::sin(incl));
  Eigen::Vector3d held_mag = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < n; ++k) {
    ImuSample x;
    x.t_s = static_cast<double>(k) * kDt_s;
    const bool moving = k >= s.a && k < s.b;
    x.gyr_B = s.gyro_bias + noise(s.gyro_std) + (moving ? Eigen::Vector3d(0.0, 0.0, 3.0 * std::sin(x.t_s * 5.0)) : Eigen::Vector3d::Zero());
    x.acc_B = -kGravity_W + noise(s.acc_std) + (moving ? Eigen::Vector3d(2.0 * std::sin(x.t_s * 7.0), 0.0, 0.0) : Eigen::Vector3d::Zero());
    x.fresh = kGyrFresh | kAccFresh;
    if (k % 4 == 0) {
      held_mag = h_W + noise(s.mag_std);
      x.fresh |= kMagFresh;
    }
    x.mag_B = held_mag;
    s.imu.push_back(x);
  }
  return s;
}

TEST(RestSegments, FindsBothRestsTrimmedAndNotTheMotion) {
  const RestStream s = restStream(12.0, 6.0, 10.0);
  const std::vector<RowRange> rests = findRestSegments(s.imu, kDt_s);
  ASSERT_EQ(rests.size(), 2u);
  const double trim = RestParams{}.trim_s + 0.5 * RestParams{}.window_s;  // the window reaches into the motion
  EXPECT_NEAR(static_cast<double>(rests[0].first) * kDt_s, RestParams{}.window_s / 2 + RestParams{}.trim_s, 0.02);
  EXPECT_NEAR(static_cast<double>(rests[0].last) * kDt_s, 12.0 - trim, 0.02);
  EXPECT_NEAR(static_cast<double>(rests[1].first) * kDt_s, 18.0 + trim, 0.02);
  const RestStream short_rest = restStream(4.0, 6.0, 3.0);  // shorter than min_duration_s once trimmed
  EXPECT_TRUE(findRestSegments(short_rest.imu, kDt_s).empty());
}

TEST(NoiseProfile, ReadsWhiteNoiseBiasFieldAndTheHeldMagnetometerRate) {
  const RestStream s = restStream(30.0, 6.0, 20.0);
  const NoiseProfile p = identifyNoise(s.imu, kDt_s, findRestSegments(s.imu, kDt_s));
  for (int i = 0; i < 3; ++i) {
    // density = std / sqrt(rate)
    EXPECT_NEAR(p.gyro.noise_density[i].value, s.gyro_std / std::sqrt(kRate_hz), 0.02 * s.gyro_std / std::sqrt(kRate_hz));
    EXPECT_NEAR(p.accel.noise_density[i].value, s.acc_std / std::sqrt(kRate_hz), 0.02 * s.acc_std / std::sqrt(kRate_hz));
    EXPECT_NEAR(p.mag.noise_density[i].value, s.mag_std / std::sqrt(kRate_hz / 4.0), 0.05 * s.mag_std / std::sqrt(kRate_hz / 4.0));
    EXPECT_GT(p.gyro.noise_density[i].uncertainty, 0.0);
    EXPECT_LT(p.gyro.noise_density[i].uncertainty, 0.02 * p.gyro.noise_density[i].value);
    EXPECT_NEAR(p.gyro.mean[i].value, s.gyro_bias[i], 4.0 * p.gyro.mean[i].uncertainty + 1e-4);
    EXPECT_EQ(p.gyro.quantisation[i].value, 0.0);  // not quantised
    // the Allan white-noise read-off agrees with the block figure
    EXPECT_NEAR(p.gyro.allan[i].white_noise_density, p.gyro.noise_density[i].value, 0.05 * p.gyro.noise_density[i].value);
  }
  EXPECT_NEAR(p.mag_rate_hz.value, kRate_hz / 4.0, 0.01);
  EXPECT_NEAR(p.acc_norm_mps2.value, 9.81, 0.005);
  EXPECT_NEAR(p.field_norm_uT.value, 48.0, 0.1);
  EXPECT_NEAR(p.inclination_rad.value * kRadToDeg, 60.0, 0.2);
  EXPECT_THROW(identifyNoise(s.imu, kDt_s, {}), std::invalid_argument);
}

TEST(NoiseProfile, QuantisationStepIsTheSmallestStepBetweenReadings) {
  std::vector<double> v;
  for (int i = -40; i < 40; i += 3) v.push_back(0.061 * i);  // steps of 3 LSB of 0.061
  v.push_back(0.0);                                         // and one of 1 LSB from -0.061
  EXPECT_NEAR(quantisationStep(v), 0.061, 1e-9);
  EXPECT_EQ(quantisationStep({1.0}), 0.0);
}

/// A soft iron of det 1, off-diagonal and not symmetric.
Eigen::Matrix3d softIron() {
  Eigen::Matrix3d W;
  W << 1.05, 0.03, -0.02, 0.01, 0.97, 0.04, -0.03, 0.02, 1.0;
  return W / std::cbrt(W.determinant());
}

/// Attitudes spread over the sphere with time: a slow tumble.
Eigen::Quaterniond tumble(double t) {
  return Eigen::AngleAxisd(0.7 * t, Eigen::Vector3d::UnitZ()) *
         Eigen::AngleAxisd(1.3 * std::sin(0.31 * t), Eigen::Vector3d::UnitX()) *
         Eigen::AngleAxisd(0.23 * t, Eigen::Vector3d::UnitY());
}

/// Attitudes spread over the sphere (a slow tumble), the sensor's readings of e through W, V.
TEST(MagReferenceFit, RecoversSoftAndHardIronAndTheFieldAgainstTheTruth) {
  const Eigen::Matrix3d W = softIron();
  const Eigen::Vector3d V(12.0, -7.0, 3.0), e(0.0, 20.0, -42.0);
  std::mt19937_64 rng(3);
  std::vector<ImuSample> imu;
  std::vector<Eigen::Quaterniond> q;
  for (int k = 0; k < 4000; ++k) {
    const double t = k * 0.01;
    const Eigen::Quaterniond q_WS = tumble(t);
    ImuSample x;
    x.t_s = t;
    x.fresh = kAllFresh;
    x.mag_B = W * (q_WS.conjugate() * e) + V + gaussian(rng, 0.3);
    if (k % 50 == 0) x.mag_B += Eigen::Vector3d(40.0, 0.0, 0.0);  // a disturbed reading now and then
    imu.push_back(x);
    q.push_back(q_WS);
  }
  const MagReferenceFit fit = fitMagAgainstReference(imu, q, {});
  EXPECT_LT((fit.soft_iron - W).cwiseAbs().maxCoeff(), 0.005);
  EXPECT_LT((fit.hard_iron_uT - V).norm(), 0.1);
  EXPECT_NEAR(fit.field_norm_uT.value, e.norm(), 0.1);
  EXPECT_NEAR(fit.inclination_rad.value, std::asin(42.0 / e.norm()), 0.002);
  EXPECT_NEAR(fit.declination_rad.value, 0.0, 0.002);
  EXPECT_EQ(fit.readings, 4000u);
  EXPECT_LE(fit.kept, 4000u - 80u);  // the 80 disturbed readings are left out
  for (int i = 0; i < 3; ++i) {
    EXPECT_GT(fit.hard_iron[i].uncertainty, 0.0);
    EXPECT_LT(std::abs(fit.hard_iron[i].value - V[i]), 5.0 * fit.hard_iron[i].uncertainty + 0.02);
    EXPECT_NEAR(fit.residual_rms_uT[i].value, 0.3, 0.03);
  }
  // the residual field in W of the truth-consistent readings is the noise
  const std::vector<Eigen::Vector3d> r = residualField_W(imu, q, fit);
  EXPECT_LT(r[1].norm(), 2.0);
  EXPECT_GT(r[50].norm(), 30.0);
  EXPECT_THROW(fitMagAgainstReference(std::span(imu).first(40), std::span(q).first(40), {}), std::invalid_argument);
}

/// A known marker motion: rotation about all axes, a translation.
Eigen::Quaterniond markerAttitude(double t) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(1.0 * std::sin(2.1 * t), Eigen::Vector3d::UnitZ())) *
         Eigen::Quaterniond(Eigen::AngleAxisd(0.6 * std::sin(3.3 * t + 0.4), Eigen::Vector3d::UnitX())) *
         Eigen::Quaterniond(Eigen::AngleAxisd(0.5 * std::sin(2.7 * t + 1.0), Eigen::Vector3d::UnitY()));
}
Eigen::Vector3d markerPosition(double t) {
  return {0.3 * std::sin(1.9 * t), 0.2 * std::cos(2.3 * t), 1.0 + 0.1 * std::sin(3.1 * t)};
}
Eigen::Vector3d markerRate_M(double t) {
  const double h = 1e-5;
  const Eigen::AngleAxisd d(markerAttitude(t - h).conjugate() * markerAttitude(t + h));
  return d.angle() * d.axis() / (2.0 * h);
}

TEST(ReferenceAlignment, FindsTheClockOffsetTheRotationAndTheLeverArm) {
  const double offset_s = 0.012;  // reference clock minus IMU clock
  const Eigen::Matrix3d R_MS = Eigen::AngleAxisd(3.0 * kDegToRad, Eigen::Vector3d(1, 2, 0).normalized()).toRotationMatrix();
  const Eigen::Matrix3d R_SM = R_MS.transpose();
  const Eigen::Vector3d lever_S(0.02, -0.015, 0.03), gyro_bias(0.01, 0.0, -0.01), accel_bias(0.05, -0.1, 0.02);
  std::mt19937_64 rng(5);
  sim::RecordedPoses poses;
  std::vector<ImuSample> imu;
  const double h = 1e-4;
  for (int k = 0; k < static_cast<int>(24.0 * kRate_hz); ++k) {
    const double t = k * kDt_s;
    poses.t_s.push_back(t);
    poses.q_WM.push_back(markerAttitude(t - offset_s));  // the reference row at t saw the instant t - offset
    poses.p_W.push_back(markerPosition(t - offset_s) + gaussian(rng, 2e-4));
    const Eigen::Vector3d omega_S = R_SM * markerRate_M(t);
    const Eigen::Vector3d alpha_S = R_SM * (markerRate_M(t + h) - markerRate_M(t - h)) / (2.0 * h);
    const Eigen::Vector3d a_W = (markerPosition(t + h) - 2.0 * markerPosition(t) + markerPosition(t - h)) / (h * h);
    ImuSample x;
    x.t_s = t;
    x.fresh = kAllFresh;
    x.gyr_B = omega_S + gyro_bias + gaussian(rng, 0.003);
    x.acc_B = R_SM * (markerAttitude(t).conjugate() * (a_W - kGravity_W)) + alpha_S.cross(lever_S) +
              omega_S.cross(omega_S.cross(lever_S)) + accel_bias + gaussian(rng, 0.03);
    imu.push_back(x);
  }
  // a lost stretch of the reference: bridged, and not compared
  for (std::size_t k = 3000; k < 3100; ++k) poses.q_WM[k] = Eigen::Quaterniond(NAN, NAN, NAN, NAN);
  const ReferenceAlignment a = alignReference(imu, poses, {}, gyro_bias);
  EXPECT_NEAR(a.time_offset_s.value, offset_s, 2e-4);
  EXPECT_LT(a.time_offset_s.uncertainty, 1e-3);
  EXPECT_NEAR(a.rotation_angle_rad.value, 3.0 * kDegToRad, 0.05 * kDegToRad);
  EXPECT_LT((Eigen::AngleAxisd(a.rotation_MS.norm(), a.rotation_MS.normalized()).toRotationMatrix() - R_MS).norm(), 1e-3);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(a.lever_arm_m[i].value, lever_S[i], 2e-3) << i;
    EXPECT_NEAR(a.accel_bias_mps2[i].value, accel_bias[i], 0.02) << i;
    EXPECT_GT(a.lever_arm_m[i].uncertainty, 0.0);
  }
  EXPECT_LT(a.rows, imu.size() - 100);
  // the aligned reference is the sensor's attitude at the IMU's rows; NaN where the row had none
  const AlignedReference aligned = alignedReference(poses, a);
  EXPECT_LT(aligned.q_WS[1000].angularDistance(Eigen::Quaterniond(markerAttitude(1000 * kDt_s).toRotationMatrix() * R_MS)), 1e-3);
  EXPECT_FALSE(aligned.q_WS[3050].coeffs().allFinite());
}

TEST(ReferenceAsRecorded, IsTheMarkersPoseOnTheReferencesClock) {
  // hand-worked: the sensor turns about z at 1 rad/s at the origin; the marker sits 0.1 rad of yaw
  // ahead of it and 0.02 m along its x axis, and its clock lags by 4 ms (offset -0.004 s)
  sim::RecordedAlignment alignment;
  alignment.rotation = Eigen::Vector3d(0.0, 0.0, 0.1);
  alignment.lever_arm = Eigen::Vector3d(0.02, 0.0, 0.0);
  alignment.time_offset_s = -0.004;
  std::vector<TruthSample> truth(1000);
  for (std::size_t k = 0; k < truth.size(); ++k) {
    truth[k].t_s = static_cast<double>(k) * 0.01;
    truth[k].q_WB = Eigen::AngleAxisd(truth[k].t_s, Eigen::Vector3d::UnitZ());
  }
  const RecordedReference ref = referenceAsRecorded(truth, alignment);
  const double t = truth[500].t_s, seen = t + 0.004;  // row k reports the instant t_k - offset
  const Eigen::Quaterniond expected(Eigen::AngleAxisd(seen - 0.1, Eigen::Vector3d::UnitZ()));
  EXPECT_LT(ref.q_WM[500].angularDistance(expected), 1e-9);
  EXPECT_LT((ref.p_W[500] - Eigen::Vector3d(-0.02 * std::cos(seen), -0.02 * std::sin(seen), 0.0)).norm(), 1e-9);
  // beyond the truth's end the last sample is held
  EXPECT_LT(ref.q_WM.back().angularDistance(Eigen::Quaterniond(Eigen::AngleAxisd(truth.back().t_s - 0.1, Eigen::Vector3d::UnitZ()))), 1e-9);
  // and it inverts alignedReference: the aligned reference of what was recorded is the truth
  sim::RecordedPoses poses;
  for (std::size_t k = 0; k < truth.size(); ++k) {
    poses.t_s.push_back(truth[k].t_s);
    poses.q_WM.push_back(ref.q_WM[k]);
    poses.p_W.push_back(ref.p_W[k]);
  }
  ReferenceAlignment fitted;
  fitted.rotation_MS = alignment.rotation;
  fitted.lever_arm_S_m = alignment.lever_arm;
  fitted.time_offset_s.value = alignment.time_offset_s;
  const AlignedReference back = alignedReference(poses, fitted);
  EXPECT_LT(back.q_WS[500].angularDistance(truth[500].q_WB), 1e-3);
  EXPECT_LT(back.p_S_W[500].norm(), 1e-3);
}

TEST(DipoleFit, FindsTheMagnetsPositionAndMomentFromTheResidualField) {
  const Eigen::Vector3d x(0.1, -0.05, 0.9), mu(0.2, -0.1, 0.3), c(1.0, -2.0, 0.5);
  std::mt19937_64 rng(9);
  std::vector<Eigen::Vector3d> r, p;
  for (int k = 0; k < 600; ++k) {
    const double t = k * 0.05;
    p.push_back(markerPosition(t));
    r.push_back(dipoleField(x, mu, p.back()) + c + gaussian(rng, 0.3));
  }
  const DipoleFit fit = fitDipole(r, p);
  EXPECT_LT((fit.position_W_m - x).norm(), 0.01);
  EXPECT_LT((fit.moment_W_Am2 - mu).norm(), 0.02);
  EXPECT_NEAR(fit.residual_rms_after_uT.value, 0.3 * std::sqrt(3.0), 0.05);
  EXPECT_GT(fit.residual_rms_before_uT.value, 3.0 * fit.residual_rms_after_uT.value);
  EXPECT_TRUE(explainsTheResidual(fit));
  // a residual of noise alone: the best dipole is no magnet
  std::vector<Eigen::Vector3d> noise;
  for (std::size_t k = 0; k < p.size(); ++k) noise.push_back(gaussian(rng, 0.8));
  EXPECT_FALSE(explainsTheResidual(fitDipole(noise, p)));
  EXPECT_THROW(fitDipole(std::span(r).first(20), std::span(p).first(20)), std::invalid_argument);
}

/// The marker motion (rates up to about 2 rad/s) seen by a magnetometer that reads latency_s late,
/// every third row fresh (95 Hz, BROAD's rows), 0.3 uT of noise per axis; the reference on the
/// IMU's clock, no rotation or lever arm.
struct LateMagLog {
  std::vector<ImuSample> imu;
  sim::RecordedPoses poses;
};
LateMagLog lateMagLog(double latency_s) {
  const Eigen::Matrix3d W = softIron();
  const Eigen::Vector3d V(12.0, -7.0, 3.0), e(0.0, 20.0, -42.0);
  std::mt19937_64 rng(11);
  LateMagLog log;
  Eigen::Vector3d held = Eigen::Vector3d::Zero();
  for (int k = 0; k < static_cast<int>(30.0 * kRate_hz); ++k) {
    const double t = k * kDt_s;
    log.poses.t_s.push_back(t);
    log.poses.q_WM.push_back(markerAttitude(t));
    log.poses.p_W.push_back(markerPosition(t));
    ImuSample x;
    x.t_s = t;
    x.fresh = kGyrFresh | kAccFresh;
    if (k % 3 == 0) {
      held = W * (markerAttitude(t - latency_s).conjugate() * e) + V + gaussian(rng, 0.3);
      x.fresh |= kMagFresh;
    }
    x.mag_B = held;
    log.imu.push_back(x);
  }
  return log;
}

TEST(MagLatency, TheReferenceDelayedIsThePoseOfThatLongAgo) {
  // hand-worked: alignedReference's delay_s is the pose at t_k - delay (a late sensor's view)
  const LateMagLog log = lateMagLog(0.0);
  ReferenceAlignment none;
  none.time_offset_s.value = 0.0;
  const AlignedReference late = alignedReference(log.poses, none, {}, 0.010);
  const std::size_t k = 4000;
  EXPECT_LT(late.q_WS[k].angularDistance(markerAttitude(log.poses.t_s[k] - 0.010)), 2e-4);
  EXPECT_GT(late.q_WS[k].angularDistance(markerAttitude(log.poses.t_s[k])), 10.0 * 2e-4);
}

// A magnetometer 8 ms late: the latency to 0.3 ms and within 4 of its sigmas, the sigma below
// 1 ms, the iron fit's residual falling to the noise (0.3 uT per axis, 0.52 uT of |r|; 0.8 uT
// without the latency); on time: about 0, its residual the noise.
TEST(MagLatency, FindsHowLateTheMagnetometerReads) {
  ReferenceAlignment none;
  none.time_offset_s.value = 0.0;
  const LateMagLog late = lateMagLog(0.008);
  const MagLatency l = identifyMagLatency(late.imu, late.poses, none);
  EXPECT_NEAR(l.latency_s.value, 0.008, 3e-4);
  EXPECT_GT(l.latency_s.uncertainty, 0.0);
  EXPECT_LT(l.latency_s.uncertainty, 1e-3);
  EXPECT_LT(std::abs(l.latency_s.value - 0.008), 4.0 * l.latency_s.uncertainty);
  EXPECT_NEAR(l.residual_uT, 0.3 * std::sqrt(3.0), 0.02);
  EXPECT_GT(l.residual_at_zero_uT, 1.4 * l.residual_uT);
  EXPECT_GT(l.readings, 2800u);
  const LateMagLog on_time = lateMagLog(0.0);
  const MagLatency zero = identifyMagLatency(on_time.imu, on_time.poses, none);
  EXPECT_LT(zero.latency_s.value, 3e-4);
  EXPECT_NEAR(zero.residual_uT, 0.3 * std::sqrt(3.0), 0.02);
}

// Hand-worked: a reference jittering by +-0.05 deg about z at 30 deg of yaw, x by 0 / 1 mm, row
// to row; over rows 10-19 (a rest, rows 14 and 15 without a reference) held at the mean: 30 deg and
// x 0.5 mm (4 rows of each). The rows outside and the missing rows inside are as they were.
TEST(StillAtRest, HoldsTheReferencesMeanPoseOverEachRest) {
  sim::RecordedPoses poses;
  const double nan = std::nan("");
  for (int k = 0; k < 30; ++k) {
    poses.t_s.push_back(k * 0.01);
    const double yaw = (30.0 + (k % 2 == 0 ? 0.05 : -0.05)) * kDegToRad;
    poses.q_WM.emplace_back(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
    poses.p_W.emplace_back(0.001 * (k % 2), 0.0, 1.0);
  }
  poses.q_WM[14] = poses.q_WM[15] = Eigen::Quaterniond(nan, nan, nan, nan);
  const sim::RecordedPoses held = stillAtRest(poses, {RowRange{10, 19}});
  const Eigen::Quaterniond yaw30(Eigen::AngleAxisd(30.0 * kDegToRad, Eigen::Vector3d::UnitZ()));
  for (std::size_t k = 10; k < 20; ++k) {
    if (k == 14 || k == 15) continue;
    EXPECT_LT(held.q_WM[k].angularDistance(yaw30), 1e-9) << k;
    EXPECT_NEAR(held.p_W[k].x(), 0.0005, 1e-12) << k;
  }
  EXPECT_FALSE(held.q_WM[15].coeffs().allFinite());
  EXPECT_EQ(held.p_W[14], poses.p_W[14]);
  EXPECT_EQ(held.q_WM[9].coeffs(), poses.q_WM[9].coeffs());
  EXPECT_EQ(held.p_W[20], poses.p_W[20]);
}

/// A slow tumble at 50 Hz for 150 s, every reading fresh: m = W R^T e + V + extra(t) + noise
/// of sigma per axis (the hard-iron window tests' log).
struct TumbleLog {
  std::vector<ImuSample> imu;
  std::vector<Eigen::Quaterniond> q;
  Eigen::Vector3d V{12.0, -7.0, 3.0};
};
template <class Extra>
TumbleLog tumbleLog(double sigma, Extra extra) {
  const Eigen::Matrix3d W = softIron();
  const Eigen::Vector3d e(0.0, 20.0, -42.0);
  std::mt19937_64 rng(5);
  TumbleLog log;
  for (int k = 0; k < 7500; ++k) {
    const double t = k * 0.02;
    const Eigen::Quaterniond q_WS = tumble(t);
    ImuSample x;
    x.t_s = t;
    x.fresh = kAllFresh;
    x.mag_B = W * (q_WS.conjugate() * e) + log.V + extra(t) + gaussian(rng, sigma);
    log.imu.push_back(x);
    log.q.push_back(q_WS);
  }
  return log;
}

// A magnet on the module from 42 s to 103 s: +(5, -3, 27) uT in sensor axes (trial 33's size)
// under 0.8 uT of noise per axis. Readings every 20 ms, the first inside at 42.00 s: the window
// starts halfway between 41.98 and 42.00 s and ends halfway between 102.98 and 103.00 s, found to
// the reading (20 ms); the step to 0.1 uT per axis (its noise over 3,050 readings is 0.015 uT, the
// rest is what the iron fit on the other readings leaves); the iron V to 0.1 uT.
TEST(HardIronWindow, FindsAMagnetAttachedForAWhileItsTimesAndStep) {
  const Eigen::Vector3d step(5.0, -3.0, 27.0);
  const double sigma = 0.8;
  const TumbleLog log = tumbleLog(sigma, [&](double t) {
    return t >= 42.0 - 1e-9 && t < 103.0 - 1e-9 ? step : Eigen::Vector3d::Zero();
  });
  const IronWithWindow iron = fitIronWithWindow(log.imu, log.q, sigma);
  ASSERT_TRUE(iron.window.has_value());
  const HardIronWindow& w = *iron.window;
  EXPECT_NEAR(w.start_s, 41.99, 0.02 + 1e-9);
  EXPECT_NEAR(w.end_s, 102.99, 0.02 + 1e-9);
  EXPECT_FALSE(w.to_the_end);
  EXPECT_NEAR(static_cast<double>(w.readings), 3050.0, 1.0);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(w.step_S_uT[i], step[i], 0.1) << i;
    EXPECT_GT(w.step_uT[i].uncertainty, 0.0);
  }
  EXPECT_NEAR(w.step_sigmas, step.norm() / sigma, 0.2);
  EXPECT_TRUE(explainsTheResidual(w));
  // the iron is the sensor's, fitted outside the window; what is left is the noise, inside and out
  EXPECT_LT((iron.fit.hard_iron_uT - log.V).norm(), 0.1);
  EXPECT_NEAR(w.inside_rms_uT.value, sigma * std::sqrt(3.0), 0.05);
  EXPECT_NEAR(w.outside_rms_uT.value, sigma * std::sqrt(3.0), 0.05);
  // without the step the readings are the sensor's own
  const std::vector<ImuSample> cleaned = withoutTheStep(log.imu, w);
  EXPECT_LT((cleaned[3000].mag_B - (log.imu[3000].mag_B - w.step_S_uT)).norm(), 1e-12);
  EXPECT_EQ(cleaned[100].mag_B, log.imu[100].mag_B);
}

TEST(HardIronWindow, AMagnetOnToTheEndHasNoEndTime) {
  const Eigen::Vector3d step(0.0, 15.0, -6.0);
  const TumbleLog log = tumbleLog(0.8, [&](double t) { return t >= 100.0 - 1e-9 ? step : Eigen::Vector3d::Zero(); });
  const IronWithWindow iron = fitIronWithWindow(log.imu, log.q, 0.8);
  ASSERT_TRUE(iron.window.has_value());
  EXPECT_TRUE(iron.window->to_the_end);
  EXPECT_EQ(iron.window->end_row, log.imu.size());
  EXPECT_NEAR(iron.window->start_s, 99.99, 0.02 + 1e-9);
  EXPECT_LT((iron.window->step_S_uT - step).norm(), 0.1);
}

// Noise alone: the window of largest power is a wander of the noise, far below 5 sigma of one
// reading (over a window of n >= 50 readings its mean is about sigma sqrt(2 ln(pairs) / n)):
// none is reported, and the fit is the fit on every reading.
TEST(HardIronWindow, NoiseAloneHasNone) {
  const TumbleLog log = tumbleLog(0.8, [](double) { return Eigen::Vector3d::Zero(); });
  const MagReferenceFit all = fitMagAgainstReference(log.imu, log.q, {});
  const std::optional<HardIronWindow> best = bestHardIronWindow(log.imu, residualField_S(log.imu, log.q, all));
  ASSERT_TRUE(best.has_value());
  EXPECT_LT(best->step_S_uT.norm(), 0.8);  // under one sigma
  const IronWithWindow iron = fitIronWithWindow(log.imu, log.q, 0.8);
  EXPECT_FALSE(iron.window.has_value());
  EXPECT_TRUE(iron.fit.hard_iron_uT.isApprox(all.hard_iron_uT));
}

// A 3 s pass by a magnet fixed in the world: a half-sine of 40 uT in sensor axes. The best window
// is significant and removes more than half of the residual's power, but what it leaves inside is
// many times the noise outside: not a magnet on the module, so it is not in the profile.
TEST(HardIronWindow, APassByAMagnetIsNotAnAttachedOne) {
  const TumbleLog log = tumbleLog(0.8, [](double t) {
    return t >= 30.0 && t < 33.0 ? Eigen::Vector3d(0.0, 0.0, 40.0 * std::sin(kPi * (t - 30.0) / 3.0))
                                 : Eigen::Vector3d::Zero();
  });
  const IronWithWindow iron = fitIronWithWindow(log.imu, log.q, 0.8);
  ASSERT_TRUE(iron.window.has_value());
  const HardIronWindow& w = *iron.window;
  EXPECT_GT(w.step_sigmas, 5.0);
  EXPECT_LT(std::pow(w.residual_rms_after_uT.value, 2), 0.5 * std::pow(w.residual_rms_before_uT.value, 2));
  EXPECT_GT(w.inside_rms_uT.value, 2.0 * w.outside_rms_uT.value);
  EXPECT_FALSE(explainsTheResidual(w));
  const MagReferenceFit all = fitMagAgainstReference(log.imu, log.q, {});
  EXPECT_TRUE(iron.fit.hard_iron_uT.isApprox(all.hard_iron_uT));  // the fit on every reading
}

// The reference's noise at rest: a still orientation plus a known white rotation noise of 0.05 deg
// per axis (angle RMS sqrt(3) 0.05 deg, row-to-row RMS sqrt(2) times that).
TEST(ReferenceNoise, IsTheSpreadAboutTheMeanAtRest) {
  std::mt19937_64 rng(11);
  const Eigen::Quaterniond still(Eigen::AngleAxisd(0.8, Eigen::Vector3d(1.0, 2.0, -0.5).normalized()));
  std::vector<Eigen::Quaterniond> q;
  const double sigma = 0.05 * kDegToRad;
  for (int k = 0; k < 6000; ++k) {
    const Eigen::Vector3d v = gaussian(rng, sigma);
    q.push_back(still * Eigen::Quaterniond(Eigen::AngleAxisd(v.norm(), v.normalized())));
  }
  q[10] = Eigen::Quaterniond(NAN, NAN, NAN, NAN);   // a lost row is left out
  q[20].coeffs() *= -1.0;                           // the same rotation
  const ReferenceNoise n = referenceNoiseAtRest(q, {{0, 2999}, {3000, 5999}});
  EXPECT_EQ(n.segments, 2u);
  EXPECT_EQ(n.spread_rad.samples, 5999u);
  EXPECT_NEAR(n.spread_rad.value, std::sqrt(3.0) * sigma, 0.03 * std::sqrt(3.0) * sigma);
  EXPECT_NEAR(n.step_rad.value, std::sqrt(3.0) * sigma, 0.03 * std::sqrt(3.0) * sigma);
  EXPECT_FALSE(referenceNoiseAtRest(std::span(q).first(5), {{10, 10}}).spread_rad.known());
}

}  // namespace
}  // namespace imubench::twin

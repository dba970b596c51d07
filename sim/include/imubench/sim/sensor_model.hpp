#pragma once
// MEMS sensor model: a pure function of (truth stream, sensor parameters, seed).
//
// Model, per sample k (all vectors in the sensor frame B; algorithm.md section 1):
//   gyro   w~_k = omega_B,k + b_g,k + n_g,k                        (paper eq. 1)
//          b_g,0 = b_g,fixed + sigma_b0 * u_g,   u_g ~ N(0, I), once per run (turn-on bias)
//          b_g,k = b_g,k-1 + q_rw * sqrt(dt) * r_k,  r_k ~ N(0, I)  (bias random walk)
//   accel  a~_k = f_B,k + b_a + n_a,k,   b_a = b_a,fixed + sigma_a0 * u_a  (specific force)
//   mag    m~_k = W h_B,k + V + n_m,k                                (paper eqs. 4-5)
//   white noise n_k ~ N(0, sigma^2 I), sigma = noise_density * sqrt(1 / dt)
// dt is the nominal sample interval of the truth stream, (t_last - t_first) / (n - 1).
// Every random term draws from its own stream (rng.hpp, Channel), seeded from (seed, channel),
// so changing one parameter never changes the bits of another term. Each stream is drawn
// whether or not its parameter is zero, so a parameter only scales its own term.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "imubench/core/params.hpp"
#include "imubench/core/streams.hpp"

namespace imubench::sim {

struct GyroParams {
  /// white noise density (rad/s/sqrt(Hz)); default: LPMS-B2's 7 mdps/sqrt(Hz)
  double noise_density = 7e-3 * kDegToRad;
  /// fixed part of the turn-on bias (rad/s)
  Eigen::Vector3d turn_on_bias = Eigen::Vector3d::Zero();
  /// std of the random part of the turn-on bias, drawn once per run, per axis (rad/s)
  double turn_on_bias_sigma = 0.0;
  /// bias random walk (rad/s/sqrt(s)): the bias increment over dt has std bias_random_walk*sqrt(dt)
  double bias_random_walk = 0.0;

  template <class V>
  void visit(V& v) {
    v.value({"noise_density_dps_per_rthz", "deg/s/sqrt(Hz)", kRadToDeg, Range::atLeast(0),
             "gyro white noise density"},
            noise_density);
    v.value({"turn_on_bias_dps", "deg/s", kRadToDeg, Range::any(),
             "fixed part of the gyro turn-on bias, per axis"},
            turn_on_bias);
    v.value({"turn_on_bias_sigma_dps", "deg/s", kRadToDeg, Range::atLeast(0),
             "std of the random part of the turn-on bias, drawn once per run"},
            turn_on_bias_sigma);
    v.value({"bias_random_walk_dps_per_rts", "deg/s/sqrt(s)", kRadToDeg, Range::atLeast(0),
             "gyro bias random walk"},
            bias_random_walk);
  }
};

struct AccelParams {
  /// white noise density (m/s^2/sqrt(Hz)); default 120 ug/sqrt(Hz), a common consumer MEMS figure
  double noise_density = 120e-6 * 9.80665;
  /// fixed part of the bias (m/s^2)
  Eigen::Vector3d bias = Eigen::Vector3d::Zero();
  /// std of the random part of the bias, drawn once per run, per axis (m/s^2)
  double bias_sigma = 0.0;

  template <class V>
  void visit(V& v) {
    v.value({"noise_density_mps2_per_rthz", "m/s^2/sqrt(Hz)", 1.0, Range::atLeast(0),
             "accelerometer white noise density"},
            noise_density);
    v.value({"bias_mps2", "m/s^2", 1.0, Range::any(), "fixed part of the accelerometer bias"},
            bias);
    v.value({"bias_sigma_mps2", "m/s^2", 1.0, Range::atLeast(0),
             "std of the random part of the accelerometer bias, drawn once per run"},
            bias_sigma);
  }
};

struct MagParams {
  /// soft-iron matrix W (-), general (off-diagonal, non-symmetric allowed), m~ = W h + V
  Eigen::Matrix3d soft_iron = Eigen::Matrix3d::Identity();
  /// hard-iron offset V (uT)
  Eigen::Vector3d hard_iron = Eigen::Vector3d::Zero();
  /// white noise density (uT/sqrt(Hz)); default: 0.3 uT per sample at 100 Hz
  double noise_density = 0.03;

  /// limits of an invertible soft iron: |det W| >= kMinAbsDet and cond(W) <= kMaxCondition
  static constexpr double kMinAbsDet = 1e-6;
  static constexpr double kMaxCondition = 1e6;

  template <class V>
  void visit(V& v) {
    v.value({"soft_iron", "-", 1.0, Range::any(),
             "soft-iron matrix W of m = W h + V, 3x3 row-major"},
            soft_iron);
    v.value({"hard_iron_uT", "uT", 1.0, Range::any(), "hard-iron offset V of m = W h + V"},
            hard_iron);
    v.value({"noise_density_uT_per_rthz", "uT/sqrt(Hz)", 1.0, Range::atLeast(0),
             "magnetometer white noise density"},
            noise_density);
  }
  /// W must be finite and safely invertible (the correction W^-1 (m - V) must exist).
  void validate(const std::string& path, std::vector<std::string>& errors) const;
};

struct SensorParams {
  GyroParams gyro;
  AccelParams accel;
  MagParams mag;

  template <class V>
  void visit(V& v) {
    v.group("gyro", gyro);
    v.group("accel", accel);
    v.group("mag", mag);
  }
  // no validate() of its own: a reader validates each group (MagParams::validate) as it visits
  // it, so forwarding here would report every problem twice
};

/// The error terms a run actually used, for scoring calibration and bias estimates.
struct SensorTruth {
  Eigen::Vector3d gyro_turn_on_bias_B = Eigen::Vector3d::Zero();  ///< b_g,0 (rad/s)
  Eigen::Vector3d accel_bias_B = Eigen::Vector3d::Zero();         ///< b_a (m/s^2)
  Eigen::Matrix3d soft_iron_W = Eigen::Matrix3d::Identity();      ///< W (-)
  Eigen::Vector3d hard_iron_V_uT = Eigen::Vector3d::Zero();       ///< V (uT)
  std::vector<Eigen::Vector3d> gyro_bias_B;  ///< total gyro bias b_g,k at each sample (rad/s)
};

/// Simulated sensor readings of `truth`. Same inputs and seed give the same bits.
/// Throws std::invalid_argument if truth has fewer than 2 samples or times that are not finite
/// and strictly increasing. Fills *sensor_truth if given.
ImuStream measure(const TruthStream& truth, const SensorParams& params, std::uint64_t seed,
                  SensorTruth* sensor_truth = nullptr);

/// Distorted field m = W h_B + V (uT), the magnetometer model without noise.
Eigen::Vector3d distortField(const Eigen::Matrix3d& W, const Eigen::Vector3d& V,
                             const Eigen::Vector3d& h_B);
/// Corrected field h = W^-1 (m_B - V) (uT), the exact inverse of distortField.
Eigen::Vector3d correctField(const Eigen::Matrix3d& W, const Eigen::Vector3d& V,
                             const Eigen::Vector3d& m_B);

}  // namespace imubench::sim

#pragma once
// MEMS sensor model: a pure function of (truth stream, sensor parameters, seed).
//
// Model, per truth sample k (all vectors in the sensor frame B; algorithm.md section 1; the
// single terms are defined in sensor_error_terms.hpp, temperature.hpp and sensor_timing.hpp):
//   gyro   w~_k = D_g( (I + M_g,k) omega_B,k + b_g,k + g_g,k + c_bg dT_k + n_g,k )  (paper eq. 1)
//          b_g,0 = b_g,fixed + sigma_b0 * u_g,   u_g ~ N(0, I), once per run (turn-on bias)
//          b_g,k = b_g,k-1 + q_rw * sqrt(dt) * r_k,  r_k ~ N(0, I)  (bias random walk)
//          g_g,k  first-order Gauss-Markov bias instability (std sigma, correlation time tau)
//   accel  a~_k = D_a( (I + M_a,k) f_B,k + b_a,k + g_a,k + c_ba dT_k + n_a,k )  (specific force)
//          b_a,0 = b_a,fixed + sigma_a0 * u_a, then a random walk as the gyro's
//   mag    m~_j = D_m( W R_mis h_B(t_j - L) + V(t_j - L) + n_m,j )            (paper eqs. 4-5)
//          reading j latched at sample t_j (the mag's own rate f_m) and held, the same bits,
//          until the next; L the latency (h_B interpolated); V(t) = V + V_step for
//          t >= t_step (a magnet attached mid-run), else V
//   white noise n_k ~ N(0, sigma^2 I), sigma = noise_density * sqrt(rate), the rate of the
//          sensor's own samples: 1 / dt, or f_m for a magnetometer at its own rate
//   M      scale-factor errors (diagonal), misalignment and cross-axis sensitivity (off it);
//          M_k = M + diag(c_s dT_k) with temperature
//   dT_k   T_k - T_ref, the module temperature (an exponential warm-up) minus the reference
//   R_mis  magnetometer-to-gyro misalignment, so the W an estimator sees is W R_mis
//   D      the converter: quantised to the LSB, then clamped to +-range (saturated samples are
//          flagged in SensorTruth::saturated)
//   stamps t~_k = t_k + e_k, e_k ~ N(0, sigma_t^2) truncated (the readings are those of t_k)
//   drops  each sample is absent from the output with probability p; SensorTruth::truth_index
//          maps each output sample to its truth sample
// Every term beyond white noise is off by default, and a term that is off is not applied at all,
// so it leaves the bits of a run unchanged. All per-axis terms are Eigen::Vector3d (x, y, z).
// dt is the nominal sample interval of the truth stream, (t_last - t_first) / (n - 1).
// Every random term draws from its own stream (rng.hpp, Channel), seeded from (seed, channel),
// so changing one parameter never changes the bits of another term (whether a stream is drawn
// at all when its term is off, as the newer terms skip it, touches no other stream). The mag
// noise is drawn once per mag reading (3 draws), so at its own rate it draws less often.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "imubench/core/params.hpp"
#include "imubench/core/streams.hpp"
#include "imubench/sim/sensor_timing.hpp"
#include "imubench/sim/temperature.hpp"

namespace imubench::sim {

/// Limits of a safely invertible 3x3 (soft iron W, I + M): |det| >= kMinAbsDet and
/// condition number <= kMaxCondition.
inline constexpr double kMinAbsDet = 1e-6;
inline constexpr double kMaxCondition = 1e6;

/// Default correlation time of the Gauss-Markov bias instability (s), a typical MEMS figure.
inline constexpr double kDefaultBiasCorrelationTime_s = 100.0;

struct GyroParams {
  /// white noise density (rad/s/sqrt(Hz)); default: LPMS-B2's 7 mdps/sqrt(Hz)
  double noise_density = 7e-3 * kDegToRad;
  /// fixed part of the turn-on bias (rad/s)
  Eigen::Vector3d turn_on_bias = Eigen::Vector3d::Zero();
  /// std of the random part of the turn-on bias, drawn once per run, per axis (rad/s)
  double turn_on_bias_sigma = 0.0;
  /// bias random walk (rad/s/sqrt(s)): the bias increment over dt has std bias_random_walk*sqrt(dt)
  double bias_random_walk = 0.0;
  /// stationary std of the Gauss-Markov bias instability, per axis (rad/s); 0 = off
  Eigen::Vector3d bias_instability = Eigen::Vector3d::Zero();
  /// correlation time tau of the bias instability, per axis (s); large tau: a random walk
  Eigen::Vector3d bias_correlation_time = Eigen::Vector3d::Constant(kDefaultBiasCorrelationTime_s);
  /// M of (I + M) omega: scale-factor errors on the diagonal, misalignment off it (-)
  Eigen::Matrix3d scale_misalignment = Eigen::Matrix3d::Zero();
  /// quantisation step per axis (rad/s); 0 = off
  Eigen::Vector3d lsb = Eigen::Vector3d::Zero();
  /// measuring range +-range per axis (rad/s); 0 or infinity = off
  Eigen::Vector3d range = Eigen::Vector3d::Zero();
  /// bias change per degree of temperature above the reference, per axis (rad/s/degC); 0 = off
  Eigen::Vector3d bias_temp_coeff = Eigen::Vector3d::Zero();
  /// scale-factor change per degree above the reference, per axis (1/degC); 0 = off
  Eigen::Vector3d scale_temp_coeff = Eigen::Vector3d::Zero();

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
    v.value({"bias_instability_dps", "deg/s", kRadToDeg, Range::atLeast(0),
             "stationary std of the Gauss-Markov bias instability, per axis; 0 = off"},
            bias_instability);
    v.value({"bias_correlation_time_s", "s", 1.0, Range::above(0),
             "correlation time of the bias instability, per axis; tau >> run: a walk of sigma sqrt(2 / tau)"},
            bias_correlation_time);
    v.value({"scale_misalignment", "-", 1.0, Range::any(),
             "M of (I + M) omega: scale errors on the diagonal, misalignment off it, 3x3 row-major"},
            scale_misalignment);
    v.value({"lsb_dps", "deg/s", kRadToDeg, Range::atLeast(0),
             "quantisation step per axis; 0 = off"},
            lsb);
    v.value({"range_dps", "deg/s", kRadToDeg, Range::atLeast(0),
             "measuring range +-range per axis, clamped and flagged beyond; 0 = off"},
            range);
    v.value({"bias_temp_coeff_dps_per_degC", "deg/s/degC", kRadToDeg, Range::any(),
             "gyro bias per degC above sensor.temperature.reference_degC, per axis; 0 = off"},
            bias_temp_coeff);
    v.value({"scale_temp_coeff_ppm_per_degC", "ppm/degC", 1e6, Range::any(),
             "gyro scale-factor change per degC above the reference, per axis; 0 = off"},
            scale_temp_coeff);
  }
  /// tau > 0, I + M invertible, range >= lsb where both are on.
  void validate(const std::string& path, std::vector<std::string>& errors) const;
};

struct AccelParams {
  /// white noise density (m/s^2/sqrt(Hz)); default 120 ug/sqrt(Hz), a common consumer MEMS figure
  double noise_density = 120e-6 * 9.80665;
  /// fixed part of the bias (m/s^2)
  Eigen::Vector3d bias = Eigen::Vector3d::Zero();
  /// std of the random part of the bias, drawn once per run, per axis (m/s^2)
  double bias_sigma = 0.0;
  /// bias random walk per axis (m/s^2/sqrt(s)): increment std bias_random_walk*sqrt(dt)
  Eigen::Vector3d bias_random_walk = Eigen::Vector3d::Zero();
  /// stationary std of the Gauss-Markov bias instability, per axis (m/s^2); 0 = off
  Eigen::Vector3d bias_instability = Eigen::Vector3d::Zero();
  /// correlation time tau of the bias instability, per axis (s)
  Eigen::Vector3d bias_correlation_time = Eigen::Vector3d::Constant(kDefaultBiasCorrelationTime_s);
  /// M of (I + M) f: scale-factor errors on the diagonal, misalignment off it (-)
  Eigen::Matrix3d scale_misalignment = Eigen::Matrix3d::Zero();
  /// quantisation step per axis (m/s^2); 0 = off
  Eigen::Vector3d lsb = Eigen::Vector3d::Zero();
  /// measuring range +-range per axis (m/s^2); 0 or infinity = off
  Eigen::Vector3d range = Eigen::Vector3d::Zero();
  /// bias change per degree of temperature above the reference, per axis (m/s^2/degC); 0 = off
  Eigen::Vector3d bias_temp_coeff = Eigen::Vector3d::Zero();
  /// scale-factor change per degree above the reference, per axis (1/degC); 0 = off
  Eigen::Vector3d scale_temp_coeff = Eigen::Vector3d::Zero();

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
    v.value({"bias_random_walk_mps2_per_rts", "m/s^2/sqrt(s)", 1.0, Range::atLeast(0),
             "accelerometer bias random walk, per axis"},
            bias_random_walk);
    v.value({"bias_instability_mps2", "m/s^2", 1.0, Range::atLeast(0),
             "stationary std of the Gauss-Markov bias instability, per axis; 0 = off"},
            bias_instability);
    v.value({"bias_correlation_time_s", "s", 1.0, Range::above(0),
             "correlation time of the bias instability, per axis; tau >> run: a walk of sigma sqrt(2 / tau)"},
            bias_correlation_time);
    v.value({"scale_misalignment", "-", 1.0, Range::any(),
             "M of (I + M) f: scale errors on the diagonal, misalignment off it, 3x3 row-major"},
            scale_misalignment);
    v.value({"lsb_mps2", "m/s^2", 1.0, Range::atLeast(0), "quantisation step per axis; 0 = off"},
            lsb);
    v.value({"range_mps2", "m/s^2", 1.0, Range::atLeast(0),
             "measuring range +-range per axis, clamped and flagged beyond; 0 = off"},
            range);
    v.value({"bias_temp_coeff_mps2_per_degC", "m/s^2/degC", 1.0, Range::any(),
             "accelerometer bias per degC above sensor.temperature.reference_degC, per axis; 0 = off"},
            bias_temp_coeff);
    v.value({"scale_temp_coeff_ppm_per_degC", "ppm/degC", 1e6, Range::any(),
             "accelerometer scale-factor change per degC above the reference, per axis; 0 = off"},
            scale_temp_coeff);
  }
  /// tau > 0, I + M invertible, range >= lsb where both are on.
  void validate(const std::string& path, std::vector<std::string>& errors) const;
};

struct MagParams {
  /// soft-iron matrix W (-), general (off-diagonal, non-symmetric allowed), m~ = W h + V
  Eigen::Matrix3d soft_iron = Eigen::Matrix3d::Identity();
  /// hard-iron offset V (uT)
  Eigen::Vector3d hard_iron = Eigen::Vector3d::Zero();
  /// white noise density (uT/sqrt(Hz)); default: 0.3 uT per sample at 100 Hz
  double noise_density = 0.03;
  /// magnetometer-to-gyro misalignment as a rotation vector (rad): h_mag = R_mis h_B
  Eigen::Vector3d misalignment = Eigen::Vector3d::Zero();
  /// quantisation step per axis (uT); 0 = off
  Eigen::Vector3d lsb = Eigen::Vector3d::Zero();
  /// measuring range +-range per axis (uT); 0 or infinity = off
  Eigen::Vector3d range = Eigen::Vector3d::Zero();
  /// step added to V from hard_iron_step_time_s to hard_iron_step_end_time_s (a magnet attached
  /// mid-run, and removed) (uT); 0 = off
  Eigen::Vector3d hard_iron_step = Eigen::Vector3d::Zero();
  /// time of the hard-iron step, from the first sample (s)
  double hard_iron_step_time_s = 0.0;
  /// time the step is taken off again (the magnet removed), from the first sample (s); 0 = never
  double hard_iron_step_end_time_s = 0.0;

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
    v.value({"misalignment_deg", "deg", kRadToDeg, Range::any(),
             "magnetometer-to-gyro misalignment, a rotation vector: h_mag = R_mis h_B"},
            misalignment);
    v.value({"lsb_uT", "uT", 1.0, Range::atLeast(0), "quantisation step per axis; 0 = off"}, lsb);
    v.value({"range_uT", "uT", 1.0, Range::atLeast(0),
             "measuring range +-range per axis, clamped and flagged beyond; 0 = off"},
            range);
    v.value({"hard_iron_step_uT", "uT", 1.0, Range::any(),
             "step added to V from hard_iron_step_time_s to hard_iron_step_end_time_s (a magnet attached mid-run); 0 = off"},
            hard_iron_step);
    v.value({"hard_iron_step_time_s", "s", 1.0, Range::atLeast(0),
             "time of the hard-iron step after the first sample"},
            hard_iron_step_time_s);
    v.value({"hard_iron_step_end_time_s", "s", 1.0, Range::atLeast(0),
             "time the hard-iron step is taken off again (a magnet removed), after the first sample; "
             "0 = never, else > hard_iron_step_time_s"},
            hard_iron_step_end_time_s);
  }
  /// W must be finite and safely invertible (the correction W^-1 (m - V) must exist);
  /// range >= lsb where both are on; a step's end after its start.
  void validate(const std::string& path, std::vector<std::string>& errors) const;
};

struct SensorParams {
  GyroParams gyro;
  AccelParams accel;
  MagParams mag;
  TemperatureParams temperature;
  TimingParams timing;

  template <class V>
  void visit(V& v) {
    v.group("gyro", gyro);
    v.group("accel", accel);
    v.group("mag", mag);
    v.group("temperature", temperature);
    v.group("timing", timing);
  }
  // no validate() of its own: a reader validates each group (GyroParams::validate, ...) as it
  // visits it, so forwarding here would report every problem twice
};

/// Bits of SensorTruth::saturated: which sensor was clamped at its range in a sample.
inline constexpr std::uint8_t kSaturatedGyro = 1u << 0;
inline constexpr std::uint8_t kSaturatedAccel = 1u << 1;
inline constexpr std::uint8_t kSaturatedMag = 1u << 2;

/// The error terms a run actually used, for scoring calibration and bias estimates.
/// The series (..._series, gyro_bias_B, saturated, temperature_degC, truth_index) have one
/// element per OUTPUT sample k of measure(), aligned with imu[k] (also when samples are dropped).
struct SensorTruth {
  Eigen::Vector3d gyro_turn_on_bias_B = Eigen::Vector3d::Zero();  ///< b_g,0 (rad/s)
  Eigen::Vector3d accel_bias_B = Eigen::Vector3d::Zero();         ///< b_a,0, the turn-on part (m/s^2)
  Eigen::Matrix3d soft_iron_W = Eigen::Matrix3d::Identity();      ///< W (-)
  Eigen::Vector3d hard_iron_V_uT = Eigen::Vector3d::Zero();       ///< V at the first sample (uT)
  /// V in the magnetometer reading of each sample (uT): V, or V + step while the step is on; with
  /// a latency, the V of t - L, as the field; held with the reading at the mag's own rate
  std::vector<Eigen::Vector3d> hard_iron_V_series_uT;
  Eigen::Matrix3d mag_misalignment_R = Eigen::Matrix3d::Identity();       ///< R_mis (-)
  Eigen::Matrix3d gyro_scale_misalignment = Eigen::Matrix3d::Zero();      ///< M_g (-)
  Eigen::Matrix3d accel_scale_misalignment = Eigen::Matrix3d::Zero();     ///< M_a (-)
  std::vector<Eigen::Vector3d> gyro_bias_B;  ///< total gyro bias b_g,k + g_g,k at each sample (rad/s)
  std::vector<Eigen::Vector3d> accel_bias_series_B;  ///< total accel bias b_a,k + g_a,k (m/s^2)
  std::vector<std::uint8_t> saturated;  ///< per sample: kSaturatedGyro | kSaturatedAccel | kSaturatedMag
  std::vector<double> temperature_degC;  ///< module temperature T_k at each sample (degC)
  std::vector<std::size_t> truth_index;  ///< index into the truth stream of each output sample
};

/// Simulated sensor readings of `truth`. Same inputs and seed give the same bits.
/// Throws std::invalid_argument if truth has fewer than 2 samples or times that are not finite
/// and strictly increasing, if the timing is impossible for the stream (timingProblems(), e.g.
/// sensor.timing.mag_rate_hz above the sample rate), or if fewer than 2 samples survive the
/// drops. Fills *sensor_truth if given. With drops the output is shorter than truth: sample k
/// is truth[sensor_truth->truth_index[k]] (see keptTruth()). One chunk of a SensorModel
/// (sensor_stream.hpp), which gives the same bits for a stream fed in chunks.
ImuStream measure(const TruthStream& truth, const SensorParams& params, std::uint64_t seed,
                  SensorTruth* sensor_truth = nullptr);

/// The truth samples that have an output sample (all of them unless samples were dropped),
/// so that kept[k] and imu[k] describe the same instant.
TruthStream keptTruth(const TruthStream& truth, const SensorTruth& sensor_truth);

/// Distorted field m = W h_B + V (uT), the magnetometer model without noise.
Eigen::Vector3d distortField(const Eigen::Matrix3d& W, const Eigen::Vector3d& V,
                             const Eigen::Vector3d& h_B);
/// Corrected field h = W^-1 (m_B - V) (uT), the exact inverse of distortField.
Eigen::Vector3d correctField(const Eigen::Matrix3d& W, const Eigen::Vector3d& V,
                             const Eigen::Vector3d& m_B);

}  // namespace imubench::sim

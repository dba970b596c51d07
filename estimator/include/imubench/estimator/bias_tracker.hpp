#pragma once
// Gyroscope bias tracker (paper eqs. 1-3, algorithm.md section 2), every parameter in seconds.
//
// Model (1): gyr~ = omega_B + b_g + eps_g, b_g slowly time-varying (rad/s).
// Stillness test (2): d_j = | |w_j| - |w_{j-1}| |, filtered d^_j = (1 - alpha) d_j + alpha d^_{j-1};
//   the gyro is "rotation-still" once d^ < still_threshold has held for still_time_s.
// Bias update (3), only while still: b^_k = (1 - beta) gyr~_k + beta b^_{k-1}; else b^_k = b^_{k-1}.
// The corrected rate omega^ = gyr~ - b^ feeds the EKF and the complementary filter.
//
// [decision] Rate-independent form. The paper's alpha and beta are per-sample weights and d is the
// change between consecutive samples, so at another sample rate the same numbers mean other
// time constants and d's noise floor moves with sqrt(rate) (at 286 Hz a 6 mdps/sqrt(Hz) gyro sits
// next to the 0.2 deg/s threshold and the test rarely passes). Here:
//   - w_j is the mean rate over one change interval (change_interval_s; a block of samples closes
//     at the sample nearest to that length), so the noise of d depends on the gyro's noise
//     density and the interval, not on the rate; at 100 Hz and 0.01 s a block is one sample:
//     the paper's d_k.
//   - alpha = exp(-T_j / change_time_constant_s) for a block of length T_j,
//     beta = exp(-dt / bias_time_constant_s) per sample: the paper's 0.9 and 0.99 at 100 Hz.
// [decision] The paper's test only sees changes of |gyr~|, so a constant-rate rotation (a
// turntable, a slow steady turn in the hand) passes it and is learnt as bias. The guard (on in
// `paper`, off in `paper_literal`) additionally requires the block's |mean gyr~ - b^| <
// guard_rate_max and its mean | |f~| - G | < guard_accel_tol_mps2.
// [decision] Which samples eq. 3 learns from. The paper says the gyro output *during* a span that
// passed the test is the bias. The test only fails some time after a motion starts (d^ is a
// low-pass), so learning from the current sample takes in the slow start of every turn. By default
// eq. 3 therefore learns from the rate learn_delay_s back (the mean over a 1/kDelayBlocks slice of
// that delay), which lies inside the verified span as long as still_time_s covers the delay;
// learn_delay_s = 0 is the literal reading.
//
// Default thresholds (the paper gives none; it asks for "a very small threshold"): at rest d^ sits
// near E| |n_j| - |n_{j-1}| | ~ 1.1 sqrt(2) sigma_T with sigma_T = density / sqrt(interval), 0.1 deg/s
// for 7 mdps/sqrt(Hz) and 0.01 s, so eps_d = 0.2 deg/s is just above that floor; T_still = 2 s.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "imubench/core/params.hpp"
#include "imubench/core/renamed_key.hpp"
#include "imubench/estimator/time_blocks.hpp"

namespace imubench {

/// Slices of the learning delay line (the delay is exact to delay / kDelayBlocks or one sample).
inline constexpr int kDelayBlocks = 64;

struct BiasTrackerParams {
  double change_interval_s = 0.01;           ///< [decision] d is the change of |mean gyr~| between intervals this long (s); 0 = every sample
  double change_time_constant_s = 0.0949122; ///< eq. 2 low-pass time constant (s); alpha = 0.9 per 0.01 s
  double still_threshold = 0.2 * kDegToRad;  ///< eps_d: filtered |gyr| change below which the gyro may be still (rad/s)
  double still_time_s = 2.0;                 ///< T_still: how long the test must hold before the bias is learnt (s)
  double bias_time_constant_s = 0.994992;    ///< eq. 3 low-pass time constant (s); beta = 0.99 per 0.01 s
  double learn_delay_s = 1.0;                ///< [decision] eq. 3 learns from the rate this long ago (s); 0 = current
  bool guard = true;                         ///< add the rate and gravity guard ([decision], not in the paper)
  double guard_rate_max = 3.0 * kDegToRad;   ///< guard: largest |gyr - b^| taken as still (rad/s)
  double guard_accel_tol_mps2 = 0.5;         ///< guard: largest | |f| - G | taken as still (m/s^2)
  double gravity_mps2 = 9.81;                ///< G, local gravity magnitude (m/s^2)
  Eigen::Vector3d initial_bias = Eigen::Vector3d::Zero();  ///< b^ before anything is learnt (rad/s)

  template <class V>
  void visit(V& v) {
    v.value({"change_interval_s", "s", 1.0, Range::atLeast(0.0),
             "eq. 2: d is the change of |mean gyr| between intervals this long (0.01: the paper's samples at 100 Hz; 0: every sample, paper_literal)"},
            change_interval_s);
    v.value({"change_time_constant_s", "s", 1.0, Range::above(0.0),
             "eq. 2: time constant of the low-pass of d (0.0949: alpha = 0.9 per 0.01 s)"}, change_time_constant_s);
    v.value({"still_threshold_dps", "deg/s", kRadToDeg, Range::above(0.0),
             "filtered |gyr| change below which the gyro may be rotation-still"}, still_threshold);
    v.value({"still_time_s", "s", 1.0, Range::atLeast(0.0),
             "time the stillness test must hold before the bias is learnt"}, still_time_s);
    v.value({"bias_time_constant_s", "s", 1.0, Range::above(0.0),
             "eq. 3: time constant of the bias low-pass (0.995: beta = 0.99 per 0.01 s)"}, bias_time_constant_s);
    v.value({"learn_delay_s", "s", 1.0, Range::closed(0.0, 10.0),
             "eq. 3 learns from the rate this long ago, inside the verified still span (0: current)"},
            learn_delay_s);
    v.value({"guard", "-", 1.0, Range::any(),
             "also require a small rate and |f| close to G (rejects constant-rate turns)"}, guard);
    v.value({"guard_rate_max_dps", "deg/s", kRadToDeg, Range::above(0.0),
             "guard: largest bias-corrected rate taken as still"}, guard_rate_max);
    v.value({"guard_accel_tol_mps2", "m/s^2", 1.0, Range::above(0.0),
             "guard: largest | |f| - G | taken as still"}, guard_accel_tol_mps2);
    v.value({"gravity_mps2", "m/s^2", 1.0, Range::above(0.0), "local gravity magnitude G",
             EnvironmentValue::kGravity}, gravity_mps2);
    v.value({"initial_bias_dps", "deg/s", kRadToDeg, Range::any(), "bias estimate before anything is learnt"},
            initial_bias);
    renamedKey(v, "alpha", "change_time_constant_s", "a time constant in s: alpha = exp(-0.01 s / tau)");
    renamedKey(v, "beta", "bias_time_constant_s", "a time constant in s: beta = exp(-dt / tau)");
    renamedKey(v, "learn_delay_samples", "learn_delay_s", "a delay in s");
  }
};

class BiasTracker {
 public:
  /// One change interval being summed.
  struct Block {
    Eigen::Vector3d gyr_sum_B = Eigen::Vector3d::Zero();  ///< sum of gyr~ (rad/s)
    double acc_deviation_sum_mps2 = 0.0;                  ///< sum of | |f~| - G | (m/s^2)
    double duration_s = 0.0;                              ///< sum of the steps (s)
    int count = 0;                                        ///< samples
  };

  struct State {
    Eigen::Vector3d bias = Eigen::Vector3d::Zero();  ///< b^ (rad/s)
    Block block;                                     ///< the change interval being summed
    double previous_rate_norm = 0.0;                 ///< |w_{j-1}|, mean rate of the last closed interval (rad/s)
    double filtered_change = 0.0;                    ///< d^_j of eq. 2 (rad/s)
    double still_timer_s = 0.0;                      ///< how long the stillness test has held (s)
    bool has_previous = false;                       ///< false until the first interval closed
    bool candidate = false;                          ///< the test (and guard) passed at the last closed interval
    bool still = false;                              ///< rotation-still at the last sample
    TimeBlocks<Eigen::Vector3d, kDelayBlocks> delay_line{Eigen::Vector3d::Zero()};  ///< past gyr~, for eq. 3
  };

  explicit BiasTracker(const BiasTrackerParams& params);

  void reset();
  /// After a gap in the samples: the stillness test starts over (nothing measures the change of
  /// the rate across the gap); the bias estimate is kept.
  void restart();

  /// One gyro + accelerometer sample (rad/s, m/s^2) and the time since the previous one (s).
  /// Returns the bias estimate b^ after this sample (rad/s).
  const Eigen::Vector3d& update(const Eigen::Vector3d& gyr_B, const Eigen::Vector3d& acc_B, double dt_s);

  const Eigen::Vector3d& bias() const { return state_.bias; }
  bool still() const { return state_.still; }
  const BiasTrackerParams& params() const { return params_; }
  const State& state() const { return state_; }
  void setState(const State& state) { state_ = state; }

 private:
  void closeBlock();

  BiasTrackerParams params_;
  State state_;
};

}  // namespace imubench

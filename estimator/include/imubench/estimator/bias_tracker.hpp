#pragma once
// Gyroscope bias tracker (paper eqs. 1-3, algorithm.md section 2).
//
// Model (1): gyr~ = omega_B + b_g + eps_g, b_g slowly time-varying (rad/s).
// Stillness test (2): d_k = | |gyr~_k| - |gyr~_{k-1}| |, filtered d^_k = (1 - alpha) d_k + alpha d^_{k-1};
//   the gyro is "rotation-still" once d^ < still_threshold has held for still_time_s.
// Bias update (3), only while still: b^_k = (1 - beta) gyr~_k + beta b^_{k-1}; else b^_k = b^_{k-1}.
// The corrected rate omega^ = gyr~ - b^ feeds the EKF and the complementary filter.
//
// [decision] The paper's test only sees changes of |gyr~|, so a constant-rate rotation (a
// turntable) passes it and is learnt as bias. The optional guard additionally requires
// |gyr~_k - b^_{k-1}| < guard_rate_max and | |f~| - G | < guard_accel_tol_mps2. Off by default
// (paper-faithful); the testbench shows both.
// alpha and beta are per-sample weights, as in the paper, so their time constants scale with the
// sample rate (tau = dt / (1 - beta)).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "imubench/core/params.hpp"

namespace imubench {

struct BiasTrackerParams {
  double alpha = 0.9;                              ///< eq. 2 weight of the previous filtered |gyr| change, per sample (-)
  double beta = 0.99;                              ///< eq. 3 weight of the previous bias, per sample (-); 1 s at 100 Hz
  double still_threshold = 0.5 * kDegToRad;        ///< eps_d: filtered |gyr| change below which the gyro may be still (rad/s)
  double still_time_s = 1.0;                       ///< T_still: how long the test must hold before the bias is learnt (s)
  bool guard = false;                              ///< add the rate and gravity guard ([decision], not in the paper)
  double guard_rate_max = 3.0 * kDegToRad;         ///< guard: largest |gyr - b^| taken as still (rad/s)
  double guard_accel_tol_mps2 = 0.5;               ///< guard: largest | |f| - G | taken as still (m/s^2)
  double gravity_mps2 = 9.81;                      ///< G, local gravity magnitude (m/s^2)
  Eigen::Vector3d initial_bias = Eigen::Vector3d::Zero();  ///< b^ before anything is learnt (rad/s)

  template <class V>
  void visit(V& v) {
    v.value({"alpha", "-", 1.0, Range{0.0, 1.0, false, true},
             "eq. 2: weight of the previous filtered |gyr| change, per sample"}, alpha);
    v.value({"beta", "-", 1.0, Range{0.0, 1.0, false, true},
             "eq. 3: weight of the previous bias estimate, per sample"}, beta);
    v.value({"still_threshold_dps", "deg/s", kRadToDeg, Range::above(0.0),
             "filtered |gyr| change below which the gyro may be rotation-still"}, still_threshold);
    v.value({"still_time_s", "s", 1.0, Range::atLeast(0.0),
             "time the stillness test must hold before the bias is learnt"}, still_time_s);
    v.value({"guard", "-", 1.0, Range::any(),
             "also require a small rate and |f| close to G (rejects constant-rate turns)"}, guard);
    v.value({"guard_rate_max_dps", "deg/s", kRadToDeg, Range::above(0.0),
             "guard: largest bias-corrected rate taken as still"}, guard_rate_max);
    v.value({"guard_accel_tol_mps2", "m/s^2", 1.0, Range::above(0.0),
             "guard: largest | |f| - G | taken as still"}, guard_accel_tol_mps2);
    v.value({"gravity_mps2", "m/s^2", 1.0, Range::above(0.0), "local gravity magnitude G"}, gravity_mps2);
    v.value({"initial_bias_dps", "deg/s", kRadToDeg, Range::any(), "bias estimate before anything is learnt"},
            initial_bias);
  }
};

class BiasTracker {
 public:
  struct State {
    Eigen::Vector3d bias = Eigen::Vector3d::Zero();  ///< b^ (rad/s)
    double previous_rate_norm = 0.0;                 ///< |gyr~_{k-1}| (rad/s)
    double filtered_change = 0.0;                    ///< d^_k of eq. 2 (rad/s)
    double still_timer_s = 0.0;                      ///< how long the stillness test has held (s)
    bool has_previous = false;                       ///< false until the first sample
    bool still = false;                              ///< rotation-still at the last sample
  };

  explicit BiasTracker(const BiasTrackerParams& params);

  void reset();

  /// One gyro + accelerometer sample (rad/s, m/s^2) and the time since the previous one (s).
  /// Returns the bias estimate b^ after this sample (rad/s).
  const Eigen::Vector3d& update(const Eigen::Vector3d& gyr_B, const Eigen::Vector3d& acc_B, double dt_s);

  const Eigen::Vector3d& bias() const { return state_.bias; }
  bool still() const { return state_.still; }
  const BiasTrackerParams& params() const { return params_; }
  const State& state() const { return state_; }
  void setState(const State& state) { state_ = state; }

 private:
  BiasTrackerParams params_;
  State state_;
};

}  // namespace imubench

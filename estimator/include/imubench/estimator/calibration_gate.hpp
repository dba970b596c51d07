#pragma once
// Calibration-done gate (paper section 3.2, algorithm.md section 4), every parameter in seconds, in
// units of the magnetometer's noise or as an angle of the field.
//
// A sliding window holds the values of |h^| (uT) of the last window_s seconds. Its RMS deviation
// from the window mean,
//   rms = sqrt( (1/N) sum_i (|h^|_i - mean)^2 )   over the N readings of the window,
// is the convergence measure. Once the window is full and rms < tau has held for stable_time_s,
// the magnetometer is declared calibrated and may enter the nine-axis fusion. The gate is
// latched: once open it stays open until reset() (a later disturbance is the trust function's
// job, eq. 11, not the gate's).
// [decision] tau = rms_threshold_sigmas * sigma_m, sigma_m the magnetometer noise in use (the
// EKF's, fixed or estimated at rest): at rest the RMS of |h^| is about sigma_m, so a threshold in
// uT means something else on every sensor and, for a noise density, at every rate. 5/3 is the
// paper's 0.5 uT for its 0.3 uT.
// [decision] ... but never below sqrt(sigma_m^2 + (|h^| sin(direction_allowance_deg) / sqrt 2)^2):
// the RMS the window shows, in motion, for a calibration whose residual turns the field by that
// angle (RMS over directions). A residual e (uT) spreads |h^| by e.n, RMS |e|/sqrt 3 over field
// directions n, and turns the field by |e x n|/|h|, RMS |e| sqrt(2/3)/|h|: so a spread of
// |h| theta / sqrt 2 is a direction error of theta. A noise rule alone asks more of a quiet sensor
// than its heading needs (the simulated 0.31 uT in 55 uT: 5/3 sigma_m admits 0.6 deg, so the gate
// can wait past the shake) and less of a noisy one (BROAD's 0.63-0.67 uT in 41-47 uT:
// 1.4-1.6 deg). The default 1 deg is the heading accuracy the paper claims; where the noise rule
// admits more (on every BROAD trial), it stands.
// [decision] The timer also requires the calibration to be observable and converged (evidence
// given by the caller, MagEkf):
//   observability >= min_observability_rad  (MagEkf::observability(): field directions spread
//     over the sphere, weighted by the rotation between readings, so rate- and noise-free; a
//     rest adds nothing, directions spread evenly add 1/3 per radian turned);
//   hard_iron_sigma_uT <= max_hard_iron_sigma * |h^|  (the EKF's own 1-sigma on V, largest
//     direction, as a fraction of the field: 0.03 is about 1.7 deg of field direction).
// At rest |h^| is steady whether or not the calibration is right, so the paper's rule alone
// (min_observability_rad = 0, max_hard_iron_sigma = 0: no bound) opens during a rest before the
// calibration shake and fuses an uncalibrated field.
// The window is summed in blocks of window_s / kGateWindowBlocks (O(1) a sample, no allocation;
// the RMS is recomputed as each block closes); a block counts if at least half of it lies inside
// window_s.

#include <limits>
#include <string>
#include <vector>

#include "imubench/core/params.hpp"
#include "imubench/core/renamed_key.hpp"
#include "imubench/estimator/time_blocks.hpp"

#include <Eigen/Core>

namespace imubench {

/// The window is summed in blocks of window_s / kGateWindowBlocks; twice as many are held, since a
/// block closes at the sample nearest to its length and may be up to half a step shorter.
inline constexpr int kGateWindowBlocks = 50;
inline constexpr int kGateBlocks = 2 * kGateWindowBlocks;

struct CalibrationGateParams {
  double window_s = 1.0;                ///< N: length of the sliding window of |h^| (s); the paper's 100 samples at 100 Hz
  double rms_threshold_sigmas = 5.0 / 3.0;  ///< tau_rmse in units of sigma_m (-); the paper's 0.5 uT for 0.3 uT
  double direction_allowance_deg = 1.0;  ///< [decision] field-direction error whose |h^| spread tau also admits (deg); 0 = paper
  double stable_time_s = 1.0;           ///< T_stable: how long the RMS must stay below tau (s)
  double min_observability_rad = 0.02;  ///< [decision] least EKF observability for the timer to run (rad); 0 = paper
  double max_hard_iron_sigma = 0.03;    ///< [decision] largest EKF 1-sigma of V over |h^| for the timer to run (-); 0 = no bound (paper)

  template <class V>
  void visit(V& v) {
    v.value({"window_s", "s", 1.0, Range::above(0.0), "length of the sliding window of |h|"}, window_s);
    v.value({"rms_threshold_sigmas", "sigma_m", 1.0, Range::above(0.0),
             "RMS deviation of |h| counted as steady, in units of the magnetometer noise sigma_m"},
            rms_threshold_sigmas);
    v.value({"direction_allowance_deg", "deg", 1.0, Range::closed(0.0, 30.0),
             "the threshold is at least the RMS of |h| that a calibration this far off in field direction gives in motion (0: the noise rule alone, paper)"},
            direction_allowance_deg);
    v.value({"stable_time_s", "s", 1.0, Range::atLeast(0.0), "how long the RMS must stay below the threshold"},
            stable_time_s);
    v.value({"min_observability_rad", "rad", 1.0, Range::atLeast(0.0),
             "least MagEkf::observability() for the timer to run (0: paper's rule)"}, min_observability_rad);
    v.value({"max_hard_iron_sigma", "-", 1.0, Range::atLeast(0.0),
             "largest EKF 1-sigma of the hard iron over |h| for the timer to run (0: no bound, paper's rule)"},
            max_hard_iron_sigma);
    renamedKey(v, "window_samples", "window_s", "a window in s");
    renamedKey(v, "rms_threshold_uT", "rms_threshold_sigmas", "in units of the magnetometer noise sigma_m");
    renamedKey(v, "min_observability", "min_observability_rad", "weighted by the rotation between readings");
  }
};

/// What the caller knows of the calibration when it hands the gate one |h^|.
struct GateEvidence {
  double noise_sigma_uT = 0.0;      ///< sigma_m in use (uT)
  double observability_rad = std::numeric_limits<double>::infinity();  ///< MagEkf::observability() (rad)
  double hard_iron_sigma_uT = 0.0;  ///< EKF 1-sigma of V, largest direction (uT)
};

class CalibrationGate {
 public:
  /// A block sums (|h^| - shift, (|h^| - shift)^2).
  using Blocks = TimeBlocks<Eigen::Vector2d, kGateBlocks>;

  struct State {
    Blocks blocks{Eigen::Vector2d::Zero()};  ///< the window, summed in blocks
    double shift_uT = 0.0;          ///< first |h^| after reset: the sums are of deviations from it (uT)
    bool has_shift = false;
    bool full = false;              ///< the blocks span window_s
    double rms_uT = 0.0;            ///< RMS deviation of the full window from its mean (uT); 0 until full
    bool steady = false;            ///< RMS, observability and hard iron within bounds at the last block
    double stable_timer_s = 0.0;    ///< how long `steady` has held (s)
    bool calibrated = false;        ///< latched: true once the gate has opened
  };

  explicit CalibrationGate(const CalibrationGateParams& params);

  /// Empties the window and closes the gate.
  void reset();

  /// One value of |h^| (uT), the time since the previous one (s) and what is known of the
  /// calibration. Returns calibrated().
  bool update(double field_norm_uT, double dt_s, const GateEvidence& evidence);

  bool calibrated() const { return state_.calibrated; }
  /// RMS deviation of the window from its mean (uT); 0 until the window is full.
  double windowRms_uT() const { return state_.rms_uT; }
  /// tau in uT for a noise sigma_m and a field of |h^| = field_norm_uT.
  double threshold_uT(double noise_sigma_uT, double field_norm_uT) const;
  const CalibrationGateParams& params() const { return params_; }
  const State& state() const { return state_; }
  void setState(const State& state) { state_ = state; }

 private:
  void closeWindow(const GateEvidence& evidence, double field_norm_uT);

  CalibrationGateParams params_;
  double spread_per_field_;  ///< sin(direction_allowance) / sqrt 2: the allowed RMS of |h^| per uT of field
  State state_;
};

}  // namespace imubench

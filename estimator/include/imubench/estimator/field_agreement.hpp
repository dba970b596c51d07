#pragma once
// Agreement of the calibrated field with the field the gyro predicts: the magnetic disturbance
// test that the field's norm and dip cannot make.
//
// A world-fixed field turns in the body frame exactly as the gyro says. u_B, the unit direction
// of the field last accepted, is carried by the bias-corrected rate every step,
//   u_B ← Δqᵀ u_B,   Δq = exp(½ ω_B Δt),
// and each fresh reading ĥ_B is compared with it in the horizontal plane of the current tilt
// estimate (up direction v̂_B): α = ∠(ĥ_⊥, u_⊥), x_⊥ = x − (x·v̂_B) v̂_B, the magnetic heading's
// change that the gyro does not explain. (The full angle between ĥ_B and u_B would see a turn of
// the horizontal part by δ as δ cos(dip) only; a change of dip is the dip test's.) A field that
// turned in the world (a magnet near by, a steel door; an offset at right angles to the Earth's
// field or a turn of its horizontal part, which leave norm and dip as they were) shows as α
// growing faster than the gyro's errors can make it grow.
//   agrees ⇔ α < max(threshold, noise_sigmas σ_m / ‖ĥ_⊥‖)   (or ‖ĥ_⊥‖, ‖u_⊥‖ too small to judge)
//   accepted (the caller's verdict: it agrees and no other test calls it disturbed): u_B follows
//     ĥ_B/‖ĥ_B‖ with k = 1 − exp(−Δt/tau_s), so the gyro is trusted over a horizon of tau_s only;
//   otherwise u_B is carried by the gyro alone: when the disturbance ends, the reading agrees again
//   without any reference having been learned from the disturbed field.
// [decision] tau_s = 1 s and threshold 10 deg. Over 1 s the gyro's own errors stay well below the
// threshold (a 1 % scale error at 500 deg/s turns u_B by 5 deg; a 4 ms lag between gyro and
// magnetometer, BROAD's, by 2 deg at 500 deg/s), while a field whose heading turns 20 deg within
// 1 s is flagged about 0.5 s into the turn (a first-order tracker lags a ramp r by
// r tau (1 − e^(−t/tau))). The threshold is VQF's dip threshold, the same bound on a field
// direction. The noise term keeps single readings of a weak horizontal field from false alarms:
// σ_m / ‖ĥ_⊥‖ is the heading noise of one reading (rad), 5 of it is 12 deg at BROAD's 0.7 µT on a
// 16.5 µT horizontal field and under 2 deg in the simulated 0.3 µT, 28 µT. A disturbance that
// turns the heading slower than threshold / tau (10 deg/s) is followed, not flagged: norm and dip
// are the tests for those.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "imubench/core/params.hpp"

namespace imubench {

struct FieldAgreementParams {
  bool enabled = true;                ///< run the test (false: every reading agrees)
  double tau_s = 1.0;                 ///< horizon over which the gyro's prediction is trusted (s)
  double threshold = 10.0 * kDegToRad;  ///< largest heading angle between the reading and the prediction (rad)
  double noise_sigmas = 5.0;          ///< the threshold is at least this many heading-noise sigmas of one reading (-)

  template <class V>
  void visit(V& v) {
    v.value({"enabled", "-", 1.0, Range::any(), "flag a field that turns otherwise than the gyro says"}, enabled);
    v.value({"tau_s", "s", 1.0, Range::above(0), "horizon over which the gyro-propagated field direction is trusted"},
            tau_s);
    v.value({"threshold_deg", "deg", kRadToDeg, Range::closed(0, 180),
             "largest angle between the field read and the field the gyro predicts, in the horizontal plane"},
            threshold);
    v.value({"noise_sigmas", "-", 1.0, Range::atLeast(0),
             "the threshold is at least this many sigmas of one reading's heading noise, sigma_m / |h horizontal|"},
            noise_sigmas);
  }
};

struct FieldAgreementState {
  Eigen::Vector3d u_B = Eigen::Vector3d::Zero();  ///< predicted unit field direction (body frame)
  bool has_reference = false;                     ///< u_B holds a direction
  double angle_rad = 0.0;                         ///< α of the last reading (rad)
};

/// Carry u_B by the body's turn over a step (every step with dt > 0, fresh field or not): turn_B =
/// quaternionFromVector(omega_B dt), which the caller shares with its other users.
void fieldAgreementPredict(const Eigen::Quaterniond& turn_B, FieldAgreementState& state);

/// Compare a fresh reading with u_B in the plane normal to up_B (unit, the estimated up direction in
/// the body frame), σ_m = sigma_uT: true if it agrees (or there is nothing to compare with, or the
/// test is off). Sets state.angle_rad. h_B must be usable (finite, non-zero).
bool fieldAgreementCheck(const FieldAgreementParams& params, const Eigen::Vector3d& h_B,
                         const Eigen::Vector3d& up_B, double sigma_uT, FieldAgreementState& state);

/// An accepted reading: u_B follows it over mag_dt_s (the first one is taken as it is).
void fieldAgreementAccept(const FieldAgreementParams& params, const Eigen::Vector3d& h_B, double mag_dt_s,
                          FieldAgreementState& state);

/// Start over from this reading: u_B = ĥ_B/‖ĥ_B‖ (a new field accepted as it is).
void fieldAgreementRestart(const Eigen::Vector3d& h_B, FieldAgreementState& state);

}  // namespace imubench

#pragma once
// Explicit complementary filter on SO(3) with two PI controllers and trust functions
// (Mahony/Euston form as modified by Cai et al. 2020, section 2.3, eqs. 8-11).
//
// State: q_WB (body to world, ENU), the error integrals I_a = ∫e_a dt, I_m = ∫e_m dt (in B, s).
// Inputs per step: bias-corrected rate omega_B (rad/s), specific force f_B (m/s^2), optionally a
// (calibrated) field h_B (uT); without h_B the step is six-axis.
//
//   measured directions   â = f_B / ‖f_B‖ (up in B),          n̂ = h_B / ‖h_B‖
//                         [decision, option acc_low_pass_s = τ_a > 0] f_B ← f̄_B, the specific
//                         force low-passed in the body frame and carried along by the gyro:
//                           f̄_B ← Δqᵀ f̄_B (Δq = exp(½ ω Δt), every step),  f̄_B += k (f~_B − f̄_B),
//                           k = 1 − exp(−Δt_a/τ_a) (fresh readings only).
//                         A world-fixed vector (gravity) is carried without lag, while the linear
//                         acceleration, whose mean over τ_a is Δv/τ_a, averages out; so â keeps
//                         the inclination and ξ_a (on ‖f̄_B‖) stays near 1 in fast motion, where
//                         ‖f~‖ − G alone distrusts the accelerometer and the inclination drifts on
//                         the gyro (VQF's low-pass in its almost-inertial frame, in the body).
//   estimated directions  v̂ = R(q)ᵀ e_z,                       h_W = R(q) n̂,
//                         b_W = (‖h_W,xy‖ sin D, ‖h_W,xy‖ cos D, h_W,z),   ŵ = R(q)ᵀ b_W
//                         (north = +y; D = declination, 0 gives the paper's b_W = (0, ‖h_W,xy‖, h_W,z))
//   errors                e_a = â × v̂,   e_m = n̂ × ŵ   (optionally e_m ← (e_m·v̂) v̂, heading only)
//   trust (8, 9, 11)      ξ_a = exp(−λ_a |‖f_B‖ − G|),   ξ_m = r exp(−λ_m |‖h_B‖ − M|), r ∈ [0, 1] a
//                         disturbance rejection's verdict (1 in the paper; paper_estimator.hpp)
//   PI controllers (10)   ω_c = K_p,a0 ξ_a e_a + K_i,a I_a + K_p,m0 ξ_m e_m + K_i,m I_m
//   integrals             I_a += e_a Δt, I_m += e_m Δt (paper); [decision, option] trust-weighted:
//                         I_a += ξ_a e_a Δt, I_m += ξ_m e_m Δt, so a distrusted or rejected reading
//                         (fast motion, a disturbance, no fresh field) leaves them frozen; and
//                         limited: each integral term |K_i I| is clamped to integral_limit, the
//                         largest gyro bias the integrators may stand in for (no wind-up).
//   propagation           q_k = q_{k−1} ⊗ exp(½ (omega_B + ω_c) Δt), normalised
//
// The same core runs Mahony's fixed-gain filter (λ = 0, one K_p and K_i for both directions, see
// mahony.hpp) and the fusion stage of the paper's estimator (paper_estimator.hpp).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

#include "imubench/core/params.hpp"

namespace imubench {

/// Trust in the accelerometer, eqs. 8-9: exp(−λ_a |‖f‖ − G|) (λ_a in 1/(m/s^2)).
inline double accTrust(double f_norm_mps2, double gravity_mps2, double lambda_a_per_mps2) {
  return std::exp(-lambda_a_per_mps2 * std::abs(f_norm_mps2 - gravity_mps2));
}

/// Trust in the calibrated field, eq. 11: exp(−λ_m |‖ĥ‖ − M|) (λ_m in 1/uT).
inline double magTrust(double h_norm_uT, double field_norm_uT, double lambda_m_per_uT) {
  return std::exp(-lambda_m_per_uT * std::abs(h_norm_uT - field_norm_uT));
}

/// e_a = â × v̂ for the unit up direction â_B measured by the accelerometer.
Eigen::Vector3d accError(const Eigen::Quaterniond& q_WB, const Eigen::Vector3d& a_hat_B);

/// e_m = n̂ × ŵ for the unit field direction n̂_B; the reference keeps the inclination of
/// R(q) n̂ and points its horizontal part at magnetic north, north_W = magneticNorth(D).
Eigen::Vector3d magError(const Eigen::Quaterniond& q_WB, const Eigen::Vector3d& n_hat_B,
                         const Eigen::Vector2d& north_W);

/// The horizontal unit direction of magnetic north in W, (sin D, cos D) for the declination D
/// east of +y (rad): worked out once, not per sample.
inline Eigen::Vector2d magneticNorth(double declination_rad) {
  return {std::sin(declination_rad), std::cos(declination_rad)};
}

/// (e·v̂) v̂ with v̂ = R(q)ᵀ e_z: the part of a body-frame correction that turns about the vertical.
Eigen::Vector3d verticalComponent(const Eigen::Quaterniond& q_WB, const Eigen::Vector3d& e_B);

/// User parameters of the complementary filter (the `fusion` group of the paper estimator).
struct ComplementaryParams {
  double kp_a = 1.0;               ///< K_p,a0: accelerometer proportional gain (1/s)
  double ki_a = 0.01;              ///< K_i,a: accelerometer integral gain (1/s^2)
  double kp_m = 1.0;               ///< K_p,m0: magnetometer proportional gain (1/s)
  double ki_m = 0.01;              ///< K_i,m: magnetometer integral gain (1/s^2)
  double lambda_a = 2.0;           ///< λ_a of eq. 9 (1/(m/s^2)); 0 = always trust (paper fig. 4: 2)
  double lambda_m = 0.1;           ///< λ_m of eq. 11 (1/uT); 0 = always trust
  double gravity_mps2 = 9.81;      ///< G of eq. 8 (m/s^2)
  double field_norm_uT = 54.5;     ///< M of eq. 11: local field magnitude (uT)
  double declination_rad = 0.0;    ///< D: magnetic north east of true north (rad); 0 = paper
  bool heading_only_mag = false;   ///< project e_m onto the vertical (false = paper's form)
  bool trust_weighted_integrals = true;  ///< [decision] I += ξ e Δt instead of e Δt (false = paper)
  double integral_limit = 0.5 * kDegToRad;  ///< [decision] largest |K_i I| of each integral (rad/s); 0 = no limit (paper)
  double acc_low_pass_s = 3.0;     ///< [decision] τ_a of f̄_B (s), VQF's published tau_acc; 0 = the raw f~ (paper)

  template <class V>
  void visit(V& v) {
    v.value({"kp_a_per_s", "1/s", 1.0, Range::atLeast(0), "K_p,a0: accelerometer proportional gain"}, kp_a);
    v.value({"ki_a_per_s2", "1/s^2", 1.0, Range::atLeast(0), "K_i,a: accelerometer integral gain"}, ki_a);
    v.value({"kp_m_per_s", "1/s", 1.0, Range::atLeast(0), "K_p,m0: magnetometer proportional gain"}, kp_m);
    v.value({"ki_m_per_s2", "1/s^2", 1.0, Range::atLeast(0), "K_i,m: magnetometer integral gain"}, ki_m);
    v.value({"lambda_a_per_mps2", "1/(m/s^2)", 1.0, Range::atLeast(0),
             "lambda_a of eq. 9: accelerometer trust decay; 0 = always trust"}, lambda_a);
    v.value({"lambda_m_per_uT", "1/uT", 1.0, Range::atLeast(0),
             "lambda_m of eq. 11: field trust decay; 0 = always trust"}, lambda_m);
    v.value({"gravity_mps2", "m/s^2", 1.0, Range::above(0), "G of eq. 8: local gravity",
             EnvironmentValue::kGravity}, gravity_mps2);
    v.value({"field_norm_uT", "uT", 1.0, Range::above(0), "M of eq. 11: local field magnitude",
             EnvironmentValue::kFieldMagnitude}, field_norm_uT);
    v.value({"declination_deg", "deg", kRadToDeg, Range::closed(-180, 180),
             "magnetic declination, east positive; 0 = the paper's reference (0, b_h, b_z)",
             EnvironmentValue::kDeclination}, declination_rad);
    v.value({"heading_only_mag", "-", 1.0, Range::any(),
             "project the field error onto the vertical so it corrects heading only"}, heading_only_mag);
    v.value({"trust_weighted_integrals", "-", 1.0, Range::any(),
             "integrate xi e dt instead of e dt: distrusted readings leave the integrals frozen (false: paper)"},
            trust_weighted_integrals);
    v.value({"integral_limit_dps", "deg/s", kRadToDeg, Range::atLeast(0),
             "largest |K_i I| of each integral term, the bias it may stand in for (0: no limit, paper)"},
            integral_limit);
    v.value({"acc_low_pass_s", "s", 1.0, Range::atLeast(0),
             "time constant of the specific force low-passed in the body frame (carried by the gyro) that the "
             "accelerometer correction and its trust use; 0: the raw reading (paper)"},
            acc_low_pass_s);
  }
};

/// The numbers one step uses. Derived from ComplementaryParams (paper) or MahonyParams.
struct ComplementaryCoeffs {
  double kp_a = 0.0;             ///< K_p,a0 (1/s)
  double ki_a = 0.0;             ///< K_i,a (1/s^2)
  double kp_m = 0.0;             ///< K_p,m0 (1/s)
  double ki_m = 0.0;             ///< K_i,m (1/s^2)
  double lambda_a = 0.0;         ///< λ_a (1/(m/s^2))
  double lambda_m = 0.0;         ///< λ_m (1/uT)
  double gravity_mps2 = 9.81;    ///< G (m/s^2)
  double field_norm_uT = 54.5;   ///< M (uT)
  Eigen::Vector2d north_W = magneticNorth(0.0);  ///< magneticNorth(D) (-)
  bool heading_only_mag = false; ///< e_m ← (e_m·v̂) v̂
  bool trust_weighted_integrals = false;  ///< I += ξ e Δt
  double integral_limit = 0.0;  ///< largest |K_i I| (rad/s); 0 = no limit
  double acc_low_pass_s = 0.0;  ///< τ_a of f̄_B (s); 0 = the raw reading
  double xi_m_factor = 1.0;     ///< multiplies ξ_m: a disturbance rejection's verdict, set per step (-)

  static ComplementaryCoeffs fromParams(const ComplementaryParams& p);
};

/// What evolves.
struct ComplementaryState {
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();  ///< attitude, body to world
  Eigen::Vector3d integral_a_B = Eigen::Vector3d::Zero();    ///< I_a = ∫e_a dt (s)
  Eigen::Vector3d integral_m_B = Eigen::Vector3d::Zero();    ///< I_m = ∫e_m dt (s)
  Eigen::Vector3d f_low_B = Eigen::Vector3d::Zero();         ///< f̄_B, the low-passed specific force (m/s^2)
  bool f_low_started = false;                                ///< f̄_B holds a reading
  bool initialized = false;                                  ///< initial attitude taken
};

/// What one step saw.
struct ComplementaryDiagnostics {
  Eigen::Vector3d e_a_B = Eigen::Vector3d::Zero();      ///< accelerometer error (-)
  Eigen::Vector3d e_m_B = Eigen::Vector3d::Zero();      ///< field error (-), zero if unused
  Eigen::Vector3d omega_c_B = Eigen::Vector3d::Zero();  ///< correction rate (rad/s)
  double xi_a = 0.0;           ///< accelerometer trust (-), 0 if rejected
  double xi_m = 0.0;           ///< field trust (-), 0 if unused or rejected
  bool acc_rejected = false;   ///< f_B zero or non-finite: no accelerometer correction
  bool mag_rejected = false;   ///< h_B given but zero or non-finite: no field correction
};

/// Integral correction K_i,a I_a + K_i,m I_m (rad/s): minus the gyro bias the integrators learned.
Eigen::Vector3d integralCorrection(const ComplementaryCoeffs& c, const ComplementaryState& s);

/// How long each reading of a step stands for (s): the time since that channel's previous fused
/// reading (sample_validity.hpp), so that a slower or held channel corrects at the same rate per
/// second. Equal to the step's dt when every channel is fresh at every sample.
struct CorrectionIntervals {
  double acc_s = 0.0;  ///< accelerometer (s)
  double mag_s = 0.0;  ///< magnetometer (s)
};

/// One step of eqs. 8-11 (see the model block). f_B == nullptr: no accelerometer correction this
/// step (I_a frozen); h_B == nullptr: no field term (six-axis, or no fresh field; I_m frozen).
/// The proportional and integral terms of each reading are weighted by its interval over dt_s.
/// dt_s = 0 changes nothing. Never throws; unusable f_B / h_B are skipped and flagged in d.
/// turn_B: quaternionFromVector(omega_B dt_s) if the caller has it already (nullptr: computed here
/// when the low-passed force needs it).
void complementaryStep(const ComplementaryCoeffs& c, const Eigen::Vector3d& omega_B,
                       const Eigen::Vector3d* f_B, const Eigen::Vector3d* h_B, double dt_s,
                       const CorrectionIntervals& intervals, ComplementaryState& s,
                       ComplementaryDiagnostics& d, const Eigen::Quaterniond* turn_B = nullptr);

/// The same with every reading fresh: both intervals equal dt_s.
inline void complementaryStep(const ComplementaryCoeffs& c, const Eigen::Vector3d& omega_B,
                              const Eigen::Vector3d& f_B, const Eigen::Vector3d* h_B, double dt_s,
                              ComplementaryState& s, ComplementaryDiagnostics& d) {
  complementaryStep(c, omega_B, &f_B, h_B, dt_s, CorrectionIntervals{dt_s, dt_s}, s, d);
}

}  // namespace imubench

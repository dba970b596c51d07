#include "imubench/estimator/complementary.hpp"

#include <cmath>

#include "imubench/estimator/attitude_init.hpp"
#include "imubench/estimator/low_pass.hpp"
#include "imubench/estimator/quaternion.hpp"

namespace imubench {
namespace {

/// I += w e dt, then |K_i I| clamped to the limit (0: none).
void integrate(Eigen::Vector3d& integral, const Eigen::Vector3d& e, double weight, double dt_s, double ki,
               double limit) {
  integral += weight * e * dt_s;
  if (!(limit > 0.0)) return;
  const double term = ki * integral.norm();
  if (term > limit) integral *= limit / term;
}

/// f̄_B carried into this step's body frame by the rate over dt, then (fresh usable reading)
/// low-passed towards it. Returns f̄_B, or nullptr while it holds no reading.
const Eigen::Vector3d* lowPassedForce(const ComplementaryCoeffs& c, const Eigen::Vector3d& omega_B,
                                      const Eigen::Quaterniond* turn_B, const Eigen::Vector3d* f_B, double dt_s,
                                      double acc_dt_s, ComplementaryState& s) {
  if (s.f_low_started) {
    s.f_low_B = (turn_B != nullptr ? *turn_B : quaternionFromVector(omega_B * dt_s)).conjugate() * s.f_low_B;
  }
  if (f_B != nullptr && usableDirection(*f_B)) {
    if (!s.f_low_started) {
      s.f_low_B = *f_B;
      s.f_low_started = true;
    } else {
      s.f_low_B += firstOrderGain(c.acc_low_pass_s, acc_dt_s) * (*f_B - s.f_low_B);
    }
  } else if (f_B != nullptr) {
    return f_B;  // an unusable reading is flagged as such below
  }
  return f_B != nullptr && s.f_low_started ? &s.f_low_B : nullptr;
}

}  // namespace

Eigen::Vector3d accError(const Eigen::Quaterniond& q_WB, const Eigen::Vector3d& a_hat_B) {
  const Eigen::Vector3d v_hat_B = q_WB.conjugate() * Eigen::Vector3d::UnitZ();
  return a_hat_B.cross(v_hat_B);
}

Eigen::Vector3d magError(const Eigen::Quaterniond& q_WB, const Eigen::Vector3d& n_hat_B,
                         const Eigen::Vector2d& north_W) {
  const Eigen::Vector3d h_W = q_WB * n_hat_B;
  const double horizontal = std::hypot(h_W.x(), h_W.y());
  const Eigen::Vector3d b_W(horizontal * north_W.x(), horizontal * north_W.y(), h_W.z());
  const Eigen::Vector3d w_hat_B = q_WB.conjugate() * b_W;
  return n_hat_B.cross(w_hat_B);
}

Eigen::Vector3d verticalComponent(const Eigen::Quaterniond& q_WB, const Eigen::Vector3d& e_B) {
  const Eigen::Vector3d v_hat_B = q_WB.conjugate() * Eigen::Vector3d::UnitZ();
  return e_B.dot(v_hat_B) * v_hat_B;
}

ComplementaryCoeffs ComplementaryCoeffs::fromParams(const ComplementaryParams& p) {
  ComplementaryCoeffs c;
  c.kp_a = p.kp_a;
  c.ki_a = p.ki_a;
  c.kp_m = p.kp_m;
  c.ki_m = p.ki_m;
  c.lambda_a = p.lambda_a;
  c.lambda_m = p.lambda_m;
  c.gravity_mps2 = p.gravity_mps2;
  c.field_norm_uT = p.field_norm_uT;
  c.north_W = magneticNorth(p.declination_rad);
  c.heading_only_mag = p.heading_only_mag;
  c.trust_weighted_integrals = p.trust_weighted_integrals;
  c.integral_limit = p.integral_limit;
  c.acc_low_pass_s = p.acc_low_pass_s;
  return c;
}

Eigen::Vector3d integralCorrection(const ComplementaryCoeffs& c, const ComplementaryState& s) {
  return c.ki_a * s.integral_a_B + c.ki_m * s.integral_m_B;
}

void complementaryStep(const ComplementaryCoeffs& c, const Eigen::Vector3d& omega_B,
                       const Eigen::Vector3d* f_B, const Eigen::Vector3d* h_B, double dt_s,
                       const CorrectionIntervals& intervals, ComplementaryState& s,
                       ComplementaryDiagnostics& d, const Eigen::Quaterniond* turn_B) {
  d = ComplementaryDiagnostics{};
  if (!(dt_s > 0.0)) return;
  Eigen::Vector3d omega_c_B = Eigen::Vector3d::Zero();
  if (c.acc_low_pass_s > 0.0) f_B = lowPassedForce(c, omega_B, turn_B, f_B, dt_s, intervals.acc_s, s);

  // accelerometer: error at the previous attitude, trust (8, 9), PI term (10)
  if (f_B != nullptr) {
    d.acc_rejected = !usableDirection(*f_B);
    if (!d.acc_rejected) {
      const double f_norm = f_B->norm();
      d.e_a_B = accError(s.q_WB, *f_B / f_norm);
      d.xi_a = accTrust(f_norm, c.gravity_mps2, c.lambda_a);
      integrate(s.integral_a_B, d.e_a_B, c.trust_weighted_integrals ? d.xi_a : 1.0, intervals.acc_s, c.ki_a,
                c.integral_limit);
      omega_c_B += c.kp_a * d.xi_a * d.e_a_B * (intervals.acc_s / dt_s);
    }
  }

  // field: the same with trust (11); absent in six-axis mode
  if (h_B != nullptr) {
    d.mag_rejected = !usableDirection(*h_B);
    if (!d.mag_rejected) {
      const double h_norm = h_B->norm();
      d.e_m_B = magError(s.q_WB, *h_B / h_norm, c.north_W);
      if (c.heading_only_mag) d.e_m_B = verticalComponent(s.q_WB, d.e_m_B);
      d.xi_m = c.xi_m_factor * magTrust(h_norm, c.field_norm_uT, c.lambda_m);
      integrate(s.integral_m_B, d.e_m_B, c.trust_weighted_integrals ? d.xi_m : 1.0, intervals.mag_s, c.ki_m,
                c.integral_limit);
      omega_c_B += c.kp_m * d.xi_m * d.e_m_B * (intervals.mag_s / dt_s);
    }
  }

  omega_c_B += integralCorrection(c, s);
  d.omega_c_B = omega_c_B;
  s.q_WB = integrateBodyRate(s.q_WB, omega_B + omega_c_B, dt_s);
}

}  // namespace imubench

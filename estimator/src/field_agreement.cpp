#include "imubench/estimator/field_agreement.hpp"

#include <algorithm>
#include <cmath>

#include "imubench/estimator/attitude_init.hpp"
#include "imubench/estimator/low_pass.hpp"
#include "imubench/estimator/quaternion.hpp"

namespace imubench {

void fieldAgreementPredict(const Eigen::Quaterniond& turn_B, FieldAgreementState& state) {
  if (state.has_reference) state.u_B = (turn_B.conjugate() * state.u_B).normalized();
}

bool fieldAgreementCheck(const FieldAgreementParams& params, const Eigen::Vector3d& h_B,
                         const Eigen::Vector3d& up_B, double sigma_uT, FieldAgreementState& state) {
  state.angle_rad = 0.0;
  if (!params.enabled || !state.has_reference) return true;
  const Eigen::Vector3d h_horizontal = h_B - h_B.dot(up_B) * up_B;
  const Eigen::Vector3d u_horizontal = state.u_B - state.u_B.dot(up_B) * up_B;
  const double h_norm = h_horizontal.norm();
  if (!(h_norm > kMinDirectionNorm * h_B.norm()) || !(u_horizontal.norm() > kMinDirectionNorm)) return true;
  // atan2 of |cross| and dot: accurate at small angles, where acos of the dot product is not
  state.angle_rad = std::atan2(h_horizontal.cross(u_horizontal).norm(), h_horizontal.dot(u_horizontal));
  return state.angle_rad < std::max(params.threshold, params.noise_sigmas * sigma_uT / h_norm);
}

void fieldAgreementAccept(const FieldAgreementParams& params, const Eigen::Vector3d& h_B, double mag_dt_s,
                          FieldAgreementState& state) {
  if (!state.has_reference) {
    fieldAgreementRestart(h_B, state);
    return;
  }
  const Eigen::Vector3d n_B = h_B.normalized();
  state.u_B = (state.u_B + firstOrderGain(params.tau_s, mag_dt_s) * (n_B - state.u_B)).normalized();
}

void fieldAgreementRestart(const Eigen::Vector3d& h_B, FieldAgreementState& state) {
  state.u_B = h_B.normalized();
  state.has_reference = true;
  state.angle_rad = 0.0;
}

}  // namespace imubench

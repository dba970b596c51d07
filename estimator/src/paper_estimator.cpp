#include "imubench/estimator/paper_estimator.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "imubench/estimator/quaternion.hpp"

namespace imubench {
namespace {

constexpr auto kNames = concatNames(
    std::array<std::string_view, 30>{
        "gyro_bias_x_radps", "gyro_bias_y_radps", "gyro_bias_z_radps",
        "hard_iron_x_uT", "hard_iron_y_uT", "hard_iron_z_uT",
        "soft_iron_00", "soft_iron_01", "soft_iron_02",
        "soft_iron_10", "soft_iron_11", "soft_iron_12",
        "soft_iron_20", "soft_iron_21", "soft_iron_22",
        "field_norm_uT", "xi_a", "xi_m", "mag_calibrated", "still", "gate_rms_uT", "gate_threshold_uT",
        "observability_rad", "hard_iron_sigma_uT", "mag_noise_sigma_uT",
        "ekf_update_rejected", "heading_reset", "acc_rejected", "mag_rejected", "mag_disturbed"},
    kSampleFlagNames9);

double flag(bool b) { return b ? 1.0 : 0.0; }

}  // namespace

PaperEstimatorParams PaperEstimatorParams::literal() {
  PaperEstimatorParams p;
  p.bias_tracker.guard = false;
  p.bias_tracker.learn_delay_s = 0.0;
  p.bias_tracker.change_interval_s = 0.0;
  p.mag_noise.estimate_at_rest = false;
  p.gate.min_observability_rad = 0.0;
  p.gate.max_hard_iron_sigma = 0.0;
  p.gate.direction_allowance_deg = 0.0;
  p.fusion.trust_weighted_integrals = false;
  p.fusion.integral_limit = 0.0;
  p.fusion.acc_low_pass_s = 0.0;
  p.field_norm_reference = FieldNormReference::kFixed;
  p.on_gate_open = GateOpenHeading::kNone;  // the paper switches to nine axes, nothing more
  p.mag_rejection.enabled = false;
  p.field_agreement.enabled = false;
  return p;
}

void PaperEstimatorParams::validate(const std::string& path, std::vector<std::string>& errors) const {
  mag_ekf.validate(path + ".mag_ekf", errors);
}

PaperEstimator::PaperEstimator(const PaperEstimatorParams& params)
    : params_(params),
      fusion_coeffs_(ComplementaryCoeffs::fromParams(params.fusion)),
      bias_tracker_(params.bias_tracker),
      mag_ekf_(params.mag_ekf),
      mag_noise_(params.mag_noise, params.mag_ekf.measurement_sigma_uT),
      gate_(params.gate) {
  reset();
}

void PaperEstimator::reset() {
  bias_tracker_.reset();
  mag_ekf_.reset();
  mag_noise_.reset();
  gate_.reset();
  fusion_ = PaperFusionState{};
  samples_ = SampleValidityState{};
  fusion_.field_norm_ref_uT = params_.fusion.field_norm_uT;
  diag_ = PaperEstimatorDiagnostics{};
}

void PaperEstimator::onGateOpen(const Eigen::Vector3d& h_B) {
  using H = PaperEstimatorParams::GateOpenHeading;
  if (params_.on_gate_open == H::kJump) fusion_.heading_reset_pending = true;
  if (params_.on_gate_open == H::kCatchUp) fusion_.catch_up_remaining_s = params_.catch_up_time_s;
  if (params_.field_norm_reference == PaperEstimatorParams::FieldNormReference::kAtGate) {
    fusion_.field_norm_ref_uT = h_B.norm();
  }
  // the field the gate has just accepted is the disturbance tests' reference
  fusion_.mag_rejection = acceptedMagRejectionState(params_.mag_rejection, h_B.norm(),
                                                    dipAngle(fusion_.filter.q_WB * h_B));
  fieldAgreementRestart(h_B, fusion_.field_agreement);
}

double PaperEstimator::rejectionWeight(const Eigen::Vector3d& h_B, const Eigen::Vector3d& omega_B,
                                       double mag_dt_s) {
  const MagRejectionParams& p = params_.mag_rejection;
  if (!p.enabled) return 1.0;
  if (mag_dt_s != mag_lp_dt_s_) {
    mag_lp_ = butterworth2(p.current_tau_s, mag_dt_s);
    mag_lp_dt_s_ = mag_dt_s;
  }
  const bool norm_dip_disturbed = magRejectionStep(p, mag_lp_, h_B.norm(), dipAngle(fusion_.filter.q_WB * h_B),
                                                   omega_B.norm(), mag_dt_s, fusion_.mag_rejection);
  const Eigen::Vector3d up_B = fusion_.filter.q_WB.conjugate() * Eigen::Vector3d::UnitZ();
  const bool agrees = fieldAgreementCheck(params_.field_agreement, h_B, up_B, mag_noise_.sigma_uT(),
                                          fusion_.field_agreement);
  diag_.mag_disturbed = norm_dip_disturbed || !agrees;
  if (!diag_.mag_disturbed) fieldAgreementAccept(params_.field_agreement, h_B, mag_dt_s, fusion_.field_agreement);
  const double factor = rejectionTimeFactor(p, mag_dt_s, diag_.mag_disturbed, fusion_.mag_rejection);
  // the budget spent, the field's direction is taken as it is: a lasting change is a new field
  if (diag_.mag_disturbed && std::isfinite(factor)) fieldAgreementRestart(h_B, fusion_.field_agreement);
  return 1.0 / factor;
}

void PaperEstimator::step(const ImuSample& sample, double dt_s) {
  diag_ = PaperEstimatorDiagnostics{};
  const CheckedSample checked = checkSample(params_.samples, sample, dt_s, samples_);
  diag_.samples = checked.flags;
  if (checked.skip) return;
  if (checked.restart) {
    bias_tracker_.restart();
    mag_ekf_.forgetField();
    fusion_.field_agreement.has_reference = false;  // the body turned by an unknown amount
    fusion_.filter.f_low_started = false;  // the low-passed force, too, is in a body turned by an unknown amount
    return;
  }

  // 1. gyro bias (eqs. 1-3), learnt from valid readings only
  const Eigen::Vector3d& bias = checked.gyr_valid
                                    ? bias_tracker_.update(checked.gyr_B, sample.acc_B, checked.dt_s)
                                    : bias_tracker_.bias();
  const Eigen::Vector3d omega_B = checked.gyr_B - bias;

  // 2. magnetometer EKF (eqs. 4-7): the rate of the interval that ends at this m~. Only a fresh,
  // finite, non-zero reading is fused; a zero one is a sensor fault, not a field.
  const bool mag_usable = checked.mag_B != nullptr && usableDirection(*checked.mag_B);
  if (mag_usable) mag_noise_.update(*checked.mag_B, checked.mag_dt_s, bias_tracker_.still());
  if (!mag_ekf_.initialized()) {
    if (mag_usable) mag_ekf_.initialize(*checked.mag_B);
  } else {
    mag_ekf_.predict(omega_B, checked.dt_s);
    if (mag_usable) mag_ekf_.update(*checked.mag_B, mag_noise_.sigma_uT() * mag_noise_.sigma_uT());
  }
  diag_.ekf_update_rejected = mag_ekf_.flags().update_rejected;

  // 3. calibrated field and 4. the gate on its norm (fresh readings only)
  const Eigen::Vector3d h_B = params_.field_source == PaperEstimatorParams::FieldSource::kCorrected
                                  ? mag_ekf_.correct(sample.mag_B)
                                  : mag_ekf_.field_B();
  const bool field_usable = mag_usable && mag_ekf_.initialized() && h_B.allFinite();
  diag_.field_norm_uT = mag_ekf_.initialized() && h_B.allFinite() ? h_B.norm() : 0.0;
  diag_.mag_rejected = checked.mag_B != nullptr && !field_usable;
  if (field_usable) {
    const bool was_open = gate_.calibrated();
    diag_.hard_iron_sigma_uT = mag_ekf_.hardIronSigma_uT();
    const GateEvidence evidence{mag_noise_.sigma_uT(), mag_ekf_.observability(), diag_.hard_iron_sigma_uT};
    if (gate_.update(diag_.field_norm_uT, checked.mag_dt_s, evidence) && !was_open) {
      onGateOpen(h_B);
    }
  }
  const Eigen::Vector3d* field_B = field_usable ? &h_B : nullptr;

  if (initializeOnFirstSample(params_.initial_attitude, checked.acc_B, field_B,
                              params_.fusion.declination_rad, fusion_.filter.initialized,
                              fusion_.filter.q_WB)) {
    return;
  }

  // 5. complementary filter (eqs. 8-11); six-axis until the gate opens
  ComplementaryCoeffs coeffs = fusion_coeffs_;
  coeffs.field_norm_uT = fusion_.field_norm_ref_uT;
  // the body's turn over the step: the field-agreement test and the low-passed force both carry a
  // vector by it (one sine and cosine for the two)
  const Eigen::Quaterniond turn_B = quaternionFromVector(omega_B * checked.dt_s);
  if (checked.dt_s > 0.0) fieldAgreementPredict(turn_B, fusion_.field_agreement);
  if (gate_.calibrated() && field_B != nullptr) coeffs.xi_m_factor = rejectionWeight(h_B, omega_B, checked.mag_dt_s);
  const bool catching_up = fusion_.catch_up_remaining_s > 0.0;
  const Eigen::Vector3d integral_m_before = fusion_.filter.integral_m_B;
  if (catching_up) {
    coeffs.kp_m *= params_.catch_up_gain_factor;
    coeffs.heading_only_mag = true;
    fusion_.catch_up_remaining_s -= checked.dt_s;
  }
  complementaryStep(coeffs, omega_B, checked.acc_B, gate_.calibrated() ? field_B : nullptr, checked.dt_s,
                    {checked.acc_dt_s, checked.mag_dt_s}, fusion_.filter, diag_.fusion, &turn_B);
  if (catching_up) fusion_.filter.integral_m_B = integral_m_before;  // an initial offset is no gyro bias

  if (fusion_.heading_reset_pending && field_usable &&
      alignHeadingToField(h_B, params_.fusion.declination_rad, fusion_.filter.q_WB)) {
    fusion_.heading_reset_pending = false;
    fusion_.filter.integral_m_B.setZero();
    diag_.heading_reset = true;
  }
}

std::span<const std::string_view> PaperEstimator::diagnosticNames() const { return kNames; }

void PaperEstimator::diagnostics(std::span<double> out) const {
  const Eigen::Vector3d& b = bias_tracker_.bias();
  const Eigen::Vector3d V = mag_ekf_.hardIron();
  const Eigen::Matrix3d W = mag_ekf_.softIron();
  std::size_t i = 0;
  for (int r = 0; r < 3; ++r) out[i++] = b[r];
  for (int r = 0; r < 3; ++r) out[i++] = V[r];
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out[i++] = W(r, c);
  }
  out[i++] = diag_.field_norm_uT;
  out[i++] = diag_.fusion.xi_a;
  out[i++] = diag_.fusion.xi_m;
  out[i++] = flag(gate_.calibrated());
  out[i++] = flag(bias_tracker_.still());
  out[i++] = gate_.windowRms_uT();
  out[i++] = gate_.threshold_uT(mag_noise_.sigma_uT(), diag_.field_norm_uT);
  out[i++] = mag_ekf_.observability();
  out[i++] = diag_.hard_iron_sigma_uT;
  out[i++] = mag_noise_.sigma_uT();
  out[i++] = flag(diag_.ekf_update_rejected);
  out[i++] = flag(diag_.heading_reset);
  out[i++] = flag(diag_.fusion.acc_rejected);
  out[i++] = flag(diag_.mag_rejected || diag_.fusion.mag_rejected);
  out[i++] = flag(diag_.mag_disturbed);
  writeSampleFlags(diag_.samples, true, out.subspan(i));
}

PaperEstimatorState PaperEstimator::state() const {
  return {bias_tracker_.state(), mag_ekf_.state(), mag_noise_.state(), gate_.state(), fusion_, samples_};
}

void PaperEstimator::setState(const PaperEstimatorState& state) {
  bias_tracker_.setState(state.bias_tracker);
  mag_ekf_.setState(state.mag_ekf);
  mag_noise_.setState(state.mag_noise);
  gate_.setState(state.gate);
  fusion_ = state.fusion;
  samples_ = state.samples;
}

}  // namespace imubench

#include "imubench/estimator/calibration_gate.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace imubench {

CalibrationGate::CalibrationGate(const CalibrationGateParams& params)
    : params_(params),
      spread_per_field_(std::sin(params.direction_allowance_deg * std::numbers::pi / 180.0) / std::sqrt(2.0)) {
  reset();
}

void CalibrationGate::reset() { state_ = State{}; }

double CalibrationGate::threshold_uT(double noise_sigma_uT, double field_norm_uT) const {
  const double paper_uT = params_.rms_threshold_sigmas * noise_sigma_uT;
  if (spread_per_field_ == 0.0) return paper_uT;
  const double spread_uT = spread_per_field_ * field_norm_uT;
  return std::max(paper_uT, std::sqrt(noise_sigma_uT * noise_sigma_uT + spread_uT * spread_uT));  // uT: no overflow
}

void CalibrationGate::closeWindow(const GateEvidence& evidence, double field_norm_uT) {
  State& s = state_;
  // the latest blocks that lie at least half inside window_s
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  double duration_s = 0.0;
  int count = 0;
  s.blocks.visitLatest([&](const Blocks::Block& b) {
    if (duration_s + 0.5 * b.duration_s > params_.window_s) {
      s.full = true;
      return false;
    }
    sum += b.sum;
    duration_s += b.duration_s;
    count += b.count;
    return true;
  });
  if (!s.full) {
    s.steady = false;
    return;
  }
  const double mean = sum[0] / count;
  s.rms_uT = std::sqrt(std::max(0.0, sum[1] / count - mean * mean));
  s.steady = s.rms_uT < threshold_uT(evidence.noise_sigma_uT, s.shift_uT + mean) &&
             evidence.observability_rad >= params_.min_observability_rad &&
             (params_.max_hard_iron_sigma == 0.0 ||
              evidence.hard_iron_sigma_uT <= params_.max_hard_iron_sigma * field_norm_uT);
}

bool CalibrationGate::update(double field_norm_uT, double dt_s, const GateEvidence& evidence) {
  State& s = state_;
  if (!s.has_shift) {
    s.shift_uT = field_norm_uT;
    s.has_shift = true;
  }
  const double x = field_norm_uT - s.shift_uT;
  if (s.blocks.add(Eigen::Vector2d(x, x * x), dt_s, params_.window_s / kGateWindowBlocks)) {
    closeWindow(evidence, field_norm_uT);
  }
  s.stable_timer_s = s.steady ? s.stable_timer_s + dt_s : 0.0;
  if (s.steady && s.stable_timer_s >= params_.stable_time_s) s.calibrated = true;
  return s.calibrated;
}

}  // namespace imubench

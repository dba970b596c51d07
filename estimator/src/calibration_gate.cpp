#include "imubench/estimator/calibration_gate.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace imubench {

CalibrationGate::CalibrationGate(const CalibrationGateParams& params) : params_(params) {
  assert(params_.window_samples >= 2);
  state_.window_uT.assign(static_cast<std::size_t>(params_.window_samples), 0.0);
  reset();
}

void CalibrationGate::reset() {
  std::fill(state_.window_uT.begin(), state_.window_uT.end(), 0.0);
  state_.next = 0;
  state_.count = 0;
  state_.rms_uT = 0.0;
  state_.stable_timer_s = 0.0;
  state_.calibrated = false;
}

void CalibrationGate::setState(const State& state) {
  assert(state.window_uT.size() == state_.window_uT.size());
  state_.window_uT.assign(state.window_uT.begin(), state.window_uT.end());  // same size: no reallocation
  state_.next = state.next;
  state_.count = state.count;
  state_.rms_uT = state.rms_uT;
  state_.stable_timer_s = state.stable_timer_s;
  state_.calibrated = state.calibrated;
}

bool CalibrationGate::update(double field_norm_uT, double dt_s, double observability) {
  State& s = state_;
  const int n = params_.window_samples;
  s.window_uT[static_cast<std::size_t>(s.next)] = field_norm_uT;
  s.next = (s.next + 1) % n;
  s.count = std::min(s.count + 1, n);
  if (s.count < n) return s.calibrated;

  // two passes over the window: exact, no running sums to drift over a long run
  double mean = 0.0;
  for (double x : s.window_uT) mean += x;
  mean /= n;
  double sum_sq = 0.0;
  for (double x : s.window_uT) sum_sq += (x - mean) * (x - mean);
  s.rms_uT = std::sqrt(sum_sq / n);

  const bool steady = s.rms_uT < params_.rms_threshold_uT && observability >= params_.min_observability;
  s.stable_timer_s = steady ? s.stable_timer_s + dt_s : 0.0;
  if (steady && s.stable_timer_s >= params_.stable_time_s) s.calibrated = true;
  return s.calibrated;
}

}  // namespace imubench

#include "imubench/app/run_columns.hpp"

#include <utility>

namespace imubench::app {

RunColumns::RunColumns(const ColumnNeeds& needs_in, double t_first_s, double t_last_s, std::size_t expected_samples)
    : needs(needs_in), euler_(t_first_s, t_last_s), expected_samples_(expected_samples) {
  t_s.reserve(expected_samples);
  phase.reserve(expected_samples);
  if (needs.disturbance) disturbance.reserve(expected_samples);
  if (needs.mag) {
    h_B_uT.reserve(expected_samples);
    m_B_uT.reserve(expected_samples);
  }
  if (needs.gyro_bias) sensor.gyro_bias_B.reserve(expected_samples);
}

void RunColumns::append(const TruthStream& truth, const ImuStream& imu, const sim::SensorTruth& series) {
  for (std::size_t k = 0; k < truth.size(); ++k) {
    const TruthSample& s = truth[k];
    t_s.push_back(s.t_s);
    phase.push_back(s.phase);
    if (needs.disturbance) disturbance.push_back(s.disturbance);
    if (needs.mag) {
      h_B_uT.push_back(s.h_B);
      m_B_uT.push_back(imu[k].mag_B);
      appendHardIron(series.hard_iron_V_series_uT[k]);
    }
    if (needs.gyro_bias) sensor.gyro_bias_B.push_back(series.gyro_bias_B[k]);
    if (needs.euler) euler_.add(s.t_s, s.q_WB);
  }
}

void RunColumns::appendHardIron(const Eigen::Vector3d& V_uT) {
  std::vector<Eigen::Vector3d>& series = sensor.hard_iron_V_series_uT;
  if (series.empty() && V_uT == sensor.hard_iron_V_uT) return;
  if (series.empty()) {
    // the first change: the samples before it had the constant V (t_s already holds this sample)
    series.reserve(expected_samples_);
    series.assign(t_s.size() - 1, sensor.hard_iron_V_uT);
  }
  series.push_back(V_uT);
}

void RunColumns::setConstants(sim::SensorTruth constants) {
  constants.hard_iron_V_series_uT = std::move(sensor.hard_iron_V_series_uT);
  constants.gyro_bias_B = std::move(sensor.gyro_bias_B);
  sensor = std::move(constants);
}

void RunColumns::finish() {
  if (needs.euler) truth_euler_deg = euler_.result();
}

RunColumns runColumns(const TruthStream& truth, const ImuStream& imu, const sim::SensorTruth& sensor_truth,
                      const ColumnNeeds& needs) {
  RunColumns c(needs, truth.empty() ? 0.0 : truth.front().t_s, truth.empty() ? 0.0 : truth.back().t_s, truth.size());
  sim::SensorTruth constants = sensor_truth;
  constants.hard_iron_V_series_uT.clear();
  constants.gyro_bias_B.clear();
  c.setConstants(constants);
  c.append(truth, imu, sensor_truth);
  c.finish();
  return c;
}

void scoreEstimates(EstimatorResult& r, const TruthStream& truth, const RunColumns& columns,
                    const eval::EvalParams& params) {
  if (truth.empty()) return;
  EstimateScorer scorer(columns, truth.front().t_s, truth.back().t_s, params, truth.size());
  const std::size_t n = std::min(truth.size(), r.q_WB.size());
  for (std::size_t k = 0; k < n; ++k) scorer.add(truth[k].t_s, truth[k].phase, truth[k].q_WB, r.q_WB[k]);
  scorer.finishInto(r);
}

EstimateScorer::EstimateScorer(const RunColumns& columns, double t_first_s, double t_last_s,
                               const eval::EvalParams& params, std::size_t expected_samples)
    : attitude_(t_first_s, params.warmup_s, expected_samples),
      disturbance_(columns.needs.disturbance),
      euler_wanted_(columns.needs.euler),
      first_invalid_t_s_(std::numeric_limits<double>::quiet_NaN()),
      euler_(t_first_s, t_last_s) {
  if (disturbance_) heading_rad_.reserve(expected_samples);
}

void EstimateScorer::add(double t_s, Phase phase, const Eigen::Quaterniond& q_true_WB,
                         const Eigen::Quaterniond& q_est_WB) {
  const eval::AttitudeError e = attitude_.add(t_s, phase, q_true_WB, q_est_WB);
  if (disturbance_) heading_rad_.push_back(e.heading_rad);
  if (!eval::isValidEstimate(q_est_WB) && invalid_.samples++ == 0) {
    invalid_.first = samples_;
    first_invalid_t_s_ = t_s;
  }
  if (euler_wanted_) euler_.add(t_s, q_est_WB);
  ++samples_;
}

void EstimateScorer::finishInto(EstimatorResult& r) {
  eval::RunAttitudeScore attitude = attitude_.result();
  r.attitude = attitude.all;
  r.free_accel = attitude.free_accel;
  r.heading_error_signed_rad = std::move(attitude.heading_signed_rad);
  r.heading_error_rad = std::move(heading_rad_);
  r.invalid = invalid_;
  r.first_invalid_t_s = first_invalid_t_s_;
  if (euler_wanted_) r.euler_deg = euler_.result();
}

}  // namespace imubench::app

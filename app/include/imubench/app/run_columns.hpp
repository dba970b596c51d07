#pragma once
// What a run keeps of its truth and sensor stream for the scores and figures that read whole
// series (stop deviations, calibration scores, figures): columns of the kept samples, each held
// only when something reads it, and the per-sample scores of each estimator taken as it steps.
// A run streamed in chunks holds these and nothing else per sample (README, "Cost").

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <vector>

#include "imubench/app/run.hpp"
#include "imubench/core/streams.hpp"
#include "imubench/eval/phase_split.hpp"
#include "imubench/eval/plot.hpp"
#include "imubench/eval/series_reducer.hpp"
#include "imubench/sim/sensor_model.hpp"

namespace imubench::app {

/// Which optional columns a run reads.
struct ColumnNeeds {
  bool disturbance = false;  ///< the truth's disturbance labels: the scenario has disturbances
  bool mag = false;          ///< h_B, m_B and the true V per sample: a calibration is scored or drawn
  bool gyro_bias = false;    ///< the true gyro bias per sample: a figure draws it
  bool euler = false;        ///< the truth's Euler angles, reduced for the figures: plots
};

/// The truth and stream columns of a run's kept samples.
struct RunColumns {
  ColumnNeeds needs;
  std::vector<double> t_s;
  std::vector<Phase> phase;
  std::vector<std::uint8_t> disturbance;    ///< with needs.disturbance
  std::vector<Eigen::Vector3d> h_B_uT;      ///< true field, with needs.mag
  std::vector<Eigen::Vector3d> m_B_uT;      ///< magnetometer readings, with needs.mag
  /// The sensor's constants; with needs.mag its hard_iron_V_series_uT once V has changed (empty
  /// while every V so far is hard_iron_V_uT: 24 bytes a sample a run need not hold), gyro_bias_B
  /// with needs.gyro_bias (the other series empty).
  sim::SensorTruth sensor;
  std::array<eval::Series, 3> truth_euler_deg;  ///< with needs.euler, after finish()

  /// Columns for a run over [t_first_s, t_last_s] (the Euler figure's time span) of about
  /// expected_samples (reserved at once: a doubling vector would hold twice a day's column).
  RunColumns(const ColumnNeeds& needs, double t_first_s, double t_last_s, std::size_t expected_samples);
  /// The sensor's constants (sim::SensorModel::constants(); their series are ignored), keeping the
  /// series reserved and appended here.
  void setConstants(sim::SensorTruth constants);
  /// The next kept samples, their truth and sensor-truth series aligned with imu.
  void append(const TruthStream& truth, const ImuStream& imu, const sim::SensorTruth& series);
  /// Completes the reduced series; call once, after the last append().
  void finish();

 private:
  void appendHardIron(const Eigen::Vector3d& V_uT);

  eval::EulerReducer euler_;
  std::size_t expected_samples_;
};

/// The columns of a stream held whole (a batch's runs, tests): the truth of the kept samples, their
/// readings (may be empty without needs.mag) and the sensor truth (its series aligned, or empty
/// without needs.mag and needs.gyro_bias).
RunColumns runColumns(const TruthStream& truth, const ImuStream& imu, const sim::SensorTruth& sensor_truth,
                      const ColumnNeeds& needs);

/// The scores of one estimator that read its estimate at every sample, taken as it steps: the
/// attitude error, its signed heading (stops), its unsigned heading (disturbances), the invalid
/// estimates and the reduced Euler angles (figures).
class EstimateScorer {
 public:
  EstimateScorer(const RunColumns& columns, double t_first_s, double t_last_s, const eval::EvalParams& params,
                 std::size_t expected_samples);
  /// The estimate at t_s against the truth q_true_WB there (labelled phase).
  void add(double t_s, Phase phase, const Eigen::Quaterniond& q_true_WB, const Eigen::Quaterniond& q_est_WB);
  /// Writes the scores into r; call once, at the end.
  void finishInto(EstimatorResult& r);

 private:
  eval::RunAttitudeScorer attitude_;
  bool disturbance_, euler_wanted_;
  std::vector<double> heading_rad_;
  eval::InvalidEstimates invalid_;
  double first_invalid_t_s_;
  std::size_t samples_ = 0;
  eval::EulerReducer euler_;
};

/// Feeds a result held whole (its q_WB) to an EstimateScorer against the truth.
void scoreEstimates(EstimatorResult& r, const TruthStream& truth, const RunColumns& columns,
                    const eval::EvalParams& params);

/// The scores that read whole series, after the EstimateScorer: stops, the gate's opening time and
/// (estimators exposing V^, W^) the calibration, against columns with needs.mag.
void scoreEstimator(EstimatorResult& r, const RunColumns& columns, const eval::EvalParams& params,
                    const eval::CalibrationWindowParams& window);
/// scoreDisturbances() on columns with needs.disturbance and a result with heading_error_rad.
void scoreDisturbances(EstimatorResult& r, const RunColumns& columns,
                       const std::vector<sim::MagDisturbance>& disturbances, const eval::EvalParams& params);
/// fitEllipsoidBaseline() on columns with needs.mag (or a window that holds no sample).
EllipsoidBaseline fitEllipsoidBaseline(const RunColumns& columns, const eval::EvalParams& params,
                                       const eval::CalibrationWindowParams& window);

}  // namespace imubench::app

#pragma once
// The run pipeline, in stages:
//   truth source     simulateHandling(): MuJoCo truth of the handling; truthOnHandling(): the
//                    scenario's labelled disturbances on it
//   device/sensor    measureSensor(): the sensor model, its truth, the kept samples
//   estimators       estimateAndScore(): the ellipsoid fit, every estimator, scored against truth;
//                    each streams its est_<name>.csv as it steps and keeps only what is scored
//   writers          writeRunFiles(): imu.csv, truth.csv, metrics.json, summary.md, resolved.yaml, PNGs
// Batches (sweeps, Monte Carlo) call the stages themselves, each holding its results whole, so
// that a handling simulated once serves many devices and noises. runScenario() runs the same
// stages chunk by chunk instead (sim::Simulation, sim::SensorModel, the estimators stepping with
// the stream and scored as they go, run_columns.hpp), so that its memory holds a chunk and a few
// compact columns, not the run: the same files, byte for byte (tests/regression/streamed_run_test).
//
// Determinism: the files depend only on the scenario and the seed. Estimators run in parallel
// threads but share no mutable state, each writes its own result slot, and the files are
// written in a fixed order of content; wall times go to timing.json and stdout only.

#include <Eigen/Geometry>
#include <array>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iosfwd>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "imubench/app/scenario.hpp"
#include "imubench/core/streams.hpp"
#include "imubench/eval/attitude_error.hpp"
#include "imubench/eval/calibration_metrics.hpp"
#include "imubench/eval/calibration_window.hpp"
#include "imubench/eval/disturbance_metrics.hpp"
#include "imubench/eval/phase_split.hpp"
#include "imubench/eval/plot.hpp"
#include "imubench/eval/stop_deviation.hpp"
#include "imubench/magfit/ellipsoid_fit.hpp"
#include "imubench/sim/sensor_model.hpp"
#include "imubench/sim/simulate.hpp"

namespace imubench::app {

struct RunOptions {
  std::filesystem::path out_dir;  ///< the run folder to create
  bool force = false;             ///< replace out_dir if it exists (only once the new run completed)
  unsigned threads = 0;           ///< worker threads for estimators and files; 0 = hardware threads
  bool plots = true;              ///< draw the PNG report
  /// A terminal (stderr): once the run has taken kQuietProgress, a live line shows the stage under
  /// way, its count and ETA; erased when the stage ends. nullptr (a pipe, a log): none.
  std::ostream* live_progress = nullptr;
  bool allow_large = false;       ///< run what the preflight check finds large (preflight.hpp)
  /// Samples the stages carry at a time (the files do not depend on it; the memory of the chunks does).
  std::size_t chunk_samples = 8192;
};

/// How long a run stays without a live progress line: shorter runs print only their summary.
inline constexpr std::chrono::seconds kQuietProgress{2};

class Progress;

/// An estimator's calibration taken as it stepped (CalibrationTracker): what the scores read of
/// its V^ and W^ channels, which a streamed run then does not hold (96 bytes a sample).
struct TrackedCalibration {
  std::vector<double> direction_error_deg;  ///< eval::fieldDirectionErrorDeg() at each sample (deg)
  eval::MagCalibration final_estimate;      ///< V^ and W^ after the last sample
};

/// One estimator's output over the run and its scores.
struct EstimatorResult {
  EstimatorSpec spec;
  std::vector<Eigen::Quaterniond> q_WB;        ///< estimate after each sample (empty in a streamed run: scored as it stepped)
  /// The channels held in memory: every one of the estimator's diagnosticNames() (runEstimator),
  /// or in a run only those its scores and figures read (runEstimators; its est_*.csv has them all)
  std::vector<std::string> diagnostic_names;
  std::vector<double> diagnostics;             ///< row-major: sample k, channel j at k * names + j
  std::vector<double> heading_error_signed_rad;  ///< yaw of the error quaternion per sample
  /// Unsigned heading error per sample (AttitudeError::heading_rad), in runs with disturbances only.
  std::vector<double> heading_error_rad;
  /// ZYX Euler angles of the estimate (deg), reduced for the figure (eval::EulerReducer): runs with plots.
  std::array<eval::Series, 3> euler_deg;
  /// NaN, zero or non-unit quaternions among q_WB (eval::isValidEstimate()); with any, every
  /// attitude figure is NaN (null in metrics.json) and the result is flagged
  eval::InvalidEstimates invalid;
  double first_invalid_t_s = std::numeric_limits<double>::quiet_NaN();  ///< time of the first one (s)
  eval::AttitudeMetrics attitude;              ///< RMSE over t >= warmup_s
  eval::StopDeviation stops;                   ///< heading deviation at stops
  /// Calibration against the effective truth (W R_mis, V), for estimators that expose V^ and W^
  /// (hard_iron_*_uT and soft_iron_rc channels): the per-sample estimates, final figures at the end.
  std::optional<eval::CalibrationScore> calibration;
  /// In a streamed run, for an estimator that exposes V^ and W^: the calibration as it stepped
  /// (its V^ and W^ channels are then not among diagnostic_names).
  std::optional<TrackedCalibration> tracked_calibration;
  double mag_calibrated_time_s = std::numeric_limits<double>::quiet_NaN();  ///< first time the calibration gate was open
  /// Attitude error inside and outside the free-acceleration phases (t >= warmup_s); reported only
  /// when free_accel.inside.samples_scored > 0.
  eval::FreeAccelerationSplit free_accel;
  /// Heading error and xi_m per labelled magnetic disturbance window (scenarios with disturbances).
  std::optional<eval::DisturbanceScore> disturbances;

  /// One diagnostic channel over the run (empty if the result does not hold it: diagnostic_names).
  std::vector<double> channel(const std::string& name) const;
  /// "1100 invalid estimates (NaN, zero or non-unit quaternions) from t = 0.01 s", "" if none.
  std::string invalidText() const;
};

/// "1100 invalid estimates (NaN, zero or non-unit quaternions) from t = 0.01 s", "" if none: the
/// words of metrics.json's flag in summary.md and on the terminal (run, replay, benchmark).
std::string invalidEstimatesText(const eval::InvalidEstimates& invalid, double first_invalid_t_s);

/// For an estimator with a calibration gate (mag_calibrated channel) that fused the field on under
/// half of the run (fraction of samples with the flag set): a summary.md warning saying so and
/// when the gate opened (NaN: never); empty otherwise. Its heading was not magnetically
/// referenced for most of the run, whatever its RMSE says.
std::string sixAxisWarning(const std::string& name, double calibrated_fraction, double open_time_s);

/// Feeds the stream to a fresh estimator of spec: dt = t[k] - t[k-1], the first nominal_dt_s.
/// progress, if given, advances by one per sample (in chunks).
EstimatorResult runEstimator(const EstimatorSpec& spec, const ImuStream& imu, double nominal_dt_s,
                             Progress* progress = nullptr);

/// The same with the step into sample k given as dt_s[k] (dt_s.size() == imu.size()): a recorded
/// log's real steps (RecordedLog::dt_s).
EstimatorResult runEstimator(const EstimatorSpec& spec, const ImuStream& imu, std::span<const double> dt_s,
                             Progress* progress = nullptr);

/// est_<name>.csv (estimate_csv.hpp) of a result that holds every channel (runEstimator()).
void writeEstimateCsv(const std::filesystem::path& path, const ImuStream& imu, const EstimatorResult& result);

/// The channels of V^ (hard_iron_{x,y,z}_uT) then W^ row-major (soft_iron_<row><col>).
const std::vector<std::string>& calibrationChannels();
/// True if an estimator with these diagnostic channels exposes V^ and W^: its calibration is scored.
bool exposesCalibration(const std::vector<std::string>& diagnostic_names);

/// The calibration the magnetometer readings follow, m = W R_mis h_B + V: the reference that
/// estimates of W are scored against (an estimator cannot tell misalignment from soft iron).
eval::MagCalibration effectiveMagCalibration(const sim::SensorTruth& sensor_truth);
/// The same per sample, with the hard iron V in effect at each (a hard-iron step changes it); a
/// single calibration when the sensor truth has no V series.
std::vector<eval::MagCalibration> effectiveMagCalibrations(const sim::SensorTruth& sensor_truth);

/// Scores an estimator's output against the truth (attitude, stops, calibration). The paper's
/// convergence count starts at the first sample of the calibration window.
void scoreEstimator(EstimatorResult& result, const TruthStream& truth, const ImuStream& imu,
                    const sim::SensorTruth& sensor_truth, const eval::EvalParams& params,
                    const eval::CalibrationWindowParams& window = {});

/// Scores the heading error and xi_m against the truth's disturbance labels (no-op without
/// disturbances); xi_m counts only where the estimator fuses the field (its mag_calibrated flag).
void scoreDisturbances(EstimatorResult& result, const TruthStream& truth,
                       const std::vector<sim::MagDisturbance>& disturbances, const eval::EvalParams& params);

/// The batch ellipsoid fit (the baseline the paper argues against) on the calibration window (by
/// default truth phase == handheld), scored like an estimator's final calibration with W^ = A^-1, V^ = b.
struct EllipsoidBaseline {
  std::size_t points = 0;       ///< magnetometer readings in the window
  EllipsoidFitResult fit;       ///< refused fits keep their reason in fit.refusal
  std::optional<eval::CalibrationScore> calibration;  ///< over the whole run, when fit.ok
};

/// Fits and scores the baseline; the direction error RMS and sphericity use params' scoring mask.
EllipsoidBaseline fitEllipsoidBaseline(const TruthStream& truth, const ImuStream& imu,
                                       const sim::SensorTruth& sensor_truth, const eval::EvalParams& params,
                                       const eval::CalibrationWindowParams& window = {});

/// An estimator of the scenario that did not run, and why.
struct DisabledEstimator {
  EstimatorSpec spec;
  std::string reason;  ///< e.g. "needs the ellipsoid fit of the calibration window, which refused: ..."
};

/// The estimators of a run, split into those that run and those that cannot.
struct EstimatorPlan {
  std::vector<EstimatorSpec> run;          ///< in scenario order
  std::vector<DisabledEstimator> disabled;  ///< in scenario order
};

/// The specs with the fit's A and b as the fixed calibration of every type that has one
/// (mahony9_ellipsoid, madgwick9_ellipsoid: EstimatorSpec::fixedCalibration()). [decision] If the
/// fit refused, those are disabled (the reason names the refusal) and the others run: they have no
/// calibration to use, and running them raw would report raw figures under their names.
EstimatorPlan withFixedCalibration(std::vector<EstimatorSpec> specs, const EllipsoidFitResult& fit);

/// Stage 1, the truth source: the handling simulated in MuJoCo (motion, simulation, gravity, the
/// handling seed), in the scenario's Earth field, without disturbances.
struct Handling {
  TruthStream truth;
  sim::SimStats stats;
  Eigen::Vector3d m_W_uT = Eigen::Vector3d::Zero();  ///< the Earth field h_B was simulated in
};

/// Simulates the handling; std::runtime_error if it yields fewer than 2 samples.
Handling simulateHandling(const Scenario& scenario, const sim::SampleProgress& progress = {});

/// The truth the scenario's sensor sees on a handling: in the scenario's Earth field (the field
/// does not move the body: where it differs from the handling's, h_B = R_WB^T m_W from the
/// handling's attitude instead of MuJoCo's magnetometer), with its labelled magnetic disturbances
/// applied (they change the field, so they are part of the truth).
TruthStream truthOnHandling(const Handling& handling, const Scenario& scenario);
/// The same on a handling that is not needed again: its truth is moved, not copied.
TruthStream truthOnHandling(Handling&& handling, const Scenario& scenario);

/// Stage 2, the device: the sensor model's stream and its truth.
struct Measurement {
  ImuStream imu;
  sim::SensorTruth sensor_truth;
  TruthStream truth;                   ///< truth of the kept samples, aligned with imu
  std::size_t samples_simulated = 0;   ///< truth samples before dropping
  std::size_t samplesDropped() const { return samples_simulated - imu.size(); }
};

/// Runs the sensor model (scenario.sensor, the sensor seed) on the truth.
Measurement measureSensor(const Scenario& scenario, TruthStream truth);

/// Stage 3, the estimators: the ellipsoid-fit baseline (first: the *_ellipsoid estimators read
/// the magnetometer through it), then every estimator, each scored against the truth.
struct Estimates {
  EllipsoidBaseline ellipsoid;
  std::vector<EstimatorResult> estimators;  ///< those that ran, in scenario order
  std::vector<DisabledEstimator> disabled;  ///< those that could not (withFixedCalibration)
};

/// Where the estimators of a run write est_<name>.csv as they step, and whether its figures will be
/// drawn: together they decide which diagnostic channels a result keeps in memory.
struct EstimateOutput {
  std::filesystem::path csv_dir;  ///< an existing folder; empty: no est_*.csv
  bool plots = false;             ///< keep the channels the figures read (figureChannels()) too
};

/// True if a run keeps a diagnostic channel of its estimators in memory: its scores read it (the
/// calibration channels, field_norm_uT, xi_m, mag_calibrated), or plots and a figure does.
bool keptInMemory(const std::string& channel, bool plots);
/// The same for a streamed run, whose estimators' calibrations are scored as they step
/// (CalibrationTracker): keptInMemory() but the calibration channels.
bool keptWhenStreamed(const std::string& channel, bool plots);

/// True if a run holds the magnetometer readings and the true field whole (run_columns.hpp,
/// ColumnNeeds::mag): an estimator exposes V^ and W^, or the calibration window can hold a sample
/// (a window of phases the script never visits cannot, and the fit then refuses).
bool readsMagnetometer(const Scenario& scenario);
/// True if a run keeps its whole stream for the *_ellipsoid estimators, which step after it through
/// the fit of the calibration window (only when that window can hold a sample).
bool streamsWithFit(const Scenario& scenario);

/// Every estimator of the scenario that can run on the measurement, scored; the *_ellipsoid ones
/// read the magnetometer through fit and are left out if it refused (withFixedCalibration). Up to
/// `threads` threads; the results do not depend on it. progress, if given, counts estimators times
/// samples. Each estimator streams its est_<name>.csv into output.csv_dir, every channel, and keeps
/// only the channels its scores (and, with output.plots, the figures) read.
std::vector<EstimatorResult> runEstimators(const Scenario& scenario, const Measurement& measurement,
                                           const EllipsoidFitResult& fit, unsigned threads,
                                           Progress* progress = nullptr, const EstimateOutput& output = {});

/// fitEllipsoidBaseline() then runEstimators().
Estimates estimateAndScore(const Scenario& scenario, const Measurement& measurement, unsigned threads,
                           const EstimateOutput& output = {});

/// Stage 4, the writers: every file of a run folder except timing.json and the est_*.csv that
/// runEstimators() streamed, into dir (which exists),
/// on up to `threads` threads. Returns the PNG file names (none unless plots). progress, if given,
/// counts the files (its total set to their number).
std::vector<std::string> writeRunFiles(const std::filesystem::path& dir, const Scenario& scenario,
                                       const Measurement& measurement, const Estimates& estimates, bool plots,
                                       unsigned threads, Progress* progress = nullptr);

struct RunResult {
  std::filesystem::path folder;                ///< the committed run folder
  std::filesystem::path summary;               ///< its summary.md
  std::vector<std::filesystem::path> plots;    ///< its PNGs
  std::vector<EstimatorResult> estimators;     ///< those that ran, in scenario order
  std::vector<DisabledEstimator> disabled;     ///< those that could not run (a refused fit)
  EllipsoidBaseline ellipsoid;                 ///< the ellipsoid-fit baseline
};

/// Runs a parsed scenario (seed already chosen) into options.out_dir and prints progress lines.
/// Throws InputError if the preflight check (preflight.hpp) refuses the scenario or the folder
/// cannot be used (before simulating), std::runtime_error if the run fails (then nothing is left
/// behind).
RunResult runScenario(const Scenario& scenario, const RunOptions& options, std::ostream& progress);

/// "0.1.0 (git abc1234)": the version written into metrics.json.
const char* softwareVersion();

}  // namespace imubench::app

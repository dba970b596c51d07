#include "imubench/app/run.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <chrono>
#include <cstdio>
#include <functional>
#include <memory>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <utility>

#include "imubench/app/calibration_figures.hpp"
#include "imubench/app/calibration_tracker.hpp"
#include "imubench/app/csv.hpp"
#include "imubench/app/estimate_csv.hpp"
#include "imubench/app/estimator_stepper.hpp"
#include "imubench/app/figure_jobs.hpp"
#include "imubench/app/json.hpp"
#include "imubench/app/parallel.hpp"
#include "imubench/app/progress.hpp"
#include "imubench/app/preflight.hpp"
#include "imubench/app/run_columns.hpp"
#include "imubench/app/run_figures.hpp"
#include "imubench/app/run_folder.hpp"
#include "imubench/app/sample_digits.hpp"
#include "imubench/app/summary.hpp"
#include "imubench/core/format.hpp"
#include "imubench/estimator/quaternion.hpp"
#include "imubench/sim/sensor_stream.hpp"
#include "imubench/sim/simulation.hpp"

namespace fs = std::filesystem;

namespace imubench::app {
namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

std::string fixed(double x, int decimals) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, x);
  return buf;
}

const std::vector<std::string>& imuColumns() {
  static const std::vector<std::string> c = {"t",     "gyr_x", "gyr_y", "gyr_z", "acc_x",
                                             "acc_y", "acc_z", "mag_x", "mag_y", "mag_z"};
  return c;
}

const std::vector<std::string>& truthColumns() {
  static const std::vector<std::string> c = {"t",   "q_w", "q_x", "q_y", "q_z", "omega_x", "omega_y", "omega_z",
                                             "f_x", "f_y", "f_z", "h_x", "h_y", "h_z",     "p_x",     "p_y",
                                             "p_z", "phase", "disturbance", "temperature_degC", "saturated"};
  return c;
}

/// imu.csv's rows of the samples.
void imuRows(CsvWriter& csv, const ImuStream& imu) {
  for (const auto& s : imu) {
    csv << s.t_s << s.gyr_B.x() << s.gyr_B.y() << s.gyr_B.z() << s.acc_B.x() << s.acc_B.y() << s.acc_B.z()
        << s.mag_B.x() << s.mag_B.y() << s.mag_B.z();
    csv.endRow();
  }
}

/// truth.csv's rows of the kept samples, their sensor-truth series aligned.
void truthRows(CsvWriter& csv, const TruthStream& truth, const sim::SensorTruth& series) {
  for (std::size_t k = 0; k < truth.size(); ++k) {
    const TruthSample& s = truth[k];
    csv << s.t_s << s.q_WB.w() << s.q_WB.x() << s.q_WB.y() << s.q_WB.z() << s.omega_B.x() << s.omega_B.y()
        << s.omega_B.z() << s.f_B.x() << s.f_B.y() << s.f_B.z() << s.h_B.x() << s.h_B.y() << s.h_B.z()
        << s.p_W.x() << s.p_W.y() << s.p_W.z() << phaseName(s.phase)
        << static_cast<double>(s.disturbance)  // bitmask: bit i = disturbances[i] active
        << series.temperature_degC[k]
        << static_cast<double>(series.saturated[k]);  // bitmask: 1 gyro, 2 accel, 4 mag
    csv.endRow();
  }
}

CsvWriter truthCsv(const fs::path& path) { return CsvWriter(path, truthColumns(), sampleDigits(truthColumns().size())); }

struct Stage {
  std::string name;
  double wall_s;
};

/// Samples an estimator runs between two progress counts (a lock each).
constexpr std::size_t kProgressChunk = 4096;

/// The live line of one stage of a run, or none (not a terminal).
std::unique_ptr<Progress> stageProgress(const RunOptions& options, Clock::time_point run_start, std::string label,
                                        std::size_t total) {
  if (options.live_progress == nullptr) return nullptr;
  auto progress = std::make_unique<Progress>(*options.live_progress, std::move(label), total, true);
  progress->transient(run_start + kQuietProgress);
  return progress;
}

/// The channels the scores read: scoreEstimator(), scoreDisturbances() and summary.md's six-axis
/// warning.
const std::vector<std::string>& scoredChannels() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n = calibrationChannels();
    n.insert(n.end(), {"field_norm_uT", "xi_m", "mag_calibrated"});
    return n;
  }();
  return names;
}

/// Steps a fresh estimator of spec over imu, the step into sample k being dt_s(k). Keeps the
/// estimates and the channels keep(name) accepts, and writes every sample's full row to csv_path
/// as it goes (if not empty): the channels left out are never held for the whole run.
template <class StepDt, class Keep>
EstimatorResult stepEstimator(const EstimatorSpec& spec, const ImuStream& imu, StepDt dt_s, Keep keep,
                              const fs::path& csv_path, Progress* progress) {
  EstimatorStepper stepper(spec, keep, csv_path, imu.size());
  std::vector<Eigen::Quaterniond> q_WB(imu.size());
  for (std::size_t k = 0; k < imu.size(); ++k) {
    q_WB[k] = stepper.step(imu[k], dt_s(k));
    if (progress != nullptr && (k + 1) % kProgressChunk == 0) progress->advance(kProgressChunk);
  }
  if (progress != nullptr) progress->advance(imu.size() % kProgressChunk);
  EstimatorResult r = stepper.finish();
  r.q_WB = std::move(q_WB);
  return r;
}

/// dt = t[k] - t[k-1], the first nominal_dt_s.
auto stampSteps(const ImuStream& imu, double nominal_dt_s) {
  return [&imu, nominal_dt_s](std::size_t k) { return k == 0 ? nominal_dt_s : imu[k].t_s - imu[k - 1].t_s; };
}

bool every(const std::string&) { return true; }

}  // namespace

const char* softwareVersion() { return IMUBENCH_VERSION_STRING; }

void writeEstimateCsv(const fs::path& path, const ImuStream& imu, const EstimatorResult& r) {
  EstimateCsv csv(path, r.diagnostic_names);
  const std::size_t m = r.diagnostic_names.size();
  for (std::size_t k = 0; k < r.q_WB.size(); ++k) {
    csv.row(imu[k].t_s, r.q_WB[k], std::span<const double>(r.diagnostics.data() + k * m, m));
  }
  csv.close();
}

std::string invalidEstimatesText(const eval::InvalidEstimates& invalid, double first_invalid_t_s) {
  if (invalid.samples == 0) return "";
  return std::to_string(invalid.samples) + " invalid estimates (NaN, zero or non-unit quaternions) from t = " +
         formatExact(first_invalid_t_s) + " s";
}

std::string EstimatorResult::invalidText() const { return invalidEstimatesText(invalid, first_invalid_t_s); }

std::vector<double> EstimatorResult::channel(const std::string& name) const {
  const auto it = std::find(diagnostic_names.begin(), diagnostic_names.end(), name);
  if (it == diagnostic_names.end()) return {};
  const std::size_t j = static_cast<std::size_t>(it - diagnostic_names.begin());
  const std::size_t m = diagnostic_names.size();
  std::vector<double> y(diagnostics.size() / m);
  for (std::size_t k = 0; k < y.size(); ++k) y[k] = diagnostics[k * m + j];
  return y;
}

std::string sixAxisWarning(const std::string& name, double calibrated_fraction, double open_time_s) {
  if (!(calibrated_fraction < 0.5)) return {};
  char text[256];
  std::snprintf(text, sizeof text, "%.0f %% of the run", 100.0 * (1.0 - calibrated_fraction));
  std::string out = "Warning: `" + name + "` ran six-axis for " + text + " (its calibration gate ";
  if (std::isnan(open_time_s)) {
    out += "never opened";
  } else {
    std::snprintf(text, sizeof text, "opened at %.2f s", open_time_s);
    out += text;
  }
  return out + "): its heading is not referenced to the field for most of the run.";
}

EstimatorResult runEstimator(const EstimatorSpec& spec, const ImuStream& imu, double nominal_dt_s,
                             Progress* progress) {
  return stepEstimator(spec, imu, stampSteps(imu, nominal_dt_s), every, {}, progress);
}

EstimatorResult runEstimator(const EstimatorSpec& spec, const ImuStream& imu, std::span<const double> dt_s,
                             Progress* progress) {
  return stepEstimator(spec, imu, [dt_s](std::size_t k) { return dt_s[k]; }, every, {}, progress);
}

const std::vector<std::string>& calibrationChannels() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const char* axis : {"x", "y", "z"}) n.push_back(std::string("hard_iron_") + axis + "_uT");
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) n.push_back("soft_iron_" + std::to_string(i) + std::to_string(j));
    }
    return n;
  }();
  return names;
}

bool exposesCalibration(const std::vector<std::string>& diagnostic_names) {
  return std::all_of(calibrationChannels().begin(), calibrationChannels().end(), [&](const std::string& name) {
    return std::find(diagnostic_names.begin(), diagnostic_names.end(), name) != diagnostic_names.end();
  });
}

eval::MagCalibration effectiveMagCalibration(const sim::SensorTruth& sensor_truth) {
  return {sensor_truth.soft_iron_W * sensor_truth.mag_misalignment_R, sensor_truth.hard_iron_V_uT};
}

std::vector<eval::MagCalibration> effectiveMagCalibrations(const sim::SensorTruth& sensor_truth) {
  const eval::MagCalibration first = effectiveMagCalibration(sensor_truth);
  const auto& V_series = sensor_truth.hard_iron_V_series_uT;
  // a V that never changes is one calibration, not 96 bytes a sample (the scores treat both alike)
  if (std::all_of(V_series.begin(), V_series.end(), [&](const Eigen::Vector3d& V) { return V == first.V_uT; })) {
    return {first};
  }
  std::vector<eval::MagCalibration> series;
  series.reserve(sensor_truth.hard_iron_V_series_uT.size());
  for (const auto& V : sensor_truth.hard_iron_V_series_uT) series.push_back({first.W, V});
  return series;
}

void scoreEstimator(EstimatorResult& r, const RunColumns& c, const eval::EvalParams& params,
                    const eval::CalibrationWindowParams& window) {
  const std::vector<double>& t = c.t_s;
  r.stops = eval::stopDeviation(t, c.phase, r.heading_error_signed_rad, params);
  if (r.invalid.samples > 0) {
    // the stop means skip NaN samples (for logs with gaps); an estimator that broke must not score
    r.stops.start_deviation_deg = r.stops.final_deviation_deg = r.stops.max_abs_deviation_deg =
        r.stops.drift_rate_deg_per_min = std::numeric_limits<double>::quiet_NaN();
    r.stops.valid = false;
    r.stops.note = r.invalidText();
  }

  const auto calibrated = r.channel("mag_calibrated");
  for (std::size_t k = 0; k < calibrated.size(); ++k) {
    if (calibrated[k] > 0.5) {
      r.mag_calibrated_time_s = t[k];
      break;
    }
  }

  const std::size_t samples = r.heading_error_signed_rad.size();
  const bool tracked = r.tracked_calibration.has_value();
  if (samples == 0 || !(tracked || exposesCalibration(r.diagnostic_names))) return;
  const std::size_t n = std::min(tracked ? r.tracked_calibration->direction_error_deg.size() : samples, t.size());
  const auto mask = eval::scoringMask(t, params.warmup_s);
  const eval::PaperCountWindow count = eval::paperCountWindow(t, c.phase, window);
  const eval::CalibrationScoring scoring{std::span(mask).first(n), count.start, count.hold_samples,
                                         std::span(r.heading_error_signed_rad).first(n)};
  const std::vector<eval::MagCalibration> truth = effectiveMagCalibrations(c.sensor);
  const std::vector<double> field_norm = r.channel("field_norm_uT");
  if (tracked) {
    TrackedCalibration& track = *r.tracked_calibration;
    track.direction_error_deg.resize(n);
    r.calibration = eval::scoreCalibration(std::span(t).first(n), std::move(track.direction_error_deg),
                                           track.final_estimate, truth, std::span(c.m_B_uT).first(n), field_norm,
                                           scoring);
    return;
  }
  // V^ then W^ row-major, read from the rows in place (not copied out, 96 bytes a sample)
  std::array<std::size_t, 12> column{};
  for (std::size_t i = 0; i < column.size(); ++i) {
    const auto& names = r.diagnostic_names;
    column[i] = static_cast<std::size_t>(std::find(names.begin(), names.end(), calibrationChannels()[i]) - names.begin());
  }
  const std::size_t m = r.diagnostic_names.size();
  const eval::CalibrationRows estimates(std::span(r.diagnostics).first(n * m), m, column);
  r.calibration = eval::scoreCalibration(std::span(t).first(n), estimates, truth, std::span(c.h_B_uT).first(n),
                                         std::span(c.m_B_uT).first(n), field_norm, scoring);
}

void scoreEstimator(EstimatorResult& r, const TruthStream& truth, const ImuStream& imu,
                    const sim::SensorTruth& sensor_truth, const eval::EvalParams& params,
                    const eval::CalibrationWindowParams& window) {
  const RunColumns c = runColumns(truth, imu, sensor_truth, {true, true, false, false});
  scoreEstimates(r, truth, c, params);
  scoreEstimator(r, c, params, window);
}

void scoreDisturbances(EstimatorResult& r, const RunColumns& c, const std::vector<sim::MagDisturbance>& disturbances,
                       const eval::EvalParams& params) {
  if (disturbances.empty()) return;
  const std::size_t n = std::min(r.heading_error_rad.size(), c.t_s.size());
  std::vector<eval::TimeWindow> windows;
  for (const auto& d : disturbances) windows.push_back({sim::window(d).start_s, sim::window(d).end_s});
  r.disturbances = eval::scoreDisturbances(std::span(c.t_s).first(n), std::span(c.disturbance).first(n), windows,
                                           std::span(r.heading_error_rad).first(n), r.channel("xi_m"),
                                           r.channel("mag_calibrated"), params.warmup_s);
}

void scoreDisturbances(EstimatorResult& r, const TruthStream& truth,
                       const std::vector<sim::MagDisturbance>& disturbances, const eval::EvalParams& params) {
  if (disturbances.empty()) return;
  scoreDisturbances(r, runColumns(truth, {}, {}, {true, false, false, false}), disturbances, params);
}

EllipsoidBaseline fitEllipsoidBaseline(const RunColumns& c, const eval::EvalParams& params,
                                       const eval::CalibrationWindowParams& window_params) {
  const std::vector<double>& t = c.t_s;
  const std::vector<std::uint8_t> in_window = eval::calibrationWindowMask(t, c.phase, window_params);
  std::vector<Eigen::Vector3d> window;
  for (std::size_t k = 0; k < in_window.size(); ++k) {
    if (in_window[k]) window.push_back(c.m_B_uT[k]);
  }
  EllipsoidBaseline e;
  e.points = window.size();
  e.fit = fitEllipsoid(window);
  if (!e.fit.ok) return e;
  const eval::MagCalibration estimate{e.fit.correction.inverse(), e.fit.hard_iron_uT};
  const auto mask = eval::scoringMask(t, params.warmup_s);
  eval::CalibrationScoring scoring;
  scoring.mask = mask;
  e.calibration = eval::scoreCalibration(t, std::span(&estimate, 1), effectiveMagCalibrations(c.sensor), c.h_B_uT,
                                         c.m_B_uT, {}, scoring);
  return e;
}

EllipsoidBaseline fitEllipsoidBaseline(const TruthStream& truth, const ImuStream& imu,
                                       const sim::SensorTruth& sensor_truth, const eval::EvalParams& params,
                                       const eval::CalibrationWindowParams& window_params) {
  return fitEllipsoidBaseline(runColumns(truth, imu, sensor_truth, {false, true, false, false}), params,
                              window_params);
}

EstimatorPlan withFixedCalibration(std::vector<EstimatorSpec> specs, const EllipsoidFitResult& fit) {
  EstimatorPlan plan;
  for (auto& spec : specs) {
    FixedMagCalibration* calibration = spec.fixedCalibration();
    if (calibration != nullptr && !fit.ok) {
      plan.disabled.push_back({std::move(spec), "needs the ellipsoid fit of the calibration window, which refused: " +
                                                    fit.refusal});
      continue;
    }
    if (calibration != nullptr) *calibration = {fit.correction, fit.hard_iron_uT};
    plan.run.push_back(std::move(spec));
  }
  return plan;
}

Handling simulateHandling(const Scenario& scenario, const sim::SampleProgress& progress) {
  Handling h;
  h.truth = sim::simulate(scenario.motion, scenario.environment, scenario.simulation, scenario.handlingSeed(), &h.stats,
                          progress);
  if (h.truth.size() < 2) throw std::runtime_error("the simulation produced fewer than 2 samples");
  h.m_W_uT = scenario.environment.m_W();
  return h;
}

TruthStream truthOnHandling(const Handling& handling, const Scenario& scenario) {
  return truthOnHandling(Handling{handling.truth, handling.stats, handling.m_W_uT}, scenario);
}

TruthStream truthOnHandling(Handling&& handling, const Scenario& scenario) {
  TruthStream truth = std::move(handling.truth);
  const Eigen::Vector3d m_W = scenario.environment.m_W();
  if (m_W != handling.m_W_uT) {
    for (TruthSample& s : truth) s.h_B = s.q_WB.conjugate() * m_W;
  }
  return sim::applyMagDisturbances(std::move(truth), scenario.disturbances, scenario.environment);
}

Measurement measureSensor(const Scenario& scenario, TruthStream truth) {
  Measurement m;
  m.imu = sim::measure(truth, scenario.sensor, scenario.sensorSeed(), &m.sensor_truth);
  m.samples_simulated = truth.size();
  // dropped samples are absent from imu: from here on the truth is that of the kept samples
  m.truth = m.sensor_truth.truth_index.size() != truth.size() ? sim::keptTruth(truth, m.sensor_truth) : std::move(truth);
  return m;
}

bool keptInMemory(const std::string& channel, bool plots) {
  const auto in = [&channel](const std::vector<std::string>& list) {
    return std::find(list.begin(), list.end(), channel) != list.end();
  };
  return in(scoredChannels()) || (plots && in(figureChannels()));
}

bool keptWhenStreamed(const std::string& channel, bool plots) {
  const auto& calibration = calibrationChannels();
  return keptInMemory(channel, plots) && std::find(calibration.begin(), calibration.end(), channel) == calibration.end();
}

std::vector<EstimatorResult> runEstimators(const Scenario& scenario, const Measurement& m,
                                           const EllipsoidFitResult& fit, unsigned threads, Progress* progress,
                                           const EstimateOutput& output) {
  const std::vector<EstimatorSpec> specs = withFixedCalibration(scenario.estimators, fit).run;
  const double nominal_dt_s = 1.0 / scenario.simulation.sample_rate_hz;
  const auto keep = [&output](const std::string& name) { return keptInMemory(name, output.plots); };
  const RunColumns columns =
      runColumns(m.truth, m.imu, m.sensor_truth, {!scenario.disturbances.empty(), true, false, false});
  std::vector<EstimatorResult> results(specs.size());
  parallelFor(specs.size(), threads, [&](std::size_t i) {
    const fs::path csv = output.csv_dir.empty() ? fs::path() : output.csv_dir / ("est_" + specs[i].name + ".csv");
    results[i] = stepEstimator(specs[i], m.imu, stampSteps(m.imu, nominal_dt_s), keep, csv, progress);
    scoreEstimates(results[i], m.truth, columns, scenario.evaluation);
    scoreEstimator(results[i], columns, scenario.evaluation, scenario.calibration_window);
    scoreDisturbances(results[i], columns, scenario.disturbances, scenario.evaluation);
  });
  return results;
}

Estimates estimateAndScore(const Scenario& scenario, const Measurement& m, unsigned threads,
                           const EstimateOutput& output) {
  Estimates e;
  e.ellipsoid = fitEllipsoidBaseline(m.truth, m.imu, m.sensor_truth, scenario.evaluation, scenario.calibration_window);
  e.estimators = runEstimators(scenario, m, e.ellipsoid.fit, threads, nullptr, output);
  e.disabled = withFixedCalibration(scenario.estimators, e.ellipsoid.fit).disabled;
  return e;
}

namespace {

/// Writes resolved.yaml, metrics.json, summary.md and (plots) the PNGs, after `jobs` (other files),
/// all on up to `threads` threads; returns the PNG names.
std::vector<std::string> writeReport(const fs::path& dir, const Scenario& scenario, const RunColumns& columns,
                                     const RunSize& size, const Estimates& e, bool plots_wanted, unsigned threads,
                                     Progress* progress, std::vector<std::function<void()>> jobs) {
  std::vector<std::string> plots;
  if (plots_wanted) {
    FigureJobs figures(dir, plots, jobs);
    addRunFigures(scenario, columns, e.estimators, e.ellipsoid, figures);
    addCalibrationFigures(scenario, columns, e.estimators, e.ellipsoid, figures);
  }
  const RunRecord record = runRecord(scenario, size, e, plots);
  jobs.emplace_back([&] { writeText(dir / "resolved.yaml", resolvedYaml(scenario)); });
  jobs.emplace_back([&] { writeText(dir / "metrics.json", metricsJson(record)); });
  jobs.emplace_back([&] { writeText(dir / "summary.md", summaryMarkdown(record)); });
  if (progress != nullptr) progress->setTotal(jobs.size());
  parallelFor(jobs.size(), threads, [&](std::size_t i) {
    jobs[i]();
    if (progress != nullptr) progress->advance();
  });
  return plots;
}

}  // namespace

std::vector<std::string> writeRunFiles(const fs::path& dir, const Scenario& scenario, const Measurement& m,
                                       const Estimates& e, bool plots_wanted, unsigned threads,
                                       Progress* progress) {
  std::vector<std::function<void()>> jobs;
  jobs.emplace_back([&] {
    CsvWriter csv(dir / "imu.csv", imuColumns());
    imuRows(csv, m.imu);
    csv.close();
  });
  jobs.emplace_back([&] {
    CsvWriter csv = truthCsv(dir / "truth.csv");
    truthRows(csv, m.truth, m.sensor_truth);
    csv.close();
  });
  const RunColumns columns =
      runColumns(m.truth, m.imu, m.sensor_truth, {!scenario.disturbances.empty(), true, true, plots_wanted});
  const RunSize size{m.truth.back().t_s - m.truth.front().t_s, m.samples_simulated, m.samplesDropped()};
  return writeReport(dir, scenario, columns, size, e, plots_wanted, threads, progress, std::move(jobs));
}

namespace {

/// Every diagnostic channel of an estimator of spec.
std::vector<std::string> channelNames(const EstimatorSpec& spec) {
  std::vector<std::string> names;
  for (const auto name : makeEstimator(spec)->diagnosticNames()) names.emplace_back(name);
  return names;
}

/// False when the calibration window holds no sample of this script for sure (a window of phases
/// the script never visits): the ellipsoid fit then refuses without reading the magnetometer.
bool windowCanHoldSamples(const Scenario& scenario) {
  const eval::CalibrationWindowParams& w = scenario.calibration_window;
  if (w.window == eval::CalibrationWindowParams::Window::kTimeRange) return true;
  const std::vector<Phase> listed = w.window == eval::CalibrationWindowParams::Window::kHandheld
                                        ? std::vector<Phase>{Phase::kHandheld}
                                        : eval::parsePhaseList(w.phases);
  for (const sim::TimedSegment& segment : sim::expandTimeline(scenario.motion, scenario.handlingSeed())) {
    if (std::find(listed.begin(), listed.end(), segment.phase) != listed.end()) return true;
  }
  return false;
}

}  // namespace

bool readsMagnetometer(const Scenario& scenario) {
  return windowCanHoldSamples(scenario) ||
         std::any_of(scenario.estimators.begin(), scenario.estimators.end(),
                     [](const EstimatorSpec& spec) { return exposesCalibration(channelNames(spec)); });
}

bool streamsWithFit(const Scenario& scenario) {
  return windowCanHoldSamples(scenario) &&
         std::any_of(scenario.estimators.begin(), scenario.estimators.end(),
                     [](const EstimatorSpec& spec) { return spec.fixedCalibration() != nullptr; });
}

namespace {

/// An estimator stepping over a run's stream, and its scores as it goes (its calibration too, when
/// it exposes one: its V^ and W^ channels are not kept).
struct SteppingEstimator {
  SteppingEstimator(const EstimatorSpec& spec, bool plots, const fs::path& csv, const RunColumns& columns,
                    double t_first_s, double t_last_s, const eval::EvalParams& params, std::size_t samples)
      : stepper(spec, [plots](const std::string& name) { return keptWhenStreamed(name, plots); }, csv, samples),
        scorer(columns, t_first_s, t_last_s, params, samples),
        calibration(CalibrationTracker::of(stepper.rowNames(), columns, samples)) {}

  /// Steps into the next sample (the columns' sample k, the tracker's k) against its true attitude.
  void step(const ImuSample& sample, double dt_s, double t_s, Phase phase, const Eigen::Quaterniond& q_true_WB) {
    scorer.add(t_s, phase, q_true_WB, stepper.step(sample, dt_s));
    if (calibration) calibration->add(stepper.row());
  }
  /// The result with every score taken as it stepped.
  EstimatorResult finish() {
    EstimatorResult r = stepper.finish();
    scorer.finishInto(r);
    if (calibration) calibration->finishInto(r);
    return r;
  }

  EstimatorStepper stepper;
  EstimateScorer scorer;
  std::optional<CalibrationTracker> calibration;
};

/// What the streamed stages leave behind: the columns, the estimators that stepped with the stream
/// (those that need no fit, in scenario order) and, for the fitted ones, the stream they read.
struct StreamedStages {
  sim::StreamShape shape;
  sim::SimStats stats;
  std::optional<RunColumns> columns;
  std::vector<std::unique_ptr<SteppingEstimator>> stepping;
  ImuStream kept_imu;
  std::vector<Eigen::Quaterniond> kept_q_true;
  std::size_t samples_simulated = 0;
  double simulate_s = 0.0, measure_s = 0.0, estimate_s = 0.0;
};

/// The stages chunk by chunk: simulate, measure, write imu.csv and truth.csv, step the estimators
/// that need no fit (each streaming its est_*.csv) and score them as they go. The *_ellipsoid
/// estimators read the magnetometer through the fit of the calibration window, known only at the
/// end: the stream is kept for them.
StreamedStages streamStages(const Scenario& scenario, const RunOptions& options, const fs::path& dir,
                            unsigned threads, Clock::time_point run_start) {
  StreamedStages out;
  sim::Simulation simulation(scenario.motion, scenario.environment, scenario.simulation, scenario.handlingSeed());
  out.shape = simulation.shape();
  const sim::StreamShape& shape = out.shape;
  if (shape.samples < 2) throw std::runtime_error("the simulation produced fewer than 2 samples");
  sim::SensorModel sensor(scenario.sensor, scenario.sensorSeed(), shape);

  std::vector<EstimatorSpec> stepping_specs;
  ColumnNeeds needs{!scenario.disturbances.empty(), readsMagnetometer(scenario), false, options.plots};
  for (const EstimatorSpec& spec : scenario.estimators) {
    const std::vector<std::string> names = channelNames(spec);
    needs.gyro_bias = needs.gyro_bias ||
                      (options.plots && std::find(names.begin(), names.end(), "gyro_bias_x_radps") != names.end());
    if (spec.fixedCalibration() == nullptr) stepping_specs.push_back(spec);
  }
  const bool keep_stream = streamsWithFit(scenario);  // without a window the fit refuses: they never run
  if (keep_stream) {
    out.kept_imu.reserve(shape.samples);
    out.kept_q_true.reserve(shape.samples);
  }
  const double nominal_dt_s = 1.0 / scenario.simulation.sample_rate_hz;

  const std::unique_ptr<Progress> live = stageProgress(options, run_start, "simulate and estimate", shape.samples);
  CsvWriter imu_csv(dir / "imu.csv", imuColumns());
  CsvWriter truth_csv = truthCsv(dir / "truth.csv");
  TruthStream chunk;
  sim::MeasuredChunk measured;
  std::vector<double> dt_s;
  double previous_t_s = 0.0;
  for (;;) {
    auto t0 = Clock::now();
    if (simulation.next(std::max<std::size_t>(1, options.chunk_samples), chunk) == 0) break;
    chunk = sim::applyMagDisturbances(std::move(chunk), scenario.disturbances, scenario.environment);
    out.simulate_s += secondsSince(t0);
    t0 = Clock::now();
    sensor.next(chunk, measured);
    out.samples_simulated += chunk.size();
    out.measure_s += secondsSince(t0);
    if (live) live->advance(chunk.size());

    t0 = Clock::now();
    const ImuStream& imu = measured.imu;
    const TruthStream& truth = measured.truth;
    if (imu.empty()) continue;
    const bool first_chunk = !out.columns;
    if (first_chunk) {
      // the Euler figures' time span: from the first kept sample to the last simulated one
      out.columns.emplace(needs, truth.front().t_s, shape.t_last_s, shape.samples);
      out.columns->setConstants(sensor.constants());
      for (const auto& spec : stepping_specs) {
        out.stepping.push_back(std::make_unique<SteppingEstimator>(spec, options.plots,
                                                                   dir / ("est_" + spec.name + ".csv"), *out.columns,
                                                                   truth.front().t_s, shape.t_last_s,
                                                                   scenario.evaluation, shape.samples));
      }
    }
    out.columns->append(truth, imu, measured.series);
    if (keep_stream) {
      out.kept_imu.insert(out.kept_imu.end(), imu.begin(), imu.end());
      for (const auto& s : truth) out.kept_q_true.push_back(s.q_WB);
    }
    dt_s.resize(imu.size());
    for (std::size_t k = 0; k < imu.size(); ++k) {
      dt_s[k] = first_chunk && k == 0 ? nominal_dt_s : imu[k].t_s - previous_t_s;  // stampSteps()'s rule
      previous_t_s = imu[k].t_s;
    }
    parallelFor(out.stepping.size() + 2, threads, [&](std::size_t j) {
      if (j == 0) return imuRows(imu_csv, imu);
      if (j == 1) return truthRows(truth_csv, truth, measured.series);
      SteppingEstimator& e = *out.stepping[j - 2];
      for (std::size_t k = 0; k < imu.size(); ++k) e.step(imu[k], dt_s[k], truth[k].t_s, truth[k].phase, truth[k].q_WB);
    });
    out.estimate_s += secondsSince(t0);
  }
  imu_csv.close();
  truth_csv.close();
  if (!out.columns) throw std::runtime_error("the sensor model dropped every sample");
  out.columns->finish();
  out.stats = simulation.stats();
  return out;
}

/// Every estimator of plan (scenario order) with its per-sample scores: those that stepped with
/// the stream, and the fitted ones stepped now over the kept stream.
std::vector<EstimatorResult> finishEstimators(const Scenario& scenario, const RunOptions& options,
                                              const fs::path& dir, const EstimatorPlan& plan, StreamedStages& s,
                                              unsigned threads) {
  const RunColumns& columns = *s.columns;
  const double nominal_dt_s = 1.0 / scenario.simulation.sample_rate_hz;
  std::vector<EstimatorResult> results(plan.run.size());
  std::vector<std::size_t> stepped(plan.run.size(), 0);  // index into s.stepping, of those that stepped
  for (std::size_t i = 0, next = 0; i < plan.run.size(); ++i) {
    if (plan.run[i].fixedCalibration() == nullptr) stepped[i] = next++;
  }
  parallelFor(plan.run.size(), threads, [&](std::size_t i) {
    const EstimatorSpec& spec = plan.run[i];
    if (spec.fixedCalibration() == nullptr) {
      results[i] = s.stepping[stepped[i]]->finish();
      return;
    }
    const ImuStream& imu = s.kept_imu;
    SteppingEstimator e(spec, options.plots, dir / ("est_" + spec.name + ".csv"), columns, columns.t_s.front(),
                        s.shape.t_last_s, scenario.evaluation, imu.size());
    for (std::size_t k = 0; k < imu.size(); ++k) {
      const double dt = k == 0 ? nominal_dt_s : imu[k].t_s - imu[k - 1].t_s;  // stampSteps()'s rule
      e.step(imu[k], dt, columns.t_s[k], columns.phase[k], s.kept_q_true[k]);
    }
    results[i] = e.finish();
  });
  s.stepping.clear();
  s.kept_imu = {};
  s.kept_q_true = {};
  return results;
}

}  // namespace

RunResult runScenario(const Scenario& scenario, const RunOptions& options, std::ostream& progress) {
  const auto run_start = Clock::now();
  const unsigned threads = options.threads > 0 ? options.threads : hardwareThreads();

  // the checks and the folder first: a run that cannot succeed fails before anything is simulated
  checkPreflight(scenario, RunLimits::ofThisMachine(options.allow_large));
  RunFolder folder(options.out_dir, options.force);
  progress << "imubench run: " << scenario.name << ", seed " << scenario.seed << " -> " << folder.target().string()
           << "\n";

  StreamedStages streamed = streamStages(scenario, options, folder.dir(), threads, run_start);
  const RunColumns& columns = *streamed.columns;
  const std::size_t samples_kept = columns.t_s.size();
  std::vector<Stage> stages{{"simulate", streamed.simulate_s}, {"measure", streamed.measure_s}};
  progress << "  simulate: " << fixed(streamed.shape.t_last_s, 1) << " s of motion, " << streamed.shape.samples
           << " samples, " << streamed.stats.physics_steps << " physics steps in " << fixed(streamed.simulate_s, 2)
           << " s\n";
  const std::size_t dropped = streamed.samples_simulated - samples_kept;
  progress << "  measure: " << fixed(streamed.measure_s, 2) << " s"
           << (dropped > 0 ? ", " + std::to_string(dropped) + " samples dropped" : "") << "\n";

  auto t0 = Clock::now();
  Estimates estimates;
  estimates.ellipsoid = fitEllipsoidBaseline(columns, scenario.evaluation, scenario.calibration_window);
  stages.push_back({"ellipsoid_fit", secondsSince(t0)});
  const EllipsoidBaseline& ellipsoid = estimates.ellipsoid;
  progress << "  ellipsoid fit on " << ellipsoid.points << " samples ("
           << eval::calibrationWindowText(scenario.calibration_window) << "): "
           << (ellipsoid.fit.ok ? "residual RMS " + fixed(ellipsoid.fit.residual_rms_uT, 3) + " uT"
                                : "refused: " + ellipsoid.fit.refusal)
           << " in " << fixed(stages.back().wall_s, 3) << " s\n";

  t0 = Clock::now();
  EstimatorPlan plan = withFixedCalibration(scenario.estimators, ellipsoid.fit);
  estimates.disabled = std::move(plan.disabled);
  for (const auto& d : estimates.disabled) progress << "  warning: " << d.spec.name << " does not run: " << d.reason << "\n";
  estimates.estimators = finishEstimators(scenario, options, folder.dir(), plan, streamed, threads);
  parallelFor(estimates.estimators.size(), threads, [&](std::size_t i) {
    scoreEstimator(estimates.estimators[i], columns, scenario.evaluation, scenario.calibration_window);
    scoreDisturbances(estimates.estimators[i], columns, scenario.disturbances, scenario.evaluation);
  });
  stages.push_back({"estimate_and_score", streamed.estimate_s + secondsSince(t0)});
  progress << "  estimators: " << estimates.estimators.size() << " on "
           << std::min<std::size_t>(threads, estimates.estimators.size()) << " threads in "
           << fixed(stages.back().wall_s, 2) << " s\n";

  // the report: independent jobs, each writing its own file
  t0 = Clock::now();
  std::unique_ptr<Progress> live = stageProgress(options, run_start, options.plots ? "files and plots" : "files", 0);
  const RunSize size{columns.t_s.back() - columns.t_s.front(), streamed.samples_simulated, dropped};
  const std::vector<std::string> plots =
      writeReport(folder.dir(), scenario, columns, size, estimates, options.plots, threads, live.get(), {});
  stages.push_back({"write_files", secondsSince(t0)});
  live.reset();
  progress << "  files" << (options.plots ? " and plots" : "") << ": " << fixed(stages.back().wall_s, 2) << " s\n";

  // wall times are the one thing allowed to differ between identical runs: their own file
  JsonWriter timing;
  timing.beginObject();
  timing.key("threads").integer(threads);
  timing.key("physics_steps").integer(streamed.stats.physics_steps);
  timing.key("stages_wall_s").beginObject();
  for (const auto& stage : stages) timing.key(stage.name).number(stage.wall_s);
  timing.endObject();
  timing.key("total_wall_s").number(secondsSince(run_start));
  timing.endObject();
  writeText(folder.dir() / "timing.json", timing.text());

  folder.commit();

  RunResult result;
  result.folder = folder.target();
  result.summary = result.folder / "summary.md";
  for (const auto& p : plots) result.plots.push_back(result.folder / p);
  for (const auto& r : estimates.estimators) {
    if (r.invalid.samples > 0) {
      progress << "  warning: " << r.spec.name << ": " << r.invalidText() << "; its attitude figures are null\n";
      continue;
    }
    progress << "  " << r.spec.name << ": final heading deviation " << fixed(r.stops.final_deviation_deg, 3)
             << " deg, drift " << fixed(r.stops.drift_rate_deg_per_min, 4) << " deg/min, heading RMSE "
             << fixed(r.attitude.heading_rmse_deg, 3) << " deg\n";
  }
  progress << "done in " << fixed(secondsSince(run_start), 2) << " s\n";
  progress << "summary: " << result.summary.string() << "\n";
  for (const auto& p : result.plots) progress << "plot: " << p.string() << "\n";
  result.estimators = std::move(estimates.estimators);
  result.disabled = std::move(estimates.disabled);
  result.ellipsoid = std::move(estimates.ellipsoid);
  return result;
}

}  // namespace imubench::app

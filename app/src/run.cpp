#include "imubench/app/run.hpp"

#include <algorithm>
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
#include "imubench/app/csv.hpp"
#include "imubench/app/estimate_csv.hpp"
#include "imubench/app/figure_jobs.hpp"
#include "imubench/app/json.hpp"
#include "imubench/app/parallel.hpp"
#include "imubench/app/progress.hpp"
#include "imubench/app/preflight.hpp"
#include "imubench/app/run_figures.hpp"
#include "imubench/app/run_folder.hpp"
#include "imubench/app/sample_digits.hpp"
#include "imubench/app/summary.hpp"
#include "imubench/core/format.hpp"
#include "imubench/estimator/quaternion.hpp"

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

void writeImuCsv(const fs::path& path, const ImuStream& imu) {
  CsvWriter csv(path, {"t", "gyr_x", "gyr_y", "gyr_z", "acc_x", "acc_y", "acc_z", "mag_x", "mag_y", "mag_z"});
  for (const auto& s : imu) {
    csv << s.t_s << s.gyr_B.x() << s.gyr_B.y() << s.gyr_B.z() << s.acc_B.x() << s.acc_B.y() << s.acc_B.z()
        << s.mag_B.x() << s.mag_B.y() << s.mag_B.z();
    csv.endRow();
  }
  csv.close();
}

void writeTruthCsv(const fs::path& path, const TruthStream& truth, const sim::SensorTruth& sensor_truth) {
  const std::vector<std::string> columns = {"t",   "q_w", "q_x", "q_y", "q_z", "omega_x", "omega_y", "omega_z",
                                            "f_x", "f_y", "f_z", "h_x", "h_y", "h_z",     "p_x",     "p_y",
                                            "p_z", "phase", "disturbance", "temperature_degC", "saturated"};
  CsvWriter csv(path, columns, sampleDigits(columns.size()));
  for (std::size_t k = 0; k < truth.size(); ++k) {
    const TruthSample& s = truth[k];
    csv << s.t_s << s.q_WB.w() << s.q_WB.x() << s.q_WB.y() << s.q_WB.z() << s.omega_B.x() << s.omega_B.y()
        << s.omega_B.z() << s.f_B.x() << s.f_B.y() << s.f_B.z() << s.h_B.x() << s.h_B.y() << s.h_B.z()
        << s.p_W.x() << s.p_W.y() << s.p_W.z() << phaseName(s.phase)
        << static_cast<double>(s.disturbance)  // bitmask: bit i = disturbances[i] active
        << sensor_truth.temperature_degC[k]
        << static_cast<double>(sensor_truth.saturated[k]);  // bitmask: 1 gyro, 2 accel, 4 mag
    csv.endRow();
  }
  csv.close();
}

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
  EstimatorResult r;
  r.spec = spec;
  const auto estimator = makeEstimator(spec);
  estimator->reset();
  std::vector<std::string> names;
  std::vector<std::size_t> kept;  // indices into names
  for (const auto name : estimator->diagnosticNames()) {
    names.emplace_back(name);
    if (!keep(names.back())) continue;
    kept.push_back(names.size() - 1);
    r.diagnostic_names.push_back(names.back());
  }
  std::optional<EstimateCsv> csv;
  if (!csv_path.empty()) csv.emplace(csv_path, names);
  const std::size_t m = kept.size();
  std::vector<double> row(names.size());
  r.q_WB.resize(imu.size());
  r.diagnostics.resize(imu.size() * m);
  for (std::size_t k = 0; k < imu.size(); ++k) {
    estimator->step(imu[k], dt_s(k));
    r.q_WB[k] = estimator->q_WB();
    estimator->diagnostics(std::span<double>(row));
    for (std::size_t j = 0; j < m; ++j) r.diagnostics[k * m + j] = row[kept[j]];
    if (csv) csv->row(imu[k].t_s, r.q_WB[k], row);
    if (progress != nullptr && (k + 1) % kProgressChunk == 0) progress->advance(kProgressChunk);
  }
  if (progress != nullptr) progress->advance(imu.size() % kProgressChunk);
  if (csv) csv->close();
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
  std::vector<double> y(q_WB.size());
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

void scoreEstimator(EstimatorResult& r, const TruthStream& truth, const ImuStream& imu,
                    const sim::SensorTruth& sensor_truth, const eval::EvalParams& params,
                    const eval::CalibrationWindowParams& window) {
  std::vector<double> t(truth.size());
  std::vector<Phase> phase(truth.size());
  for (std::size_t k = 0; k < truth.size(); ++k) {
    t[k] = truth[k].t_s;
    phase[k] = truth[k].phase;
  }
  const auto mask = eval::scoringMask(t, params.warmup_s);
  eval::RunAttitudeScore attitude = eval::scoreRunAttitude(truth, r.q_WB, params.warmup_s);
  r.attitude = attitude.all;
  r.free_accel = attitude.free_accel;
  r.heading_error_signed_rad = std::move(attitude.heading_signed_rad);
  r.stops = eval::stopDeviation(t, phase, r.heading_error_signed_rad, params);
  r.invalid = eval::countInvalidEstimates(r.q_WB);
  if (r.invalid.samples > 0) {
    // the stop means skip NaN samples (for logs with gaps); an estimator that broke must not score
    r.first_invalid_t_s = t[std::min(r.invalid.first, t.size() - 1)];
    r.stops.start_deviation_deg = r.stops.final_deviation_deg = r.stops.max_abs_deviation_deg =
        r.stops.drift_rate_deg_per_min = std::numeric_limits<double>::quiet_NaN();
    r.stops.valid = false;
    r.stops.note = r.invalidText();
  }

  const auto calibrated = r.channel("mag_calibrated");
  for (std::size_t k = 0; k < calibrated.size(); ++k) {
    if (calibrated[k] > 0.5) {
      r.mag_calibrated_time_s = truth[k].t_s;
      break;
    }
  }

  if (r.q_WB.empty() || !exposesCalibration(r.diagnostic_names)) return;
  // V^ then W^ row-major, read from the rows in place (not copied out channel by channel first)
  std::vector<std::size_t> column;
  for (const auto& name : calibrationChannels()) {
    column.push_back(static_cast<std::size_t>(
        std::find(r.diagnostic_names.begin(), r.diagnostic_names.end(), name) - r.diagnostic_names.begin()));
  }
  const std::size_t m = r.diagnostic_names.size();
  const std::size_t n = std::min(r.q_WB.size(), truth.size());
  std::vector<eval::MagCalibration> estimates(n);
  std::vector<Eigen::Vector3d> h_B(n), m_B(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double* row = r.diagnostics.data() + k * m;
    for (Eigen::Index i = 0; i < 3; ++i) {
      const auto axis = static_cast<std::size_t>(i);
      estimates[k].V_uT(i) = row[column[axis]];
      for (Eigen::Index j = 0; j < 3; ++j) estimates[k].W(i, j) = row[column[3 + 3 * axis + static_cast<std::size_t>(j)]];
    }
    h_B[k] = truth[k].h_B;
    m_B[k] = imu[k].mag_B;
  }
  const eval::PaperCountWindow count = eval::paperCountWindow(t, phase, window);
  const eval::CalibrationScoring scoring{std::span(mask).first(n), count.start, count.hold_samples,
                                         std::span(r.heading_error_signed_rad).first(n)};
  r.calibration = eval::scoreCalibration(std::span(t).first(n), estimates, effectiveMagCalibrations(sensor_truth), h_B,
                                         m_B, r.channel("field_norm_uT"), scoring);
}

void scoreDisturbances(EstimatorResult& r, const TruthStream& truth,
                       const std::vector<sim::MagDisturbance>& disturbances, const eval::EvalParams& params) {
  if (disturbances.empty()) return;
  const std::size_t n = std::min(r.q_WB.size(), truth.size());
  std::vector<double> t(n), heading_error_rad(n);
  std::vector<std::uint8_t> label(n);
  for (std::size_t k = 0; k < n; ++k) {
    t[k] = truth[k].t_s;
    label[k] = truth[k].disturbance;
    heading_error_rad[k] = eval::attitudeError(r.q_WB[k], truth[k].q_WB).heading_rad;
  }
  std::vector<eval::TimeWindow> windows;
  for (const auto& d : disturbances) windows.push_back({sim::window(d).start_s, sim::window(d).end_s});
  r.disturbances = eval::scoreDisturbances(t, label, windows, heading_error_rad, r.channel("xi_m"),
                                           r.channel("mag_calibrated"), params.warmup_s);
}

EllipsoidBaseline fitEllipsoidBaseline(const TruthStream& truth, const ImuStream& imu,
                                       const sim::SensorTruth& sensor_truth, const eval::EvalParams& params,
                                       const eval::CalibrationWindowParams& window_params) {
  const std::size_t n = std::min(truth.size(), imu.size());
  std::vector<double> t(n);
  std::vector<Phase> phase(n);
  std::vector<Eigen::Vector3d> h_B(n), m_B(n), window;
  for (std::size_t k = 0; k < n; ++k) {
    t[k] = truth[k].t_s;
    phase[k] = truth[k].phase;
    h_B[k] = truth[k].h_B;
    m_B[k] = imu[k].mag_B;
  }
  const std::vector<std::uint8_t> in_window = eval::calibrationWindowMask(t, phase, window_params);
  for (std::size_t k = 0; k < n; ++k) {
    if (in_window[k]) window.push_back(m_B[k]);
  }
  EllipsoidBaseline e;
  e.points = window.size();
  e.fit = fitEllipsoid(window);
  if (!e.fit.ok) return e;
  const eval::MagCalibration estimate{e.fit.correction.inverse(), e.fit.hard_iron_uT};
  const auto mask = eval::scoringMask(t, params.warmup_s);
  eval::CalibrationScoring scoring;
  scoring.mask = mask;
  e.calibration = eval::scoreCalibration(t, std::span(&estimate, 1), effectiveMagCalibrations(sensor_truth), h_B, m_B,
                                         {}, scoring);
  return e;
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

std::vector<EstimatorResult> runEstimators(const Scenario& scenario, const Measurement& m,
                                           const EllipsoidFitResult& fit, unsigned threads, Progress* progress,
                                           const EstimateOutput& output) {
  const std::vector<EstimatorSpec> specs = withFixedCalibration(scenario.estimators, fit).run;
  const double nominal_dt_s = 1.0 / scenario.simulation.sample_rate_hz;
  const auto keep = [&output](const std::string& name) { return keptInMemory(name, output.plots); };
  std::vector<EstimatorResult> results(specs.size());
  parallelFor(specs.size(), threads, [&](std::size_t i) {
    const fs::path csv = output.csv_dir.empty() ? fs::path() : output.csv_dir / ("est_" + specs[i].name + ".csv");
    results[i] = stepEstimator(specs[i], m.imu, stampSteps(m.imu, nominal_dt_s), keep, csv, progress);
    scoreEstimator(results[i], m.truth, m.imu, m.sensor_truth, scenario.evaluation, scenario.calibration_window);
    scoreDisturbances(results[i], m.truth, scenario.disturbances, scenario.evaluation);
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

std::vector<std::string> writeRunFiles(const fs::path& dir, const Scenario& scenario, const Measurement& m,
                                       const Estimates& e, bool plots_wanted, unsigned threads,
                                       Progress* progress) {
  std::vector<std::string> plots;
  std::vector<std::function<void()>> jobs;
  jobs.emplace_back([&] { writeImuCsv(dir / "imu.csv", m.imu); });
  jobs.emplace_back([&] { writeTruthCsv(dir / "truth.csv", m.truth, m.sensor_truth); });
  if (plots_wanted) {
    FigureJobs figures(dir, plots, jobs);
    addRunFigures(scenario, m.truth, m.sensor_truth, e.estimators, e.ellipsoid, figures);
    addCalibrationFigures(scenario, m.truth, m.imu, e.estimators, e.ellipsoid, figures);
  }
  const RunRecord record = runRecord(scenario, m, e, plots);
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

RunResult runScenario(const Scenario& scenario, const RunOptions& options, std::ostream& progress) {
  const auto run_start = Clock::now();
  std::vector<Stage> stages;
  const unsigned threads = options.threads > 0 ? options.threads : hardwareThreads();

  // the checks and the folder first: a run that cannot succeed fails before anything is simulated
  checkPreflight(scenario, RunLimits::ofThisMachine(options.allow_large));
  RunFolder folder(options.out_dir, options.force);
  progress << "imubench run: " << scenario.name << ", seed " << scenario.seed << " -> " << folder.target().string()
           << "\n";

  auto t0 = Clock::now();
  std::unique_ptr<Progress> live = stageProgress(options, run_start, "simulate", 0);
  sim::SampleProgress on_sample;
  if (live) {
    on_sample = [&live](std::size_t done, std::size_t total) {
      if (done == 1) live->setTotal(total);
      live->advance();
    };
  }
  Handling handling = simulateHandling(scenario, on_sample);
  TruthStream truth = truthOnHandling(std::move(handling), scenario);  // the handling's truth is not kept
  stages.push_back({"simulate", secondsSince(t0)});
  live.reset();  // erases the line before the stage's own
  progress << "  simulate: " << fixed(truth.back().t_s, 1) << " s of motion, " << truth.size() << " samples, "
           << handling.stats.physics_steps << " physics steps in " << fixed(stages.back().wall_s, 2) << " s\n";

  t0 = Clock::now();
  const Measurement measurement = measureSensor(scenario, std::move(truth));
  stages.push_back({"measure", secondsSince(t0)});
  progress << "  measure: " << fixed(stages.back().wall_s, 2) << " s"
           << (measurement.samplesDropped() > 0 ? ", " + std::to_string(measurement.samplesDropped()) + " samples dropped"
                                                : "")
           << "\n";

  // the fit first: the *_ellipsoid estimators read the magnetometer through it
  t0 = Clock::now();
  Estimates estimates;
  estimates.ellipsoid = fitEllipsoidBaseline(measurement.truth, measurement.imu, measurement.sensor_truth,
                                             scenario.evaluation, scenario.calibration_window);
  stages.push_back({"ellipsoid_fit", secondsSince(t0)});
  const EllipsoidBaseline& ellipsoid = estimates.ellipsoid;
  progress << "  ellipsoid fit on " << ellipsoid.points << " samples ("
           << eval::calibrationWindowText(scenario.calibration_window) << "): "
           << (ellipsoid.fit.ok ? "residual RMS " + fixed(ellipsoid.fit.residual_rms_uT, 3) + " uT"
                                : "refused: " + ellipsoid.fit.refusal)
           << " in " << fixed(stages.back().wall_s, 3) << " s\n";

  t0 = Clock::now();
  estimates.disabled = withFixedCalibration(scenario.estimators, ellipsoid.fit).disabled;
  for (const auto& d : estimates.disabled) progress << "  warning: " << d.spec.name << " does not run: " << d.reason << "\n";
  live = stageProgress(options, run_start, "estimators", scenario.estimators.size() * measurement.imu.size());
  estimates.estimators =
      runEstimators(scenario, measurement, ellipsoid.fit, threads, live.get(), {folder.dir(), options.plots});
  stages.push_back({"estimate_and_score", secondsSince(t0)});
  live.reset();
  progress << "  estimators: " << estimates.estimators.size() << " on "
           << std::min<std::size_t>(threads, estimates.estimators.size()) << " threads in "
           << fixed(stages.back().wall_s, 2) << " s\n";

  // files and figures: independent jobs, each writing its own file
  t0 = Clock::now();
  live = stageProgress(options, run_start, options.plots ? "files and plots" : "files", 0);
  const std::vector<std::string> plots =
      writeRunFiles(folder.dir(), scenario, measurement, estimates, options.plots, threads, live.get());
  stages.push_back({"write_files", secondsSince(t0)});
  live.reset();
  progress << "  files" << (options.plots ? " and plots" : "") << ": " << fixed(stages.back().wall_s, 2) << " s\n";

  // wall times are the one thing allowed to differ between identical runs: their own file
  JsonWriter timing;
  timing.beginObject();
  timing.key("threads").integer(threads);
  timing.key("physics_steps").integer(handling.stats.physics_steps);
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

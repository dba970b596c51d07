#include "imubench/app/run.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <exception>
#include <fstream>
#include <functional>
#include <ostream>
#include <stdexcept>
#include <thread>

#include "imubench/app/csv.hpp"
#include "imubench/app/json.hpp"
#include "imubench/app/run_folder.hpp"
#include "imubench/app/summary.hpp"
#include "imubench/estimator/quaternion.hpp"
#include "imubench/eval/figures.hpp"
#include "imubench/eval/plot.hpp"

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

/// Runs jobs 0..count-1 on up to `threads` threads. Every job runs; the exception of the
/// lowest-numbered failing job is rethrown afterwards, so the error does not depend on timing.
void parallelFor(std::size_t count, unsigned threads, const std::function<void(std::size_t)>& job) {
  std::atomic<std::size_t> next{0};
  std::vector<std::exception_ptr> errors(count);
  auto worker = [&] {
    for (std::size_t i = next++; i < count; i = next++) {
      try {
        job(i);
      } catch (...) {
        errors[i] = std::current_exception();
      }
    }
  };
  const unsigned n = static_cast<unsigned>(std::min<std::size_t>(std::max(threads, 1u), count));
  std::vector<std::thread> pool;
  for (unsigned i = 1; i < n; ++i) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  for (const auto& e : errors) {
    if (e) std::rethrow_exception(e);
  }
}

void writeText(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  out.close();
  if (!out) throw std::runtime_error("failed writing " + path.string());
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

void writeTruthCsv(const fs::path& path, const TruthStream& truth) {
  CsvWriter csv(path, {"t", "q_w", "q_x", "q_y", "q_z", "omega_x", "omega_y", "omega_z", "f_x", "f_y", "f_z",
                       "h_x", "h_y", "h_z", "p_x", "p_y", "p_z", "phase"});
  for (const auto& s : truth) {
    csv << s.t_s << s.q_WB.w() << s.q_WB.x() << s.q_WB.y() << s.q_WB.z() << s.omega_B.x() << s.omega_B.y()
        << s.omega_B.z() << s.f_B.x() << s.f_B.y() << s.f_B.z() << s.h_B.x() << s.h_B.y() << s.h_B.z()
        << s.p_W.x() << s.p_W.y() << s.p_W.z() << phaseName(s.phase);
    csv.endRow();
  }
  csv.close();
}

void writeEstimateCsv(const fs::path& path, const ImuStream& imu, const EstimatorResult& r) {
  std::vector<std::string> columns = {"t", "q_w", "q_x", "q_y", "q_z", "heading_deg"};
  columns.insert(columns.end(), r.diagnostic_names.begin(), r.diagnostic_names.end());
  CsvWriter csv(path, columns);
  const std::size_t m = r.diagnostic_names.size();
  for (std::size_t k = 0; k < r.q_WB.size(); ++k) {
    const Eigen::Quaterniond& q = r.q_WB[k];
    csv << imu[k].t_s << q.w() << q.x() << q.y() << q.z() << headingRad(q) * kRadToDeg;
    for (std::size_t j = 0; j < m; ++j) csv << r.diagnostics[k * m + j];
    csv.endRow();
  }
  csv.close();
}

void checkPlot(bool ok, const std::string& file, const std::string& error) {
  if (!ok) throw std::runtime_error("cannot draw " + file + ": " + error);
}

eval::Series lineSeries(std::string name, std::vector<double> x, std::vector<double> y) {
  eval::Series s;
  s.name = std::move(name);
  s.x = std::move(x);
  s.y = std::move(y);
  return s;
}

/// Series of one diagnostic channel for every estimator that has it.
std::vector<eval::Series> channelSeries(const std::vector<EstimatorResult>& results, const std::vector<double>& t,
                                        const std::string& channel, const std::string& label) {
  std::vector<eval::Series> series;
  for (const auto& r : results) {
    std::vector<double> y = r.channel(channel);
    if (y.empty()) continue;
    series.push_back(lineSeries(r.spec.name + " " + label, t, std::move(y)));
  }
  return series;
}

/// One panel per axis: the gyro-bias estimate (deg/s) of every estimator that exposes
/// gyro_bias_{x,y,z}_radps next to the true total bias b_g_B. No panels if none does.
eval::Figure gyroBiasFigure(const std::vector<EstimatorResult>& results, const std::vector<double>& t,
                            const std::vector<Eigen::Vector3d>& b_g_B_true) {
  eval::Figure figure;
  figure.title = "Gyro bias estimate against the true bias";
  figure.x_label = "time (s)";
  const char* axes[] = {"x", "y", "z"};
  for (Eigen::Index i = 0; i < 3; ++i) {
    const std::string axis = axes[i];
    std::vector<eval::Series> series =
        channelSeries(results, t, "gyro_bias_" + axis + "_radps", "b^_g," + axis);
    if (series.empty()) return {};
    for (auto& s : series) {
      for (double& y : s.y) y *= kRadToDeg;
    }
    std::vector<double> truth_dps(b_g_B_true.size());
    for (std::size_t k = 0; k < truth_dps.size(); ++k) truth_dps[k] = b_g_B_true[k](i) * kRadToDeg;
    series.push_back(lineSeries("true b_g," + axis, t, std::move(truth_dps)));
    figure.panels.push_back(eval::Panel{"", "b_g," + axis + " (deg/s)", std::move(series), std::nullopt,
                                        std::nullopt, 0.05});
  }
  return figure;
}

struct Stage {
  std::string name;
  double wall_s;
};

}  // namespace

const char* softwareVersion() { return IMUBENCH_VERSION_STRING; }

std::vector<double> EstimatorResult::channel(const std::string& name) const {
  const auto it = std::find(diagnostic_names.begin(), diagnostic_names.end(), name);
  if (it == diagnostic_names.end()) return {};
  const std::size_t j = static_cast<std::size_t>(it - diagnostic_names.begin());
  const std::size_t m = diagnostic_names.size();
  std::vector<double> y(q_WB.size());
  for (std::size_t k = 0; k < y.size(); ++k) y[k] = diagnostics[k * m + j];
  return y;
}

EstimatorResult runEstimator(const EstimatorSpec& spec, const ImuStream& imu, double nominal_dt_s) {
  EstimatorResult r;
  r.spec = spec;
  const auto estimator = makeEstimator(spec);
  estimator->reset();
  for (const auto name : estimator->diagnosticNames()) r.diagnostic_names.emplace_back(name);
  const std::size_t m = r.diagnostic_names.size();
  r.q_WB.resize(imu.size());
  r.diagnostics.resize(imu.size() * m);
  for (std::size_t k = 0; k < imu.size(); ++k) {
    const double dt_s = k == 0 ? nominal_dt_s : imu[k].t_s - imu[k - 1].t_s;
    estimator->step(imu[k], dt_s);
    r.q_WB[k] = estimator->q_WB();
    estimator->diagnostics(std::span<double>(r.diagnostics.data() + k * m, m));
  }
  return r;
}

eval::MagCalibration effectiveMagCalibration(const sim::SensorTruth& sensor_truth) {
  return {sensor_truth.soft_iron_W * sensor_truth.mag_misalignment_R, sensor_truth.hard_iron_V_uT};
}

void scoreEstimator(EstimatorResult& r, const TruthStream& truth, const ImuStream& imu,
                    const sim::SensorTruth& sensor_truth, const eval::EvalParams& params) {
  std::vector<double> t(truth.size());
  std::vector<Phase> phase(truth.size());
  std::vector<Eigen::Quaterniond> q_true(truth.size());
  for (std::size_t k = 0; k < truth.size(); ++k) {
    t[k] = truth[k].t_s;
    phase[k] = truth[k].phase;
    q_true[k] = truth[k].q_WB;
  }
  const auto mask = eval::scoringMask(t, params.warmup_s);
  r.attitude = eval::scoreAttitude(r.q_WB, q_true, mask);
  r.heading_error_signed_rad = eval::signedHeadingErrors(r.q_WB, q_true);
  r.stops = eval::stopDeviation(t, phase, r.heading_error_signed_rad, params);
  r.free_accel = eval::splitByFreeAcceleration(truth, r.q_WB, params.warmup_s);

  const auto calibrated = r.channel("mag_calibrated");
  for (std::size_t k = 0; k < calibrated.size(); ++k) {
    if (calibrated[k] > 0.5) {
      r.mag_calibrated_time_s = truth[k].t_s;
      break;
    }
  }

  // calibration, for estimators that expose V^ (hard_iron_*_uT) and W^ (soft_iron_rc) at every sample
  std::vector<std::vector<double>> V_hat, W_hat;  // per channel, W^ row-major
  for (const char* axis : {"x", "y", "z"}) V_hat.push_back(r.channel(std::string("hard_iron_") + axis + "_uT"));
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) W_hat.push_back(r.channel("soft_iron_" + std::to_string(i) + std::to_string(j)));
  }
  const auto missing = [](const std::vector<std::vector<double>>& channels) {
    return std::any_of(channels.begin(), channels.end(), [](const auto& c) { return c.empty(); });
  };
  if (r.q_WB.empty() || missing(V_hat) || missing(W_hat)) return;
  const std::size_t n = std::min(r.q_WB.size(), truth.size());
  std::vector<eval::MagCalibration> estimates(n);
  std::vector<Eigen::Vector3d> h_B(n), m_B(n);
  for (std::size_t k = 0; k < n; ++k) {
    for (Eigen::Index i = 0; i < 3; ++i) {
      const auto row = static_cast<std::size_t>(i);
      estimates[k].V_uT(i) = V_hat[row][k];
      for (Eigen::Index j = 0; j < 3; ++j) estimates[k].W(i, j) = W_hat[3 * row + static_cast<std::size_t>(j)][k];
    }
    h_B[k] = truth[k].h_B;
    m_B[k] = imu[k].mag_B;
  }
  r.calibration = eval::scoreCalibration(std::span(t).first(n), estimates, effectiveMagCalibration(sensor_truth), h_B,
                                         m_B, r.channel("field_norm_uT"), std::span(mask).first(n));
}

EllipsoidBaseline fitEllipsoidBaseline(const TruthStream& truth, const ImuStream& imu,
                                       const sim::SensorTruth& sensor_truth, const eval::EvalParams& params) {
  const std::size_t n = std::min(truth.size(), imu.size());
  std::vector<double> t(n);
  std::vector<Eigen::Vector3d> h_B(n), m_B(n), window;
  for (std::size_t k = 0; k < n; ++k) {
    t[k] = truth[k].t_s;
    h_B[k] = truth[k].h_B;
    m_B[k] = imu[k].mag_B;
    if (truth[k].phase == Phase::kHandheld) window.push_back(m_B[k]);
  }
  EllipsoidBaseline e;
  e.points = window.size();
  e.fit = fitEllipsoid(window);
  if (!e.fit.ok) return e;
  const eval::MagCalibration estimate{e.fit.correction.inverse(), e.fit.hard_iron_uT};
  e.calibration = eval::scoreCalibration(t, std::span(&estimate, 1), effectiveMagCalibration(sensor_truth), h_B, m_B,
                                         {}, eval::scoringMask(t, params.warmup_s));
  return e;
}

std::vector<EstimatorSpec> withFixedCalibration(std::vector<EstimatorSpec> specs, const EllipsoidFitResult& fit) {
  for (auto& spec : specs) {
    if (!usesFixedCalibration(spec.type)) continue;
    if (!fit.ok) {
      throw std::runtime_error("estimator " + spec.name + " (type " + estimatorTypeName(spec.type) +
                               ") needs the ellipsoid fit on the hand-held window, which refused: " + fit.refusal);
    }
    spec.mag_calibration = {fit.correction, fit.hard_iron_uT};
  }
  return specs;
}

RunResult runScenario(const Scenario& scenario, const RunOptions& options, std::ostream& progress) {
  const auto run_start = Clock::now();
  std::vector<Stage> stages;
  const unsigned threads = options.threads > 0 ? options.threads : std::max(1u, std::thread::hardware_concurrency());

  // the folder first: an unusable output path fails before anything is simulated
  RunFolder folder(options.out_dir, options.force);
  progress << "imubench run: " << scenario.name << ", seed " << scenario.seed << " -> " << folder.target().string()
           << "\n";

  auto t0 = Clock::now();
  sim::SimStats sim_stats;
  const TruthStream truth =
      sim::simulate(scenario.motion, scenario.environment, scenario.simulation, scenario.seed, &sim_stats);
  if (truth.size() < 2) throw std::runtime_error("the simulation produced fewer than 2 samples");
  stages.push_back({"simulate", secondsSince(t0)});
  progress << "  simulate: " << fixed(truth.back().t_s, 1) << " s of motion, " << truth.size() << " samples, "
           << sim_stats.physics_steps << " physics steps in " << fixed(stages.back().wall_s, 2) << " s\n";

  t0 = Clock::now();
  sim::SensorTruth sensor_truth;
  const ImuStream imu = sim::measure(truth, scenario.sensor, scenario.seed, &sensor_truth);
  stages.push_back({"measure", secondsSince(t0)});
  progress << "  measure: " << fixed(stages.back().wall_s, 2) << " s\n";

  // the fit first: the *_ellipsoid estimators read the magnetometer through it
  t0 = Clock::now();
  EllipsoidBaseline ellipsoid = fitEllipsoidBaseline(truth, imu, sensor_truth, scenario.evaluation);
  stages.push_back({"ellipsoid_fit", secondsSince(t0)});
  progress << "  ellipsoid fit on " << ellipsoid.points << " hand-held samples: "
           << (ellipsoid.fit.ok ? "residual RMS " + fixed(ellipsoid.fit.residual_rms_uT, 3) + " uT"
                                : "refused: " + ellipsoid.fit.refusal)
           << " in " << fixed(stages.back().wall_s, 3) << " s\n";
  const std::vector<EstimatorSpec> specs = withFixedCalibration(scenario.estimators, ellipsoid.fit);

  t0 = Clock::now();
  const double nominal_dt_s = 1.0 / scenario.simulation.sample_rate_hz;
  std::vector<EstimatorResult> results(specs.size());
  parallelFor(results.size(), threads, [&](std::size_t i) {
    results[i] = runEstimator(specs[i], imu, nominal_dt_s);
    scoreEstimator(results[i], truth, imu, sensor_truth, scenario.evaluation);
  });
  stages.push_back({"estimate_and_score", secondsSince(t0)});
  progress << "  estimators: " << results.size() << " on " << std::min<std::size_t>(threads, results.size())
           << " threads in " << fixed(stages.back().wall_s, 2) << " s\n";

  // files and figures: independent jobs, each writing its own file
  t0 = Clock::now();
  const fs::path dir = folder.dir();
  std::vector<std::string> plots;
  std::vector<std::function<void()>> jobs;
  jobs.emplace_back([&] { writeImuCsv(dir / "imu.csv", imu); });
  jobs.emplace_back([&] { writeTruthCsv(dir / "truth.csv", truth); });
  for (const auto& r : results) {
    jobs.emplace_back([&] { writeEstimateCsv(dir / ("est_" + r.spec.name + ".csv"), imu, r); });
  }
  std::vector<double> t(truth.size());
  std::vector<Eigen::Quaterniond> q_true(truth.size());
  for (std::size_t k = 0; k < truth.size(); ++k) {
    t[k] = truth[k].t_s;
    q_true[k] = truth[k].q_WB;
  }
  if (options.plots) {
    std::vector<std::string> names;
    std::vector<eval::StopDeviation> deviations;
    for (const auto& r : results) {
      names.push_back(r.spec.name);
      deviations.push_back(r.stops);
    }
    plots.push_back("heading_deviation.png");
    jobs.emplace_back([&, names, deviations] {
      std::string error;
      checkPlot(eval::plotHeadingDeviation((dir / "heading_deviation.png").string(), names, deviations, &error),
                "heading_deviation.png", error);
    });
    for (const auto& r : results) {
      const std::string file = "euler_" + r.spec.name + ".png";
      plots.push_back(file);
      jobs.emplace_back([&, file] {
        std::string error;
        checkPlot(eval::plotEuler((dir / file).string(), t, q_true, r.q_WB, r.spec.name, &error), file, error);
      });
    }
    std::vector<eval::Series> field = channelSeries(results, t, "field_norm_uT", "|h^|");
    if (!field.empty()) {
      field.push_back(
          lineSeries("Earth field M", t, std::vector<double>(t.size(), scenario.environment.field_magnitude_uT)));
      plots.push_back("field_norm.png");
      jobs.emplace_back([&, field] {
        std::string error;
        checkPlot(eval::plotSeries((dir / "field_norm.png").string(), "Calibrated field norm |h^| of the EKF",
                                   "time (s)", "|h^| (uT)", field, &error),
                  "field_norm.png", error);
      });
    }
    eval::Figure direction;
    direction.title = "Calibrated field direction error against truth";
    direction.x_label = "time (s)";
    direction.panels = {eval::Panel{"", "direction error (deg)", {}, std::nullopt, std::nullopt, 1.0, true}};
    for (const auto& r : results) {
      if (r.calibration) {
        direction.panels[0].series.push_back(lineSeries(r.spec.name, t, r.calibration->direction_error_deg));
      }
    }
    if (ellipsoid.calibration) {
      direction.panels[0].series.push_back(
          lineSeries("ellipsoid fit (hand-held window)", t, ellipsoid.calibration->direction_error_deg));
    }
    if (!direction.panels[0].series.empty()) {
      plots.push_back("field_direction_error.png");
      jobs.emplace_back([&, direction] {
        std::string error;
        checkPlot(eval::writePlotPng(direction, (dir / "field_direction_error.png").string(), &error),
                  "field_direction_error.png", error);
      });
    }
    // one panel per trust function: both live in [0, 1] and would hide each other in one
    eval::Figure trust;
    trust.title = "Trust functions of the accelerometer (eq. 9) and magnetometer (eq. 11)";
    trust.x_label = "time (s)";
    trust.panels = {eval::Panel{"", "xi_a (-)", channelSeries(results, t, "xi_a", "xi_a"), 0.0, 1.05},
                    eval::Panel{"", "xi_m (-)", channelSeries(results, t, "xi_m", "xi_m"), 0.0, 1.05}};
    if (!trust.panels[0].series.empty()) {
      plots.push_back("trust.png");
      jobs.emplace_back([&, trust] {
        std::string error;
        checkPlot(eval::writePlotPng(trust, (dir / "trust.png").string(), &error), "trust.png", error);
      });
    }
    const eval::Figure gyro_bias = gyroBiasFigure(results, t, sensor_truth.gyro_bias_B);
    if (!gyro_bias.panels.empty()) {
      plots.push_back("gyro_bias.png");
      jobs.emplace_back([&, gyro_bias] {
        std::string error;
        checkPlot(eval::writePlotPng(gyro_bias, (dir / "gyro_bias.png").string(), &error), "gyro_bias.png", error);
      });
    }
  }
  const RunRecord record{scenario, truth.back().t_s - truth.front().t_s, sim::totalTurns(scenario.motion), results,
                         plots, ellipsoid};
  jobs.emplace_back([&] { writeText(dir / "resolved.yaml", resolvedYaml(scenario)); });
  jobs.emplace_back([&] { writeText(dir / "metrics.json", metricsJson(record)); });
  jobs.emplace_back([&] { writeText(dir / "summary.md", summaryMarkdown(record)); });
  parallelFor(jobs.size(), threads, [&](std::size_t i) { jobs[i](); });
  stages.push_back({"write_files", secondsSince(t0)});
  progress << "  files" << (options.plots ? " and plots" : "") << ": " << fixed(stages.back().wall_s, 2) << " s\n";

  // wall times are the one thing allowed to differ between identical runs: their own file
  JsonWriter timing;
  timing.beginObject();
  timing.key("threads").integer(threads);
  timing.key("physics_steps").integer(sim_stats.physics_steps);
  timing.key("stages_wall_s").beginObject();
  for (const auto& stage : stages) timing.key(stage.name).number(stage.wall_s);
  timing.endObject();
  timing.key("total_wall_s").number(secondsSince(run_start));
  timing.endObject();
  writeText(dir / "timing.json", timing.text());

  folder.commit();

  RunResult result;
  result.folder = folder.target();
  result.summary = result.folder / "summary.md";
  for (const auto& p : plots) result.plots.push_back(result.folder / p);
  for (const auto& r : results) {
    progress << "  " << r.spec.name << ": final heading deviation " << fixed(r.stops.final_deviation_deg, 3)
             << " deg, drift " << fixed(r.stops.drift_rate_deg_per_min, 4) << " deg/min, heading RMSE "
             << fixed(r.attitude.heading_rmse_deg, 3) << " deg\n";
  }
  progress << "done in " << fixed(secondsSince(run_start), 2) << " s\n";
  progress << "summary: " << result.summary.string() << "\n";
  for (const auto& p : result.plots) progress << "plot: " << p.string() << "\n";
  result.estimators = std::move(results);
  result.ellipsoid = std::move(ellipsoid);
  return result;
}

}  // namespace imubench::app

#include "imubench/app/replay.hpp"

#include <algorithm>
#include <cmath>
#include <chrono>
#include <functional>
#include <ostream>

#include "imubench/app/json.hpp"
#include "imubench/app/log_reader.hpp"
#include "imubench/app/parallel.hpp"
#include "imubench/app/replay_figures.hpp"
#include "imubench/app/replay_report.hpp"
#include "imubench/app/run_folder.hpp"
#include "imubench/core/format.hpp"

namespace fs = std::filesystem;

namespace imubench::app {
namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

}  // namespace

KnownEnvironment logEnvironment(const ReplayEnvironment& config, const RecordedLog& log) {
  // the log checks' figures: |acc| over the still windows, |mag| over the fresh readings
  const KnownEnvironment fallback;
  const LogChecks& c = log.checks;
  KnownEnvironment env;
  env.gravity_mps2 = config.gravity_mps2.value_or(
      std::isfinite(c.acc_norm_rest_median_mps2) && c.acc_norm_rest_median_mps2 > 0.0 ? c.acc_norm_rest_median_mps2
                                                                                       : fallback.gravity_mps2);
  env.field_magnitude_uT = config.field_magnitude_uT.value_or(
      std::isfinite(c.field_norm_median_uT) && c.field_norm_median_uT > 0.0 ? c.field_norm_median_uT
                                                                           : fallback.field_magnitude_uT);
  env.declination_rad = config.declination_rad.value_or(0.0);
  return env;
}

ReplayConfig configForLog(const ReplayConfig& config, const RecordedLog& log) {
  ReplayConfig c = config;
  const KnownEnvironment env = logEnvironment(config.environment, log);
  c.environment = {env.gravity_mps2, env.field_magnitude_uT, env.declination_rad};
  for (EstimatorSpec& spec : c.estimators) spec.applyEnvironment(env);
  return c;
}

std::vector<std::uint8_t> replayMask(const RecordedLog& log, const ReplayEvalParams& params) {
  double t_first = std::nan("");
  for (const ImuSample& s : log.imu) {
    if (std::isfinite(s.t_s)) {
      t_first = s.t_s;
      break;
    }
  }
  std::vector<std::uint8_t> mask(log.rows());
  for (std::size_t k = 0; k < mask.size(); ++k) {
    const bool moving = !params.movement_only || log.movement.empty() || log.movement[k] != 0;
    // a row whose time is NaN (checks.bad_timestamps: nominal_step) is scored only without a warm-up
    const bool warm = params.warmup_s <= 0.0 || log.imu[k].t_s - t_first >= params.warmup_s;
    mask[k] = moving && warm ? 1 : 0;
  }
  return mask;
}

std::vector<std::string> replayPhases(const RecordedLog& log) {
  if (!log.phase.empty()) return log.phase;
  std::vector<std::string> phases;
  phases.reserve(log.movement.size());
  for (std::uint8_t m : log.movement) phases.emplace_back(m != 0 ? "movement" : "rest");
  return phases;
}

ReplayScore scoreReplay(const RecordedLog& log, std::span<const Eigen::Quaterniond> q_est_WB,
                        std::span<const double> mag_calibrated, std::span<const std::uint8_t> mask,
                        std::span<const std::string> phases) {
  ReplayScore s;
  // without a reference every row is skipped: the figures are NaN, the counts say why
  const std::vector<Eigen::Quaterniond> none(log.hasReference() ? 0 : log.rows(),
                                             Eigen::Quaterniond(std::nan(""), 0, 0, 0));
  const std::span<const Eigen::Quaterniond> q_ref = log.hasReference() ? std::span(log.q_ref_WB) : std::span(none);
  s.attitude = eval::scoreAttitude(q_est_WB, q_ref, mask);
  s.offset_removed = eval::scoreAttitudeHeadingOffsetRemoved(q_est_WB, q_ref, mask);
  if (!phases.empty()) s.phases = eval::scoreByLabel(q_est_WB, q_ref, phases);
  s.invalid = eval::countInvalidEstimates(q_est_WB);
  if (s.invalid.samples > 0) s.first_invalid_t_s = log.imu[std::min(s.invalid.first, log.imu.size() - 1)].t_s;
  if (!mag_calibrated.empty()) {
    std::size_t on = 0;
    for (std::size_t k = 0; k < mag_calibrated.size(); ++k) {
      if (mag_calibrated[k] > 0.5) {
        if (on == 0) s.mag_calibrated_time_s = log.imu[k].t_s;
        ++on;
      }
    }
    s.mag_calibrated_fraction = static_cast<double>(on) / static_cast<double>(mag_calibrated.size());
  }
  return s;
}

ReplayEstimate replayEstimator(const EstimatorSpec& spec, const RecordedLog& log, const ReplayEvalParams& params,
                               bool keep_streams) {
  ReplayEstimate e;
  e.result = runEstimator(spec, log.imu, log.dt_s);
  e.score = scoreReplay(log, e.result.q_WB, e.result.channel("mag_calibrated"), replayMask(log, params),
                        replayPhases(log));
  if (!keep_streams) {
    // move-assign empty vectors: `= {}` would keep the capacity
    e.result.q_WB = std::vector<Eigen::Quaterniond>();
    e.result.diagnostics = std::vector<double>();
  }
  return e;
}

std::optional<ReplayScore> scoreDeviceEstimate(const RecordedLog& log, const ReplayEvalParams& params) {
  if (log.q_device_WB.empty()) return std::nullopt;
  return scoreReplay(log, log.q_device_WB, {}, replayMask(log, params), replayPhases(log));
}

std::string logStem(const fs::path& log_path) {
  std::string name = log_path.filename().string();
  for (const char* suffix : {".csv.gz", ".csv"}) {
    const std::string s(suffix);
    if (name.size() > s.size() && name.compare(name.size() - s.size(), s.size(), s) == 0) {
      return name.substr(0, name.size() - s.size());
    }
  }
  return name;
}

fs::path defaultReplayFolder(const ReplayConfig& config, const fs::path& log_path) {
  return fs::path("results") / config.name / logStem(log_path);
}

std::string stageTimingJson(const char* workers_key, unsigned workers,
                            const std::vector<std::pair<std::string, std::int64_t>>& counts,
                            const std::vector<std::pair<std::string, double>>& stages_wall_s, double total_wall_s) {
  JsonWriter timing;
  timing.beginObject();
  timing.key(workers_key).integer(workers);
  for (const auto& [key, count] : counts) timing.key(key).integer(count);
  timing.key("stages_wall_s").beginObject();
  for (const auto& [stage, wall_s] : stages_wall_s) timing.key(stage).number(wall_s);
  timing.endObject();
  timing.key("total_wall_s").number(total_wall_s);
  timing.endObject();
  return timing.text();
}

ReplayResult replayLog(const ReplayConfig& given, const fs::path& log_path, const ReplayOptions& options,
                       std::ostream& out, std::ostream& err) {
  const auto start = Clock::now();
  const unsigned threads = options.threads > 0 ? options.threads : hardwareThreads();
  RunFolder folder(options.out_dir, options.force);  // an unusable folder fails before anything is read

  auto t0 = Clock::now();
  const RecordedLog log = readLog(log_path, given.log, given.checks);
  const ReplayConfig config = configForLog(given, log);
  const double read_s = secondsSince(t0);
  out << "imubench replay: " << log_path.string() << " -> " << folder.target().string() << "\n";
  out << "  read: " << log.rows() << " rows, " << formatNumber("%.1f", log.checks.duration_s) << " s at "
      << formatNumber("%.4g", 1.0 / log.nominal_dt_s) << " Hz in " << formatNumber("%.2f", read_s) << " s\n";
  for (const LogFinding& f : log.checks.findings) {
    (f.severity == Severity::kWarning ? err : out) << (f.severity == Severity::kWarning ? "warning: " : "note: ")
                                                   << f.message << "\n";
  }

  t0 = Clock::now();
  std::vector<ReplayEstimate> estimates(config.estimators.size());
  parallelFor(estimates.size(), threads, [&](std::size_t i) {
    estimates[i] = replayEstimator(config.estimators[i], log, config.evaluation, true);
  });
  const std::optional<ReplayScore> device = scoreDeviceEstimate(log, config.evaluation);
  const double estimate_s = secondsSince(t0);
  out << "  estimators: " << estimates.size() << " on " << std::min<std::size_t>(threads, estimates.size())
      << " threads in " << formatNumber("%.2f", estimate_s) << " s\n";

  t0 = Clock::now();
  const fs::path dir = folder.dir();
  std::vector<std::string> plots;
  std::vector<std::function<void()>> jobs;
  for (const ReplayEstimate& e : estimates) {
    jobs.emplace_back([&] { writeEstimateCsv(dir / ("est_" + e.result.spec.name + ".csv"), log.imu, e.result); });
  }
  if (options.plots) addReplayFigures(log, estimates, dir, plots, jobs);
  ReplayConfig resolved = config;
  resolved.log = log.layout;  // the groups this log has, so the file replays it as it was
  jobs.emplace_back([&] { writeText(dir / "resolved.yaml", resolvedReplayYaml(resolved)); });
  jobs.emplace_back([&] { writeText(dir / "metrics.json", replayMetricsJson(config, log, estimates, device)); });
  jobs.emplace_back([&] { writeText(dir / "summary.md", replaySummaryMarkdown(config, log, estimates, device, plots)); });
  parallelFor(jobs.size(), threads, [&](std::size_t i) { jobs[i](); });
  const double write_s = secondsSince(t0);

  writeText(dir / "timing.json",
            stageTimingJson("threads", threads, {},
                            {{"read_and_check", read_s}, {"estimate_and_score", estimate_s}, {"write_files", write_s}},
                            secondsSince(start)));
  folder.commit();

  ReplayResult result;
  result.folder = folder.target();
  result.summary = result.folder / "summary.md";
  for (const auto& p : plots) result.plots.push_back(result.folder / p);
  for (const ReplayEstimate& e : estimates) {
    if (e.score.invalid.samples > 0) {
      out << "  warning: " << e.result.spec.name << ": " << e.score.invalidText() << "; its attitude figures are not scores\n";
    }
    const eval::AttitudeMetrics& a = e.score.attitude;
    out << "  " << e.result.spec.name << ": total " << formatNumber("%.3f", a.total_rmse_deg) << " deg, heading "
        << formatNumber("%.3f", a.heading_rmse_deg) << " deg, inclination "
        << formatNumber("%.3f", a.inclination_rmse_deg) << " deg RMSE over " << a.samples_scored << " rows\n";
  }
  out << "done in " << formatNumber("%.2f", secondsSince(start)) << " s\n";
  out << "summary: " << result.summary.string() << "\n";
  result.estimates = std::move(estimates);
  return result;
}

}  // namespace imubench::app

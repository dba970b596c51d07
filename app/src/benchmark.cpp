#include "imubench/app/benchmark.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <ostream>

#include "imubench/app/csv.hpp"
#include "imubench/app/errors.hpp"
#include "imubench/app/log_reader.hpp"
#include "imubench/app/parallel.hpp"
#include "imubench/app/progress.hpp"
#include "imubench/app/replay_report.hpp"
#include "imubench/app/run_folder.hpp"
#include "imubench/core/format.hpp"
#include "imubench/eval/plot.hpp"

namespace fs = std::filesystem;

namespace imubench::app {
namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

/// One figure of a score, for the tables.
struct Metric {
  const char* key;    ///< CSV column
  const char* title;  ///< Markdown heading
  double (*of)(const ReplayScore&);
};

const std::vector<Metric>& metrics() {
  static const std::vector<Metric> kMetrics = {
      {"total_rmse_deg", "Total RMSE", [](const ReplayScore& s) { return s.attitude.total_rmse_deg; }},
      {"heading_rmse_deg", "Heading RMSE", [](const ReplayScore& s) { return s.attitude.heading_rmse_deg; }},
      {"inclination_rmse_deg", "Inclination RMSE", [](const ReplayScore& s) { return s.attitude.inclination_rmse_deg; }},
      {"heading_offset_deg", "Heading offset removed",
       [](const ReplayScore& s) { return s.offset_removed.heading_offset_deg; }},
      {"total_rmse_offset_removed_deg", "Total RMSE, heading offset removed",
       [](const ReplayScore& s) { return s.offset_removed.attitude.total_rmse_deg; }},
      {"heading_rmse_offset_removed_deg", "Heading RMSE, heading offset removed",
       [](const ReplayScore& s) { return s.offset_removed.attitude.heading_rmse_deg; }},
  };
  return kMetrics;
}

/// A row of the tables: an estimator (or the logger's own estimate) across the trials.
struct Row {
  std::string name, type;
  std::vector<const ReplayScore*> per_trial;  ///< nullptr where a trial has no such estimate
};

std::vector<Row> tableRows(const ReplayConfig& config, const BenchmarkResult& result) {
  std::vector<Row> out;
  for (std::size_t e = 0; e < config.estimators.size(); ++e) {
    Row row{config.estimators[e].name, config.estimators[e].typeName(), {}};
    for (const auto& trial : result.trials) row.per_trial.push_back(&trial.estimates[e].score);
    out.push_back(std::move(row));
  }
  const bool any_device = std::any_of(result.trials.begin(), result.trials.end(), [](const auto& t) { return t.device.has_value(); });
  if (any_device) {
    Row row{"device_estimate", "log", {}};
    for (const auto& trial : result.trials) row.per_trial.push_back(trial.device ? &*trial.device : nullptr);
    out.push_back(std::move(row));
  }
  return out;
}

/// The mean over trials (BROAD's summary); NaN if a trial lacks the figure or it is NaN there.
double meanOver(const Row& row, const Metric& metric) {
  double sum = 0.0;
  for (const ReplayScore* s : row.per_trial) sum += s != nullptr ? metric.of(*s) : std::nan("");
  return row.per_trial.empty() ? std::nan("") : sum / static_cast<double>(row.per_trial.size());
}

std::string cell(double x) { return std::isfinite(x) ? formatNumber("%.2f", x) : "n/a"; }

/// A trial's figure in the tables: "invalid" for a broken estimate (invalid_estimate_samples > 0).
std::string scoreCell(const ReplayScore* s, const Metric& metric) {
  if (s == nullptr) return "";
  return s->invalid.samples > 0 ? "invalid" : cell(metric.of(*s));
}

/// A row's mean in the tables: "invalid" if the estimate broke on any trial.
std::string meanCell(const Row& row, const Metric& metric) {
  const bool invalid = std::any_of(row.per_trial.begin(), row.per_trial.end(),
                                   [](const ReplayScore* s) { return s != nullptr && s->invalid.samples > 0; });
  return invalid ? "invalid" : cell(meanOver(row, metric));
}

/// Grouped bars of total RMSE per trial and the mean, with and without the heading offset. A
/// six-axis filter's heading can be off by 100 deg and more: the axis stops at 2.5 times the
/// median bar (if a bar is taller), whose value is then written on it.
void writeChart(const fs::path& path, const ReplayConfig& config, const BenchmarkResult& result) {
  const std::vector<Row> table = tableRows(config, result);
  eval::BarChart chart;
  chart.title = "Benchmark " + config.name + ": total RMSE per trial (BROAD's error definitions)";
  for (const auto& t : result.trials) chart.groups.push_back(t.name);
  chart.groups.push_back("mean");
  for (const Row& row : table) chart.series.push_back(row.name);
  for (const std::size_t m : {std::size_t{0}, std::size_t{4}}) {
    const Metric& metric = metrics()[m];
    eval::BarPanel panel;
    panel.y_label = m == 0 ? "total RMSE (deg)" : "offset removed (deg)";
    std::vector<double> all;
    for (const Row& row : table) {
      std::vector<double> values;
      for (const ReplayScore* s : row.per_trial) values.push_back(s != nullptr ? metric.of(*s) : std::nan(""));
      values.push_back(meanOver(row, metric));
      for (double v : values) {
        if (std::isfinite(v)) all.push_back(v);
      }
      panel.values.push_back(std::move(values));
    }
    if (!all.empty()) {
      std::sort(all.begin(), all.end());
      const double cap = 2.5 * all[all.size() / 2];
      if (all.back() > cap && cap > 0.0) panel.y_max = cap;
    }
    chart.panels.push_back(std::move(panel));
  }
  std::string error;
  if (!eval::writeBarChartPng(chart, path.string(), &error)) throw std::runtime_error(error);
}

}  // namespace

std::vector<fs::path> benchmarkLogs(const fs::path& folder) {
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) throw InputError(folder.string() + ": not a folder (benchmark takes a folder of logs)");
  std::vector<fs::path> logs;
  for (const auto& entry : fs::directory_iterator(folder, ec)) {
    const std::string name = entry.path().filename().string();
    const bool csv = name.ends_with(".csv") || name.ends_with(".csv.gz");
    if (csv && entry.is_regular_file(ec)) logs.push_back(entry.path());
  }
  if (ec) throw InputError(folder.string() + ": cannot list the folder: " + ec.message());
  if (logs.empty()) throw InputError(folder.string() + ": no *.csv or *.csv.gz log in the folder");
  std::sort(logs.begin(), logs.end());
  return logs;
}

void writeBenchmarkCsv(const fs::path& path, const ReplayConfig& config, const BenchmarkResult& result) {
  std::vector<std::string> columns = {"trial", "estimator", "type"};
  for (const Metric& m : metrics()) columns.emplace_back(m.key);
  columns.emplace_back("samples_scored");
  columns.emplace_back("invalid_estimate_samples");
  CsvWriter csv(path, columns);
  const std::vector<Row> table = tableRows(config, result);
  for (std::size_t t = 0; t < result.trials.size(); ++t) {
    for (const Row& row : table) {
      const ReplayScore* s = row.per_trial[t];
      if (s == nullptr) continue;
      csv << result.trials[t].name << row.name << row.type;
      for (const Metric& m : metrics()) csv << m.of(*s);
      csv << static_cast<double>(s->attitude.samples_scored) << static_cast<double>(s->invalid.samples);
      csv.endRow();
    }
  }
  for (const Row& row : table) {
    csv << "mean" << row.name << row.type;
    for (const Metric& m : metrics()) csv << meanOver(row, m);
    double samples = 0.0, invalid = 0.0;
    for (const ReplayScore* s : row.per_trial) {
      samples += s != nullptr ? static_cast<double>(s->attitude.samples_scored) : 0.0;
      invalid += s != nullptr ? static_cast<double>(s->invalid.samples) : 0.0;
    }
    csv << samples << invalid;
    csv.endRow();
  }
  csv.close();
}

std::string benchmarkMarkdown(const ReplayConfig& config, const fs::path& folder, const BenchmarkResult& result) {
  const std::vector<Row> table = tableRows(config, result);
  std::string md = "# Benchmark `" + config.name + "` on `" + folder.string() + "`\n\n";
  md += std::to_string(result.trials.size()) +
        " logs, scored with BROAD's protocol (error quaternion in the world frame; RMSE over the movement rows "
        "with a reference; docs/replay.md). The mean is over the trials of the per-trial RMSEs.\n\n";
  for (const Row& row : table) {
    for (std::size_t t = 0; t < row.per_trial.size(); ++t) {
      const ReplayScore* s = row.per_trial[t];
      if (s == nullptr || s->invalid.samples == 0) continue;
      md += "**`" + row.name + "` on `" + result.trials[t].name + "` gave " + s->invalidText() +
            "**: its figures there, and its means, are not scores and read \"invalid\".\n\n";
    }
  }
  md += "| estimator | type | total | heading | inclination | total, offset removed | heading, offset removed |\n"
        "|---|---|---|---|---|---|---|\n";
  for (const Row& row : table) {
    md += "| `" + row.name + "` | " + row.type + " | " + meanCell(row, metrics()[0]) + " | " +
          meanCell(row, metrics()[1]) + " | " + meanCell(row, metrics()[2]) + " | " + meanCell(row, metrics()[4]) +
          " | " + meanCell(row, metrics()[5]) + " |\n";
  }
  for (const std::size_t m : {std::size_t{0}, std::size_t{1}, std::size_t{2}, std::size_t{4}}) {
    md += "\n## " + std::string(metrics()[m].title) + " per trial (deg)\n\n| estimator |";
    for (const auto& t : result.trials) md += ' ' + t.name + " |";
    md += " mean |\n|---|";
    for (std::size_t i = 0; i <= result.trials.size(); ++i) md += "---|";
    md += "\n";
    for (const Row& row : table) {
      md += "| `" + row.name + "` |";
      for (const ReplayScore* s : row.per_trial) md += ' ' + scoreCell(s, metrics()[m]) + " |";
      md += ' ' + meanCell(row, metrics()[m]) + " |\n";
    }
  }
  md += "\n## Checks\n\n";
  for (const auto& t : result.trials) {
    md += "- `" + t.name + "`: " + std::to_string(t.warnings) + " warnings (trials/" + t.name + "/metrics.json)\n";
  }
  return md;
}

BenchmarkResult runBenchmark(const ReplayConfig& config, const fs::path& folder, const BenchmarkOptions& options,
                             std::ostream& out, std::ostream& err) {
  const auto start = Clock::now();
  const std::vector<fs::path> paths = benchmarkLogs(folder);
  const unsigned jobs = options.jobs > 0 ? options.jobs : hardwareThreads();
  RunFolder run_folder(options.out_dir, options.force);
  const std::size_t n_logs = paths.size(), n_est = config.estimators.size();
  Progress progress(err, "benchmark", n_logs + n_logs * n_est, options.live_progress);

  // every log first: a bad one stops the benchmark before anything runs, with all their problems
  auto t0 = Clock::now();
  std::vector<RecordedLog> logs(n_logs);
  std::vector<std::vector<std::string>> problems(n_logs);
  parallelFor(n_logs, jobs, [&](std::size_t i) {
    try {
      logs[i] = readLog(paths[i], config.log, config.checks);
    } catch (const InputError& e) {
      problems[i] = e.messages();
    }
    progress.advance();
  });
  std::vector<std::string> all_problems;
  for (const auto& p : problems) all_problems.insert(all_problems.end(), p.begin(), p.end());
  if (!all_problems.empty()) {
    progress.finish();
    throw InputError(all_problems);
  }
  const double read_s = secondsSince(t0);

  // every (log, estimator) pair, scores only
  t0 = Clock::now();
  std::vector<ReplayConfig> configs(n_logs);  // each log's environment applied
  for (std::size_t i = 0; i < n_logs; ++i) configs[i] = configForLog(config, logs[i]);
  BenchmarkResult result;
  result.trials.resize(n_logs);
  for (std::size_t i = 0; i < n_logs; ++i) {
    result.trials[i].name = logStem(paths[i]);
    result.trials[i].estimates.resize(n_est);
    result.trials[i].device = scoreDeviceEstimate(logs[i], config.evaluation);
    result.trials[i].warnings = logs[i].checks.count(Severity::kWarning);
  }
  parallelFor(n_logs * n_est, jobs, [&](std::size_t job) {
    const std::size_t i = job / n_est, e = job % n_est;
    result.trials[i].estimates[e] = replayEstimator(configs[i].estimators[e], logs[i], config.evaluation, false);
    progress.advance();
  });
  progress.finish();
  const double estimate_s = secondsSince(t0);

  t0 = Clock::now();
  const fs::path dir = run_folder.dir();
  for (std::size_t i = 0; i < n_logs; ++i) {
    const fs::path trial_dir = dir / "trials" / result.trials[i].name;
    fs::create_directories(trial_dir);
    writeText(trial_dir / "metrics.json",
              replayMetricsJson(configs[i], logs[i], result.trials[i].estimates, result.trials[i].device));
    ReplayConfig resolved = configs[i];
    resolved.log = logs[i].layout;
    writeText(trial_dir / "resolved.yaml", resolvedReplayYaml(resolved));
  }
  writeBenchmarkCsv(dir / "benchmark.csv", config, result);
  writeText(dir / "benchmark.md", benchmarkMarkdown(config, folder, result));
  writeChart(dir / "benchmark.png", config, result);
  writeText(dir / "resolved.yaml", resolvedReplayYaml(config));
  const double write_s = secondsSince(t0);

  std::size_t rows = 0;
  for (const auto& log : logs) rows += log.rows();
  writeText(dir / "timing.json",
            stageTimingJson("jobs", jobs,
                            {{"logs", static_cast<std::int64_t>(n_logs)}, {"rows", static_cast<std::int64_t>(rows)}},
                            {{"read_and_check", read_s}, {"estimate_and_score", estimate_s}, {"write_files", write_s}},
                            secondsSince(start)));
  run_folder.commit();
  result.folder = run_folder.target();

  out << "imubench benchmark: " << n_logs << " logs x " << n_est << " estimators in "
      << formatNumber("%.1f", secondsSince(start)) << " s (" << jobs << " jobs) -> " << result.folder.string() << "\n";
  out << "mean over the trials (total / heading / inclination RMSE, deg):\n";
  for (const Row& row : tableRows(config, result)) {
    out << "  " << row.name << ": " << cell(meanOver(row, metrics()[0])) << " / " << cell(meanOver(row, metrics()[1]))
        << " / " << cell(meanOver(row, metrics()[2])) << "  (offset removed: " << cell(meanOver(row, metrics()[4]))
        << " / " << cell(meanOver(row, metrics()[5])) << ")\n";
  }
  for (const auto& t : result.trials) {
    if (t.warnings > 0) {
      err << "warning: " << t.name << ": " << t.warnings << " check warnings (trials/" << t.name << "/metrics.json)\n";
    }
  }
  out << "table: " << (result.folder / "benchmark.md").string() << "\n";
  return result;
}

}  // namespace imubench::app

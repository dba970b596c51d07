// `imubench replay` and `imubench benchmark` on the BROAD excerpt: the run folder, estimates one
// row per log row that re-score to metrics.json, replay and benchmark writing the same bytes,
// results independent of the thread count, a log in another layout replaying to the same errors,
// and bad configs and logs refused with exit 2 and nothing written.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "imubench/app/csv.hpp"
#include "imubench/app/replay_config.hpp"
#include "imubench/eval/attitude_error.hpp"
#include "log_test_support.hpp"
#include "test_support.hpp"

namespace imubench::app::test {
namespace {

const std::string kConfig = R"(name: excerpt_test
estimators:
  - {name: paper, type: paper}
  - {name: mahony_broad, type: mahony9_raw, params: {kp_per_s: 0.74, ki_per_s2: 0.0012}}
  - {name: madgwick6, type: madgwick6}
)";

/// The layout of otherLayout() (log_test_support.hpp) in YAML.
const std::string kOtherLayout = R"(log:
  delimiter: semicolon
  time: {column: time_ms, unit: ms}
  gyr: {columns: [1, 2, 3], unit: deg/s}
  acc: {columns: [ax, ay, az], unit: g}
  mag: {columns: [mx, my, mz], unit: mG}
  body_from_logger: [x, -y, -z]
  reference: {columns: [yaw, pitch, roll], format: euler, euler_sequence: zyx, euler_unit: deg, frame: ned}
  position: none
  movement: {column: moving}
  phase: {column: phase}
  device_estimate: {columns: [dx, dy, dz, dw], format: quaternion_xyzw, frame: ned}
)";

class Replay : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = scratchDir();
    config_ = dir_ / "config.yaml";
    writeFile(config_, kConfig);
  }

  CliResult replay(const fs::path& log, const fs::path& out, std::vector<std::string> extra = {}) {
    std::vector<std::string> args = {"replay", log.string(), "--config", config_.string(), "--out", out.string()};
    args.insert(args.end(), extra.begin(), extra.end());
    return cli(args);
  }

  /// Runs a command that must fail with exit 2 and write nothing into the scratch folder's out.
  std::string badInput(const std::vector<std::string>& args) {
    const CliResult r = cli(args);
    EXPECT_EQ(r.code, kExitBadInput) << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "out"));
    for (const auto& entry : fs::directory_iterator(dir_)) {
      EXPECT_EQ(entry.path().filename().string().find("out."), std::string::npos) << "left behind: " << entry.path();
    }
    return r.err;
  }

  fs::path dir_, config_;
};

TEST_F(Replay, WritesARunFolderWhoseEstimatesRescoreToItsMetrics) {
  const CliResult r = replay(excerptPath(), dir_ / "out");
  ASSERT_EQ(r.code, kExitOk) << r.err;
  for (const char* file : {"metrics.json", "summary.md", "resolved.yaml", "timing.json", "est_paper.csv",
                           "est_mahony_broad.csv", "est_madgwick6.csv", "attitude_error.png", "euler_paper.png"}) {
    EXPECT_TRUE(fs::exists(dir_ / "out" / file)) << file;
  }
  // one estimate row per log row, in the log's order: any tool can score it against the log
  const CsvTable est = readCsv(dir_ / "out" / "est_mahony_broad.csv");
  const CsvCells log = excerptCells();
  ASSERT_EQ(est.rows.size(), log.rows.size());
  const std::vector<double> t = est.numbers("t"), w = est.numbers("q_w"), x = est.numbers("q_x"),
                            y = est.numbers("q_y"), z = est.numbers("q_z");
  std::vector<Eigen::Quaterniond> q_est, q_ref;
  std::vector<std::uint8_t> movement;
  for (std::size_t k = 0; k < log.rows.size(); ++k) {
    ASSERT_EQ(t[k], log.number(k, "t"));
    q_est.emplace_back(w[k], x[k], y[k], z[k]);
    q_ref.emplace_back(log.number(k, "q_w"), log.number(k, "q_x"), log.number(k, "q_y"), log.number(k, "q_z"));
    movement.push_back(log.number(k, "movement") != 0.0 ? 1 : 0);
  }
  const eval::AttitudeMetrics m = eval::scoreAttitude(q_est, q_ref, movement);
  const std::string json = readFile(dir_ / "out" / "metrics.json");
  EXPECT_NEAR(metric(json, "mahony_broad", "total_rmse_deg"), m.total_rmse_deg, 1e-9);
  EXPECT_NEAR(metric(json, "mahony_broad", "heading_rmse_deg"), m.heading_rmse_deg, 1e-9);
  EXPECT_NEAR(metric(json, "mahony_broad", "inclination_rmse_deg"), m.inclination_rmse_deg, 1e-9);
  EXPECT_EQ(metric(json, "mahony_broad", "samples_scored"), 1927.0);
  EXPECT_NE(json.find("\"log_file\": \"broad_07_excerpt.csv.gz\""), std::string::npos);
  EXPECT_NE(json.find("\"mag_effective_rate_hz\": "), std::string::npos);
  EXPECT_NE(json.find("\"phases\": {\n"), std::string::npos);
  // the note on the held magnetometer is printed and kept
  EXPECT_NE(r.out.find("note: " + excerptPath().string() + ":8-9, 14-15"), std::string::npos) << r.out;
  EXPECT_NE(json.find("\"message\": \"broad_07_excerpt.csv.gz:8-9, 14-15"), std::string::npos);
}

TEST_F(Replay, ResolvedConfigReproducesTheReplay) {
  ASSERT_EQ(replay(excerptPath(), dir_ / "a", {"--no-plots"}).code, kExitOk);
  config_ = dir_ / "a" / "resolved.yaml";
  const CliResult r = replay(excerptPath(), dir_ / "b", {"--no-plots"});
  ASSERT_EQ(r.code, kExitOk) << r.err;
  EXPECT_EQ(readFile(dir_ / "a" / "metrics.json"), readFile(dir_ / "b" / "metrics.json"));
  EXPECT_EQ(readFile(dir_ / "a" / "resolved.yaml"), readFile(dir_ / "b" / "resolved.yaml"));
}

TEST_F(Replay, BenchmarkWritesTheReplaysBytesWhateverTheJobs) {
  fs::create_directories(dir_ / "logs");
  fs::copy_file(excerptPath(), dir_ / "logs" / "a_trial.csv.gz");
  excerptCells().write(dir_ / "logs" / "b_trial.csv");
  ASSERT_EQ(replay(dir_ / "logs" / "a_trial.csv.gz", dir_ / "replay_a", {"--no-plots", "--threads", "2"}).code, kExitOk);
  ASSERT_EQ(replay(dir_ / "logs" / "b_trial.csv", dir_ / "replay_b", {"--no-plots", "--threads", "1"}).code, kExitOk);
  const CliResult one = cli({"benchmark", (dir_ / "logs").string(), "--config", config_.string(), "--out",
                             (dir_ / "bench1").string(), "--jobs", "1"});
  ASSERT_EQ(one.code, kExitOk) << one.err;
  const CliResult two = cli({"benchmark", (dir_ / "logs").string(), "--config", config_.string(), "--out",
                             (dir_ / "bench2").string(), "--jobs", "2"});
  ASSERT_EQ(two.code, kExitOk) << two.err;
  EXPECT_EQ(readFile(dir_ / "bench1" / "trials" / "a_trial" / "metrics.json"), readFile(dir_ / "replay_a" / "metrics.json"));
  EXPECT_EQ(readFile(dir_ / "bench1" / "trials" / "b_trial" / "metrics.json"), readFile(dir_ / "replay_b" / "metrics.json"));
  for (const char* file : {"benchmark.csv", "benchmark.md", "trials/a_trial/metrics.json", "trials/b_trial/metrics.json"}) {
    EXPECT_EQ(readFile(dir_ / "bench1" / file), readFile(dir_ / "bench2" / file)) << file;
  }
  EXPECT_TRUE(fs::exists(dir_ / "bench1" / "benchmark.png"));
  // the table holds the replays' numbers, written the same way
  const CsvTable table = readCsv(dir_ / "bench1" / "benchmark.csv");
  const std::string json = readFile(dir_ / "replay_a" / "metrics.json");
  bool found = false;
  for (const auto& row : table.rows) {
    if (row[0] == "a_trial" && row[1] == "mahony_broad") {
      found = true;
      EXPECT_EQ(row[3], formatDouble(metric(json, "mahony_broad", "total_rmse_deg")));
    }
  }
  EXPECT_TRUE(found);
  // the two trials are the same data: the mean equals each
  for (const auto& row : table.rows) {
    if (row[0] == "mean" && row[1] == "paper") {
      EXPECT_EQ(row[3], formatDouble(metric(json, "paper", "total_rmse_deg")));
    }
  }
  EXPECT_NE(one.out.find("paper: "), std::string::npos) << one.out;
  EXPECT_NE(one.err.find("benchmark: 8/8 (100%)"), std::string::npos) << one.err;  // 2 reads + 2 x 3 estimators
}

TEST_F(Replay, ABrokenEstimatorIsFlaggedNotScored) {
  // beta 1e300 drives madgwick6 to zero quaternions; a replay and a benchmark said nothing of it
  writeFile(config_, kConfig + "  - {name: broken, type: madgwick6, params: {beta_radps: 1e300}}\n");
  const CliResult r = replay(excerptPath(), dir_ / "out", {"--no-plots"});
  ASSERT_EQ(r.code, kExitOk) << r.err;
  EXPECT_NE(r.out.find("warning: broken: "), std::string::npos) << r.out;
  const std::string json = readFile(dir_ / "out" / "metrics.json");
  const auto block = json.find("\"broken\": {");
  ASSERT_NE(block, std::string::npos);
  EXPECT_NE(json.find("\"estimates_valid\": false", block), std::string::npos);
  EXPECT_GT(metric(json, "broken", "invalid_estimate_samples"), 100.0);
  EXPECT_TRUE(std::isnan(metric(json, "broken", "total_rmse_deg")));
  EXPECT_EQ(metric(json, "paper", "invalid_estimate_samples"), 0.0);
  EXPECT_NE(json.find("\"estimates_valid\": true"), std::string::npos);
  const std::string md = readFile(dir_ / "out" / "summary.md");
  EXPECT_NE(md.find("**`broken` gave "), std::string::npos) << md;
  EXPECT_NE(md.find("| `broken` | invalid | invalid |"), std::string::npos) << md;
  EXPECT_EQ(md.find("**`paper` gave"), std::string::npos) << md;

  fs::create_directories(dir_ / "logs");
  fs::copy_file(excerptPath(), dir_ / "logs" / "a_trial.csv.gz");
  const CliResult b = cli({"benchmark", (dir_ / "logs").string(), "--config", config_.string(), "--out",
                           (dir_ / "bench").string(), "--jobs", "1"});
  ASSERT_EQ(b.code, kExitOk) << b.err;
  EXPECT_TRUE(std::isnan(metric(json, "broken", "heading_offset_deg")));
  const std::string bench_md = readFile(dir_ / "bench" / "benchmark.md");
  EXPECT_NE(bench_md.find("**`broken` on `a_trial` gave "), std::string::npos) << bench_md;
  EXPECT_NE(bench_md.find("| `broken` | madgwick6 | invalid | invalid |"), std::string::npos) << bench_md;
  const CsvTable table = readCsv(dir_ / "bench" / "benchmark.csv");
  ASSERT_EQ(table.header.back(), "invalid_estimate_samples");
  for (const auto& row : table.rows) {
    EXPECT_EQ(row.back() != "0", row[1] == "broken") << row[0] << " " << row[1] << ": " << row.back();
  }
}

TEST_F(Replay, ALogInAnotherLayoutReplaysToTheSameErrors) {
  otherLayout(excerptCells()).write(dir_ / "other.csv", ';');
  writeFile(config_, kConfig + kOtherLayout);
  const CliResult other = replay(dir_ / "other.csv", dir_ / "other", {"--no-plots"});
  ASSERT_EQ(other.code, kExitOk) << other.err;
  writeFile(config_, kConfig);
  ASSERT_EQ(replay(excerptPath(), dir_ / "broad", {"--no-plots"}).code, kExitOk);
  const std::string a = readFile(dir_ / "other" / "metrics.json"), b = readFile(dir_ / "broad" / "metrics.json");
  for (const char* estimator : {"paper", "mahony_broad", "madgwick6"}) {
    for (const char* key : {"total_rmse_deg", "heading_rmse_deg", "inclination_rmse_deg", "samples_scored"}) {
      EXPECT_NEAR(metric(a, estimator, key), metric(b, estimator, key), 1e-6) << estimator << " " << key;
    }
  }
  // the logger's own estimate is the reference itself here: no error
  const auto device = a.find("\"device_estimate\": {");
  ASSERT_NE(device, std::string::npos);
  EXPECT_LT(numberAfter(a, device, "total_rmse_deg"), 1e-6);
  EXPECT_NE(readFile(dir_ / "other" / "resolved.yaml").find("unit: deg/s"), std::string::npos);
  EXPECT_NE(a.find("\"still\": {"), std::string::npos) << "split by the phase column's labels";
}

TEST_F(Replay, ALogWithoutAReferenceIsReplayedButNotScored) {
  CsvCells csv = excerptCells();
  for (auto& row : csv.rows) row.resize(10);
  csv.header.resize(10);
  csv.write(dir_ / "imu.csv");
  const CliResult r = replay(dir_ / "imu.csv", dir_ / "out", {"--no-plots"});
  ASSERT_EQ(r.code, kExitOk) << r.err;
  EXPECT_TRUE(std::isnan(metric(readFile(dir_ / "out" / "metrics.json"), "paper", "total_rmse_deg")));
  EXPECT_NE(readFile(dir_ / "out" / "summary.md").find("no reference orientation: nothing is scored"), std::string::npos);
  EXPECT_EQ(readCsv(dir_ / "out" / "est_paper.csv").rows.size(), 2500u);
}

TEST_F(Replay, TheDefaultConfigRunsEveryTypeThatNeedsNoFit) {
  const CliResult r = cli({"replay", excerptPath().string(), "--out", (dir_ / "out").string(), "--no-plots"});
  ASSERT_EQ(r.code, kExitOk) << r.err;
  const std::string json = readFile(dir_ / "out" / "metrics.json");
  for (const char* name : {"paper", "mahony6", "mahony9_raw", "madgwick6", "madgwick9_raw"}) {
    EXPECT_FALSE(std::isnan(metric(json, name, "total_rmse_deg"))) << name;
  }
  EXPECT_EQ(json.find("mahony9_ellipsoid"), std::string::npos);
}

TEST_F(Replay, HelpAndUsage) {
  EXPECT_NE(cli({"replay", "--help"}).out.find("usage: imubench replay LOG"), std::string::npos);
  EXPECT_NE(cli({"benchmark", "--help"}).out.find("usage: imubench benchmark FOLDER"), std::string::npos);
  EXPECT_NE(cli({"--help"}).out.find("replay LOG"), std::string::npos);
  EXPECT_NE(badInput({"replay"}).find("missing LOG (see imubench replay --help)"), std::string::npos);
  EXPECT_NE(badInput({"replay", excerptPath().string(), "--threads", "0"}).find("--threads 0: expected an integer >= 1"),
            std::string::npos);
  EXPECT_NE(badInput({"benchmark", (dir_ / "nothing").string()}).find("not a folder"), std::string::npos);
  fs::create_directories(dir_ / "empty");
  EXPECT_NE(badInput({"benchmark", (dir_ / "empty").string()}).find("no *.csv or *.csv.gz log"), std::string::npos);
}

TEST_F(Replay, BadConfigsNameFileLineKeyAndTheValidSet) {
  const std::string file = config_.string();
  auto expect = [&](const std::string& text, const std::string& message) {
    writeFile(config_, text);
    const std::string err = badInput({"replay", excerptPath().string(), "--config", file, "--out", (dir_ / "out").string()});
    EXPECT_NE(err.find(message), std::string::npos) << err;
  };
  expect(kConfig + "evaluaton: {}\n", file + ":6:1: evaluaton: unknown key (valid keys: checks, description, environment, estimators, evaluation, log, name)");
  expect(kConfig + "log: {gyr: {unit: dps}}\n", file + ":6:19: log.gyr.unit = dps: must be one of: rad/s, deg/s");
  expect(kConfig + "log: {body_from_logger: [x, y, -z]}\n",
         file + ":6:25: log.body_from_logger = [x, y, -z]: is a reflection (det -1)");
  expect(kConfig + "log: {reference: {format: euler, columns: [a, b, c], euler_sequence: xxz}}\n",
         "log.reference.euler_sequence = xxz: no axis twice in a row");
  expect(kConfig + "log: {time: {column: t, rate_hz: 100}}\n", "log.time: give either column (the log's times) or rate_hz");
  expect(kConfig + "checks: {max_step_periods: 0.5}\n", file + ":6:28: checks.max_step_periods = 0.5: must be > 1");
  expect(kConfig + "  - {name: ell, type: mahony9_ellipsoid}\n",
         file + ":6:23: estimators[3].type = mahony9_ellipsoid: needs the ellipsoid fit of a simulated run's hand-held window");
  expect("estimators: []\n", "estimators: expected a non-empty list");
  EXPECT_NE(badInput({"replay", excerptPath().string(), "--config", (dir_ / "none.yaml").string()})
                .find("none.yaml: cannot read the config file"),
            std::string::npos);
}

TEST_F(Replay, BadLogsAndOutputFoldersWriteNothing) {
  CsvCells csv = excerptCells();
  csv.cell(10, "t") = csv.cell(9, "t");
  csv.write(dir_ / "bad.csv");
  const std::string err = badInput({"replay", (dir_ / "bad.csv").string(), "--out", (dir_ / "out").string()});
  EXPECT_NE(err.find((dir_ / "bad.csv").string() + ":12: t = 24.5315 s is not after the previous row's"), std::string::npos) << err;
  EXPECT_NE(err.find("1 error; nothing was run"), std::string::npos) << err;
  // a benchmark refuses the whole folder, naming the bad log
  fs::create_directories(dir_ / "logs");
  fs::copy_file(excerptPath(), dir_ / "logs" / "good.csv.gz");
  fs::copy_file(dir_ / "bad.csv", dir_ / "logs" / "bad.csv");
  const std::string bench = badInput({"benchmark", (dir_ / "logs").string(), "--out", (dir_ / "out").string()});
  EXPECT_NE(bench.find("bad.csv:12: t = 24.5315 s"), std::string::npos) << bench;
  // an existing output folder is not replaced without --force
  fs::create_directories(dir_ / "out");
  const CliResult r = replay(excerptPath(), dir_ / "out", {"--no-plots"});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_NE(r.err.find("output folder already exists (use --force"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::is_empty(dir_ / "out"));
}

TEST(ReplayConfigFiles, DocsListEveryParameterAndTheBroadConfigParses) {
  const fs::path root(IMUBENCH_SOURCE_DIR);
  EXPECT_NE(readFile(root / "docs" / "replay.md").find(replayParametersMarkdown()), std::string::npos)
      << "docs/replay.md is stale: regenerate its last section with `imubench params --replay`";
  const ReplayConfig c = loadReplayConfig(root / "scenarios" / "broad_benchmark.yaml");
  std::vector<std::string> names;
  for (const auto& e : c.estimators) names.push_back(e.name);
  for (const char* name : {"paper", "mahony9_raw", "madgwick9_raw", "mahony6", "madgwick6", "mahony_broad",
                           "madgwick_broad"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), name), names.end()) << name;
  }
  for (const auto& e : c.estimators) {
    if (e.name == "mahony_broad") {
      EXPECT_EQ(std::get<Mahony9RawType>(e.type).params.kp, 0.74);
      EXPECT_EQ(std::get<Mahony9RawType>(e.type).params.ki, 0.0012);
    }
    if (e.name == "madgwick_broad") {
      EXPECT_EQ(std::get<Madgwick9RawType>(e.type).params.beta, 0.12);
    }
  }
}

}  // namespace
}  // namespace imubench::app::test

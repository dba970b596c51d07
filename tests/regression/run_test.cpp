// End-to-end runs of a 20 s scenario through the CLI: identical files for identical runs
// (whatever the thread count), metrics.json equal to what is recomputed from the CSVs with the
// definitions, resolved.yaml reproducing the run, --force and --seed.

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "../cli/test_support.hpp"
#include "imubench/app/csv.hpp"
#include "imubench/app/scenario.hpp"
#include "imubench/eval/attitude_error.hpp"
#include "imubench/eval/stop_deviation.hpp"

namespace imubench::app::test {
namespace {

class ShortRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = new fs::path(fs::temp_directory_path() / ("imubench_regression_" + std::to_string(::getpid())));
    fs::remove_all(*root_);
    fs::create_directories(*root_);
    writeFile(*root_ / "short.yaml", kShortScenario);
    run("a", {"--threads", "2"});
  }
  static void TearDownTestSuite() {
    fs::remove_all(*root_);
    delete root_;
  }

  static CliResult run(const std::string& out, std::vector<std::string> extra, const fs::path& scenario = {}) {
    std::vector<std::string> args = {"run", (scenario.empty() ? *root_ / "short.yaml" : scenario).string(), "--out",
                                     (*root_ / out).string()};
    args.insert(args.end(), extra.begin(), extra.end());
    CliResult r = cli(args);
    EXPECT_EQ(r.code, kExitOk) << r.err;
    return r;
  }

  static std::set<std::string> files(const fs::path& dir) {
    std::set<std::string> names;
    for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
    return names;
  }

  /// Every file of both folders except timing.json is byte-identical.
  static void expectSameFiles(const fs::path& a, const fs::path& b) {
    const auto names = files(a);
    EXPECT_EQ(names, files(b));
    for (const auto& name : names) {
      if (name == "timing.json") continue;
      EXPECT_TRUE(readFile(a / name) == readFile(b / name)) << name << " differs";
    }
  }

  static fs::path* root_;
};

fs::path* ShortRun::root_ = nullptr;

TEST_F(ShortRun, WritesTheDocumentedFiles) {
  const auto names = files(*root_ / "a");
  for (const char* f : {"imu.csv", "truth.csv", "est_paper.csv", "est_mahony6.csv", "est_madgwick9_raw.csv",
                        "metrics.json", "summary.md", "resolved.yaml", "timing.json", "heading_deviation.png",
                        "euler_paper.png", "field_norm.png", "trust.png", "gyro_bias.png"}) {
    EXPECT_TRUE(names.count(f)) << f;
  }
  const CsvTable truth = readCsv(*root_ / "a" / "truth.csv");
  EXPECT_EQ(truth.header, (std::vector<std::string>{"t", "q_w", "q_x", "q_y", "q_z", "omega_x", "omega_y", "omega_z",
                                                    "f_x", "f_y", "f_z", "h_x", "h_y", "h_z", "p_x", "p_y", "p_z",
                                                    "phase", "disturbance", "temperature_degC", "saturated"}));
  EXPECT_EQ(truth.rows.size(), 2001u);  // 20 s at 100 Hz, both ends
  const CsvTable imu = readCsv(*root_ / "a" / "imu.csv");
  EXPECT_EQ(imu.header, (std::vector<std::string>{"t", "gyr_x", "gyr_y", "gyr_z", "acc_x", "acc_y", "acc_z", "mag_x",
                                                  "mag_y", "mag_z"}));
  const CsvTable est = readCsv(*root_ / "a" / "est_paper.csv");
  EXPECT_EQ((std::vector<std::string>(est.header.begin(), est.header.begin() + 6)),
            (std::vector<std::string>{"t", "q_w", "q_x", "q_y", "q_z", "heading_deg"}));
  EXPECT_NO_THROW(est.columnIndex("field_norm_uT"));
  const std::string summary = readFile(*root_ / "a" / "summary.md");
  EXPECT_NE(summary.find("| paper table 3 | 670 s | 117 | this paper, 9-axis | 0° | -0.42° |"), std::string::npos)
      << summary;
}

TEST_F(ShortRun, IdenticalRunsGiveIdenticalFilesWhateverTheThreadCount) {
  run("b", {"--threads", "2"});
  run("c", {"--threads", "1"});
  expectSameFiles(*root_ / "a", *root_ / "b");
  expectSameFiles(*root_ / "a", *root_ / "c");
}

TEST_F(ShortRun, MetricsEqualWhatTheCsvFilesGive) {
  const fs::path dir = *root_ / "a";
  const std::string json = readFile(dir / "metrics.json");
  const CsvTable truth = readCsv(dir / "truth.csv");
  const auto t = truth.numbers("t");
  const auto tw = truth.numbers("q_w"), tx = truth.numbers("q_x"), ty = truth.numbers("q_y"), tz = truth.numbers("q_z");
  std::vector<Phase> phase;
  for (const auto& name : truth.texts("phase")) {
    Phase p = Phase::kRest;
    for (Phase candidate : {Phase::kRest, Phase::kHandheld, Phase::kPlace, Phase::kDeskRotation, Phase::kPause}) {
      if (phaseName(candidate) == name) p = candidate;
    }
    phase.push_back(p);
  }
  eval::EvalParams params;
  params.warmup_s = 7;
  params.stop_trim_s = 0.5;
  params.min_stop_duration_s = 1.5;
  for (const std::string name : {"paper", "mahony6", "madgwick9_raw"}) {
    const CsvTable est = readCsv(dir / ("est_" + name + ".csv"));
    const auto w = est.numbers("q_w"), x = est.numbers("q_x"), y = est.numbers("q_y"), z = est.numbers("q_z");
    ASSERT_EQ(w.size(), t.size());
    // heading RMSE straight from evaluation.md: q_e = q_est * q_true^-1, 2 atan(|z/w|), t >= warmup
    double sum = 0.0;
    int n = 0;
    std::vector<Eigen::Quaterniond> q_est, q_true;
    for (std::size_t k = 0; k < t.size(); ++k) {
      q_est.emplace_back(w[k], x[k], y[k], z[k]);
      q_true.emplace_back(tw[k], tx[k], ty[k], tz[k]);
      if (t[k] - t[0] < params.warmup_s) continue;
      const Eigen::Quaterniond e = q_est.back().normalized() * q_true.back().normalized().conjugate();
      const double h = 2.0 * std::atan(std::abs(e.z() / e.w()));
      sum += h * h;
      ++n;
    }
    EXPECT_EQ(n, 1301);  // 7 s .. 20 s
    EXPECT_NEAR(metric(json, name, "heading_rmse_deg"), std::sqrt(sum / n) * kRadToDeg, 1e-9) << name;
    // the stop deviations through the eval functions: the run's to 1e-9 (the quaternions in the
    // files carry 12 significant digits)
    std::vector<double> heading_signed_rad;
    for (std::size_t k = 0; k < t.size(); ++k) {
      heading_signed_rad.push_back(eval::attitudeError(q_est[k], q_true[k]).heading_signed_rad);
    }
    const auto stops = eval::stopDeviation(t, phase, heading_signed_rad, params);
    ASSERT_TRUE(stops.valid) << stops.note;
    EXPECT_NEAR(metric(json, name, "final_heading_deviation_deg"), stops.final_deviation_deg, 1e-9) << name;
    EXPECT_NEAR(metric(json, name, "max_abs_heading_deviation_deg"), stops.max_abs_deviation_deg, 1e-9) << name;
    EXPECT_NEAR(metric(json, name, "drift_rate_deg_per_min"), stops.drift_rate_deg_per_min, 1e-9) << name;
    EXPECT_EQ(metric(json, name, "stops"), static_cast<double>(stops.stops.size())) << name;
    // the reference stop (7-11 s) and one cycle 11-17 s whose pause is stretched to end at until_s
    EXPECT_EQ(stops.stops.size(), 2u);
  }
}

TEST_F(ShortRun, ResolvedYamlReproducesTheRun) {
  const fs::path resolved = *root_ / "a" / "resolved.yaml";
  const std::string text = readFile(resolved);
  // a fixed point: parse and write again gives the same text, equal to the original's
  EXPECT_EQ(resolvedYaml(parseScenario(text, "resolved.yaml")), text);
  EXPECT_EQ(resolvedYaml(parseScenario(kShortScenario, "short.yaml")), text);
  EXPECT_NE(text.find("noise_density_dps_per_rthz: 0.007  # deg/s/sqrt(Hz), >= 0"), std::string::npos) << text;
  // and running it gives the same files
  run("from_resolved", {}, resolved);
  expectSameFiles(*root_ / "a", *root_ / "from_resolved");
}

TEST_F(ShortRun, ForceReplacesAndSeedOverrides) {
  run("d", {"--no-plots"});
  const CliResult r = run("d", {"--force", "--seed", "8", "--no-plots"});
  EXPECT_NE(r.out.find("seed 8"), std::string::npos) << r.out;
  const std::string json = readFile(*root_ / "d" / "metrics.json");
  EXPECT_NE(json.find("\"seed\": 8,"), std::string::npos);
  EXPECT_NE(readFile(*root_ / "d" / "resolved.yaml").find("seed: 8"), std::string::npos);
  EXPECT_NE(metric(json, "mahony6", "heading_rmse_deg"),
            metric(readFile(*root_ / "a" / "metrics.json"), "mahony6", "heading_rmse_deg"));
  EXPECT_FALSE(fs::exists(*root_ / "d" / "heading_deviation.png"));
}

}  // namespace
}  // namespace imubench::app::test

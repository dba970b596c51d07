// The calibration figures of a short run (evaluation.md, "Magnetometer calibration") recomputed
// from the CSV files with the definitions written out here, against metrics.json. The scenario has
// a magnetometer misalignment, so the reference must be the effective soft iron W R_mis.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "../cli/test_support.hpp"
#include "imubench/app/csv.hpp"
#include "imubench/magfit/ellipsoid_fit.hpp"

namespace imubench::app::test {
namespace {

constexpr double kPi = 3.14159265358979323846;

class CalibrationRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = new fs::path(fs::temp_directory_path() / ("imubench_calibration_run_" + std::to_string(::getpid())));
    fs::remove_all(*root_);
    fs::create_directories(*root_);
    writeFile(*root_ / "short.yaml",
              replaced(kShortScenario, "    noise_density_uT_per_rthz: 0.03\n",
                       "    noise_density_uT_per_rthz: 0.03\n    misalignment_deg: [2, -1, 3]\n"));
    const CliResult r = cli({"run", (*root_ / "short.yaml").string(), "--out", (*root_ / "a").string()});
    ASSERT_EQ(r.code, kExitOk) << r.err;
  }
  static void TearDownTestSuite() {
    fs::remove_all(*root_);
    delete root_;
  }

  /// estimators.<estimator>.<key>.<sub> of metrics.json.
  static double subMetric(const std::string& json, const std::string& estimator, const std::string& key,
                          const std::string& sub) {
    const auto block = json.find("\"" + estimator + "\": {", json.find("\"estimators\""));
    const auto at = json.find("\"" + key + "\": {", block);
    EXPECT_NE(at, std::string::npos) << key;
    const auto value = json.find("\"" + sub + "\": ", at) + sub.size() + 4;
    return std::stod(json.substr(value, json.find_first_of(",\n}", value) - value));
  }

  /// columns <prefix>x<suffix>, <prefix>y<suffix>, <prefix>z<suffix> as vectors
  static std::vector<Eigen::Vector3d> vectors(const CsvTable& table, const std::string& prefix,
                                              const std::string& suffix = "") {
    const auto x = table.numbers(prefix + "x" + suffix), y = table.numbers(prefix + "y" + suffix),
               z = table.numbers(prefix + "z" + suffix);
    std::vector<Eigen::Vector3d> v;
    for (std::size_t k = 0; k < x.size(); ++k) v.emplace_back(x[k], y[k], z[k]);
    return v;
  }

  /// population std of |v| relative to its mean
  static double stdRel(const std::vector<Eigen::Vector3d>& v) {
    double mean = 0.0, sq = 0.0;
    for (const auto& x : v) mean += x.norm() / static_cast<double>(v.size());
    for (const auto& x : v) sq += (x.norm() - mean) * (x.norm() - mean);
    return std::sqrt(sq / static_cast<double>(v.size())) / mean;
  }

  /// The scenario's effective soft iron W R_mis, R_mis = exp([r]x) with r = (2, -1, 3) deg.
  static Eigen::Matrix3d trueW() {
    const Eigen::Matrix3d W_mag{{1.05, 0.04, -0.03}, {-0.02, 0.94, 0.06}, {0.05, -0.01, 1.07}};
    const Eigen::Vector3d r = Eigen::Vector3d(2, -1, 3) * kPi / 180.0;
    return W_mag * Eigen::AngleAxisd(r.norm(), r.normalized()).matrix();
  }
  static Eigen::Vector3d trueV() { return {25, -40, 15}; }

  static double angleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return std::acos(std::clamp(a.dot(b) / (a.norm() * b.norm()), -1.0, 1.0)) * 180.0 / kPi;
  }

  static Eigen::Matrix3d unitDet(const Eigen::Matrix3d& M) { return M / std::cbrt(M.determinant()); }

  static fs::path* root_;
};

fs::path* CalibrationRun::root_ = nullptr;

TEST_F(CalibrationRun, WritesTheDirectionErrorFigureAndNoCalibrationKeysForEstimatorsWithout) {
  EXPECT_TRUE(fs::exists(*root_ / "a" / "field_direction_error.png"));
  const std::string json = readFile(*root_ / "a" / "metrics.json");
  const auto mahony = json.find("\"mahony6\": {");
  ASSERT_NE(mahony, std::string::npos);
  const std::string block = json.substr(mahony, json.find('}', mahony) - mahony);
  EXPECT_EQ(block.find("direction_error"), std::string::npos) << block;
  EXPECT_EQ(block.find("hard_iron_error_uT"), std::string::npos) << block;
  const std::string summary = readFile(*root_ / "a" / "summary.md");
  EXPECT_NE(summary.find("## Magnetometer calibration against truth"), std::string::npos);
}

TEST_F(CalibrationRun, MetricsEqualWhatTheCsvFilesGive) {
  const fs::path dir = *root_ / "a";
  const std::string json = readFile(dir / "metrics.json");
  const CsvTable truth = readCsv(dir / "truth.csv");
  const CsvTable est = readCsv(dir / "est_paper.csv");
  const auto t = truth.numbers("t");
  const auto h = vectors(truth, "h_");
  const auto m = vectors(readCsv(dir / "imu.csv"), "mag_");
  const auto V_hat = vectors(est, "hard_iron_", "_uT");
  ASSERT_EQ(V_hat.size(), t.size());
  std::vector<Eigen::Matrix3d> W_hat(t.size());
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const auto w = est.numbers("soft_iron_" + std::to_string(i) + std::to_string(j));
      for (std::size_t k = 0; k < t.size(); ++k) W_hat[k](i, j) = w[k];
    }
  }
  const Eigen::Matrix3d W = trueW();
  const Eigen::Vector3d V = trueV();

  // direction error: angle between W^^-1 (W h + V - V^) and h, RMS over t >= warmup (7 s)
  std::vector<double> error_deg(t.size());
  double sum = 0.0;
  int n = 0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    const Eigen::Vector3d c = W_hat[k].inverse() * (W * h[k] + V - V_hat[k]);
    error_deg[k] = angleDeg(c, h[k]);
    if (t[k] - t[0] < 7.0) continue;
    sum += error_deg[k] * error_deg[k];
    ++n;
  }
  EXPECT_NEAR(metric(json, "paper", "field_direction_error_rmse_deg"), std::sqrt(sum / n), 1e-6);

  // iron errors of the final estimate
  const Eigen::Matrix3d& W_end = W_hat.back();
  const Eigen::Vector3d& V_end = V_hat.back();
  EXPECT_NEAR(metric(json, "paper", "hard_iron_error_uT"), (V_end - V).norm(), 1e-9);
  EXPECT_NEAR(metric(json, "paper", "soft_iron_error_scale_free"), (unitDet(W_end) - unitDet(W)).norm(), 1e-9);
  EXPECT_NEAR(metric(json, "paper", "soft_iron_shape_error"),
              (unitDet(W_end * W_end.transpose()) - unitDet(W * W.transpose())).norm(), 1e-9);

  // sphericity over t >= warmup: raw readings and readings corrected by the final estimate
  std::vector<Eigen::Vector3d> raw, corrected, h_wv;
  for (std::size_t k = 0; k < t.size(); ++k) {
    h_wv.push_back(W_end.inverse() * (m[k] - V_end));
    if (t[k] - t[0] < 7.0) continue;
    raw.push_back(m[k]);
    corrected.push_back(h_wv.back());
  }
  EXPECT_NEAR(subMetric(json, "paper", "sphericity_std_rel", "raw"), stdRel(raw), 1e-9);
  EXPECT_NEAR(subMetric(json, "paper", "sphericity_std_rel", "calibrated"), stdRel(corrected), 1e-9);

  // truth-based convergence: from the sample after the last one at or above the threshold (null if
  // the last is not below: 3 s of shake leave this run above 1 deg, measured)
  for (const double threshold : {1.0, 2.0, 5.0}) {
    std::size_t k = t.size();
    while (k > 0 && error_deg[k - 1] < threshold) --k;
    const std::string key = "convergence_time_" + std::to_string(static_cast<int>(threshold)) + "deg_s";
    const double value = metric(json, "paper", key);
    if (k == t.size()) {
      EXPECT_TRUE(std::isnan(value)) << key << " " << value;
    } else {
      EXPECT_NEAR(value, t[k] - t[0], 1e-9) << key;
    }
  }
  EXPECT_TRUE(std::isfinite(metric(json, "paper", "convergence_time_5deg_s")));

  // the paper's count: level = mean + std of |h_wv| over the run; counted from the first hand-held
  // sample, the 1-based sample at which the online |h^| reaches it from its starting side and the
  // mean of the next 0.5 s (50 samples, from it on) is not back on that side (zeros are "no field")
  double mean = 0.0, sq = 0.0;
  for (const auto& x : h_wv) mean += x.norm() / static_cast<double>(h_wv.size());
  for (const auto& x : h_wv) sq += (x.norm() - mean) * (x.norm() - mean);
  const double level = mean + std::sqrt(sq / static_cast<double>(h_wv.size()));
  const auto norm = est.numbers("field_norm_uT");
  const auto phase = truth.texts("phase");
  const std::size_t start =
      static_cast<std::size_t>(std::find(phase.begin(), phase.end(), "handheld") - phase.begin());
  ASSERT_EQ(start, 200u);  // after 2 s of rest at 100 Hz
  double count = std::nan("");
  bool above = false, started = false;
  for (std::size_t k = start; k < norm.size() && std::isnan(count); ++k) {
    if (!(norm[k] > 0.0)) continue;
    if (!started) {
      started = true;
      above = norm[k] > level;
      if (norm[k] == level) count = static_cast<double>(k - start + 1);
      continue;
    }
    if (!(above ? norm[k] <= level : norm[k] >= level)) continue;
    double window_sum = 0.0;
    int values = 0;
    for (std::size_t j = k; j < std::min(norm.size(), k + 50); ++j) {
      if (norm[j] > 0.0) {
        window_sum += norm[j];
        ++values;
      }
    }
    if (above ? window_sum / values <= level : window_sum / values >= level) count = static_cast<double>(k - start + 1);
  }
  EXPECT_NEAR(metric(json, "paper", "convergence_level_paper_uT"), level, 1e-9);
  EXPECT_EQ(metric(json, "paper", "convergence_start_sample_paper"), static_cast<double>(start));
  EXPECT_EQ(metric(json, "paper", "convergence_samples_paper"), count);
  EXPECT_TRUE(std::isfinite(count));
}

TEST_F(CalibrationRun, EllipsoidFitOnTheHandHeldWindowEqualsARecomputation) {
  const fs::path dir = *root_ / "a";
  const std::string json = readFile(dir / "metrics.json");
  const CsvTable truth = readCsv(dir / "truth.csv");
  const auto t = truth.numbers("t");
  const auto phase = truth.texts("phase");
  const auto h = vectors(truth, "h_");
  const auto m = vectors(readCsv(dir / "imu.csv"), "mag_");
  std::vector<Eigen::Vector3d> window;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (phase[k] == "handheld") window.push_back(m[k]);
  }
  ASSERT_EQ(window.size(), 300u);  // 3 s at 100 Hz
  const EllipsoidFitResult fit = fitEllipsoid(window);  // the CSV numbers round-trip: the same input
  ASSERT_TRUE(fit.ok) << fit.refusal;
  EXPECT_EQ(metric(json, "ellipsoid_fit", "points"), 300.0);
  EXPECT_NEAR(metric(json, "ellipsoid_fit", "residual_rms_uT"), fit.residual_rms_uT, 1e-12);
  EXPECT_NEAR(metric(json, "ellipsoid_fit", "coverage"), fit.coverage, 1e-12);

  // direction error of h^ = A (m - b) on the noise-free field, RMS over t >= 7 s
  const Eigen::Matrix3d W = trueW();
  const Eigen::Vector3d V = trueV();
  double sum = 0.0;
  int n = 0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] - t[0] < 7.0) continue;
    const double e = angleDeg(fit.correction * (W * h[k] + V - fit.hard_iron_uT), h[k]);
    sum += e * e;
    ++n;
  }
  EXPECT_NEAR(metric(json, "ellipsoid_fit", "field_direction_error_rmse_deg"), std::sqrt(sum / n), 1e-6);
  EXPECT_NEAR(metric(json, "ellipsoid_fit", "hard_iron_error_uT"), (fit.hard_iron_uT - V).norm(), 1e-9);
  const Eigen::Matrix3d W_hat = fit.correction.inverse();
  EXPECT_NEAR(metric(json, "ellipsoid_fit", "soft_iron_error_scale_free"), (unitDet(W_hat) - unitDet(W)).norm(),
              1e-9);
  EXPECT_NEAR(metric(json, "ellipsoid_fit", "soft_iron_shape_error"),
              (unitDet(W_hat * W_hat.transpose()) - unitDet(W * W.transpose())).norm(), 1e-9);
  EXPECT_TRUE(std::isnan(metric(json, "ellipsoid_fit", "convergence_samples_paper")));  // no online |h^|
}

TEST(CalibrationRunWithoutShake, ReportsTheRefusedEllipsoidFit) {
  const fs::path dir = scratchDir();
  // no hand-held phase: the window is empty
  writeFile(dir / "no_shake.yaml", replaced(kShortScenario, "  - {type: handheld_shake, duration_s: 3}\n", ""));
  const CliResult r = cli({"run", (dir / "no_shake.yaml").string(), "--out", (dir / "out").string()});
  ASSERT_EQ(r.code, kExitOk) << r.err;
  const std::string json = readFile(dir / "out" / "metrics.json");
  EXPECT_EQ(metric(json, "ellipsoid_fit", "points"), 0.0);
  EXPECT_NE(json.find("\"ok\": false"), std::string::npos) << json;
  EXPECT_NE(json.find("\"refusal\": \""), std::string::npos) << json;
  const auto block = json.find("\"ellipsoid_fit\": {");
  EXPECT_EQ(json.find("field_direction_error_rmse_deg", block), std::string::npos);  // a refused fit is not scored
  EXPECT_NE(readFile(dir / "out" / "summary.md").find("samples of the calibration window (handheld): refused: "), std::string::npos);
}

}  // namespace
}  // namespace imubench::app::test

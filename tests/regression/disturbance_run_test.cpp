// A short run with two overlapping magnetic disturbances through the CLI, against the same run
// without them: the labels in truth.csv are exactly the windows, the truth field changes by
// R_WB^T (m'_W - m_W + b_W) inside them and not at all outside (nor do the magnetometer readings),
// and metrics.json's per-window heading figures equal their definition recomputed from the CSVs.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "../cli/test_support.hpp"
#include "imubench/app/csv.hpp"
#include "imubench/app/scenario.hpp"
#include "imubench/core/params.hpp"

namespace imubench::app::test {
namespace {

const std::string kBase = R"(name: short_disturbance
seed: 5
simulation: {physics_dt_s: 0.001, sample_rate_hz: 100}
environment: {gravity_mps2: 9.81, field_magnitude_uT: 54.5, inclination_deg: 59, declination_deg: -7}
motion:
  - {type: rest, duration_s: 3}
  - {type: desk_rotation, turns: 1, duration_s: 3, direction: clockwise}
  - {type: pause, duration_s: 3}
sensor:
  gyro: {noise_density_dps_per_rthz: 0.007}
  mag: {noise_density_uT_per_rthz: 0.03}
estimators:
  - {name: paper, type: paper, params: {fusion: {declination_deg: -7}}}
  - {name: mahony6, type: mahony6}
evaluation: {warmup_s: 1}
)";

const std::string kDisturbances = R"(disturbances:
  - {type: offset, start_s: 4, end_s: 6, field_uT: [0, 20, 0]}
  - {type: magnitude, start_s: 5, end_s: 7, ramp_s: 0.5, scale: 1.2}
)";

/// The number after `"key": ` following `"label_bit": bit` in the estimator's block of metrics.json.
double windowMetric(const std::string& json, const std::string& estimator, int bit, const std::string& key) {
  const auto block = json.find("\"" + estimator + "\": {", json.find("\"estimators\""));
  const auto item = json.find("\"label_bit\": " + std::to_string(bit), block);
  EXPECT_NE(item, std::string::npos) << estimator << " window " << bit;
  return numberAfter(json, item, key);
}

/// Smoothstep weight of a window with a ramp (sim/mag_disturbance.hpp), written out again here.
double weight(double t, double start, double end, double ramp) {
  if (t < start || t > end) return 0.0;
  if (ramp <= 0.0) return 1.0;
  const double x = std::min({(t - start) / ramp, (end - t) / ramp, 1.0});
  return x * x * x * (10.0 - 15.0 * x + 6.0 * x * x);
}

TEST(DisturbanceRun, LabelsFieldAndWindowMetricsFollowTheirDefinitions) {
  const fs::path dir = scratchDir();
  writeFile(dir / "plain.yaml", kBase);
  writeFile(dir / "disturbed.yaml", kBase + kDisturbances);
  const CliResult plain = cli({"run", (dir / "plain.yaml").string(), "--out", (dir / "plain").string(), "--no-plots"});
  ASSERT_EQ(plain.code, kExitOk) << plain.err;
  const CliResult r = cli({"run", (dir / "disturbed.yaml").string(), "--out", (dir / "out").string()});
  ASSERT_EQ(r.code, kExitOk) << r.err;
  const fs::path out = dir / "out";
  EXPECT_TRUE(fs::exists(out / "disturbance.png"));
  EXPECT_FALSE(fs::exists(dir / "plain" / "disturbance.png"));
  const std::string summary = readFile(out / "summary.md");
  EXPECT_NE(summary.find("## Heading under magnetic disturbance"), std::string::npos) << summary;
  EXPECT_NE(summary.find("[disturbance.png](disturbance.png)"), std::string::npos) << summary;

  // resolved.yaml lists the disturbances and reads back to itself
  const std::string resolved = readFile(out / "resolved.yaml");
  EXPECT_NE(resolved.find("type: magnitude"), std::string::npos) << resolved;
  EXPECT_EQ(resolvedYaml(parseScenario(resolved, "resolved.yaml")), resolved);
  EXPECT_NE(readFile(dir / "plain" / "resolved.yaml").find("disturbances: []"), std::string::npos);

  const CsvTable truth = readCsv(out / "truth.csv"), base = readCsv(dir / "plain" / "truth.csv");
  const CsvTable imu = readCsv(out / "imu.csv"), base_imu = readCsv(dir / "plain" / "imu.csv");
  const auto t = truth.numbers("t"), label = truth.numbers("disturbance"), base_label = base.numbers("disturbance");
  ASSERT_EQ(t.size(), 901u);  // 9 s at 100 Hz, both ends
  const auto qw = truth.numbers("q_w"), qx = truth.numbers("q_x"), qy = truth.numbers("q_y"), qz = truth.numbers("q_z");
  const Eigen::Vector3d m_W = sim::Environment{}.m_W();
  std::vector<double> h[3], base_h[3];
  for (int i = 0; i < 3; ++i) {
    h[i] = truth.numbers(std::string("h_") + "xyz"[i]);
    base_h[i] = base.numbers(std::string("h_") + "xyz"[i]);
  }
  int inside[2] = {0, 0};
  for (std::size_t k = 0; k < t.size(); ++k) {
    const bool in1 = t[k] >= 4.0 && t[k] <= 6.0, in2 = t[k] >= 5.0 && t[k] <= 7.0;
    inside[0] += in1;
    inside[1] += in2;
    EXPECT_EQ(label[k], (in1 ? 1.0 : 0.0) + (in2 ? 2.0 : 0.0)) << t[k];
    EXPECT_EQ(base_label[k], 0.0);
    if (!in1 && !in2) {
      EXPECT_EQ(truth.rows[k], base.rows[k]) << t[k];  // untouched, to the last digit
      EXPECT_EQ(imu.rows[k], base_imu.rows[k]) << t[k];
      continue;
    }
    const Eigen::Vector3d d_W =
        (in1 ? Eigen::Vector3d(0, 20, 0) : Eigen::Vector3d::Zero()) + weight(t[k], 5.0, 7.0, 0.5) * 0.2 * m_W;
    const Eigen::Quaterniond q(qw[k], qx[k], qy[k], qz[k]);
    const Eigen::Vector3d expected = q.toRotationMatrix().transpose() * d_W;
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(h[i][k] - base_h[i][k], expected(i), 1e-9) << "h_" << i << " at " << t[k];
  }
  EXPECT_EQ(inside[0], 201);
  EXPECT_EQ(inside[1], 201);

  // evaluation.md: heading error 2 atan(|z/w|) of q_e = q_est q_true^-1, RMS and peak inside each window
  const std::string json = readFile(out / "metrics.json");
  for (const std::string name : {"paper", "mahony6"}) {
    const CsvTable est = readCsv(out / ("est_" + name + ".csv"));
    const auto w = est.numbers("q_w"), x = est.numbers("q_x"), y = est.numbers("q_y"), z = est.numbers("q_z");
    for (int bit = 0; bit < 2; ++bit) {
      double sum = 0.0, peak = 0.0;
      int n = 0;
      for (std::size_t k = 0; k < t.size(); ++k) {
        if ((static_cast<int>(label[k]) & (1 << bit)) == 0) continue;
        const Eigen::Quaterniond e = Eigen::Quaterniond(w[k], x[k], y[k], z[k]).normalized() *
                                     Eigen::Quaterniond(qw[k], qx[k], qy[k], qz[k]).normalized().conjugate();
        const double heading = 2.0 * std::atan(std::abs(e.z() / e.w())) * kRadToDeg;
        sum += heading * heading;
        peak = std::max(peak, heading);
        ++n;
      }
      EXPECT_EQ(windowMetric(json, name, bit, "samples"), n) << name;
      EXPECT_NEAR(windowMetric(json, name, bit, "heading_rmse_deg"), std::sqrt(sum / n), 1e-6) << name;
      EXPECT_NEAR(windowMetric(json, name, bit, "heading_max_deg"), peak, 1e-6) << name;
    }
  }
  // xi_m figures only for the estimator that has xi_m
  EXPECT_NE(json.find("\"xi_m_false_alarm_fraction\""), std::string::npos);
  EXPECT_EQ(json.find("\"xi_m_false_alarm_fraction\""), json.rfind("\"xi_m_false_alarm_fraction\""));
  EXPECT_LT(json.find("\"xi_m_false_alarm_fraction\""), json.find("\"mahony6\": {"));
}

}  // namespace
}  // namespace imubench::app::test

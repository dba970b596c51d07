// A short run with a free-acceleration phase through the CLI: the inclination error inside and
// outside the phase in metrics.json equals its definition recomputed from truth.csv and est_*.csv,
// and the gyro-bias figure is written.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "../cli/test_support.hpp"
#include "imubench/app/csv.hpp"
#include "imubench/core/params.hpp"

namespace imubench::app::test {
namespace {

const std::string kFreeAccelerationScenario = R"(name: short_free_acceleration
seed: 3
simulation: {physics_dt_s: 0.001, sample_rate_hz: 100}
environment: {gravity_mps2: 9.81, field_magnitude_uT: 54.5, inclination_deg: 59, declination_deg: -7}
motion:
  - {type: rest, duration_s: 3}
  - {type: free_acceleration, duration_s: 4, accel_rms_mps2: 3, bandwidth_hz: 3, rotation_rms_dps: 5}
  - {type: pause, duration_s: 3}
sensor:
  gyro: {noise_density_dps_per_rthz: 0.007, turn_on_bias_dps: [0.3, -0.25, 0.2]}
estimators:
  - {name: paper, type: paper, params: {fusion: {declination_deg: -7}}}
  - {name: mahony6, type: mahony6}
evaluation: {warmup_s: 2}
)";

std::size_t count(const std::string& text, const std::string& needle) {
  std::size_t n = 0;
  for (auto at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) ++n;
  return n;
}

TEST(FreeAccelerationRun, SplitMetricsEqualTheirDefinitionFromTheCsvFiles) {
  const fs::path dir = scratchDir();
  writeFile(dir / "fa.yaml", kFreeAccelerationScenario);
  const CliResult r = cli({"run", (dir / "fa.yaml").string(), "--out", (dir / "out").string()});
  ASSERT_EQ(r.code, kExitOk) << r.err;
  const fs::path out = dir / "out";
  EXPECT_TRUE(fs::exists(out / "gyro_bias.png"));
  const std::string summary = readFile(out / "summary.md");
  EXPECT_NE(summary.find("## Inclination error under free acceleration"), std::string::npos) << summary;
  EXPECT_NE(summary.find("[gyro_bias.png](gyro_bias.png)"), std::string::npos) << summary;

  const std::string json = readFile(out / "metrics.json");
  for (const char* key : {"inclination_rmse_free_accel_deg", "inclination_max_free_accel_deg",
                          "inclination_rmse_outside_free_accel_deg", "inclination_max_outside_free_accel_deg",
                          "samples_free_accel"}) {
    EXPECT_EQ(count(json, std::string("\"") + key + "\": "), 2u) << key;  // one per estimator
  }
  const CsvTable truth = readCsv(out / "truth.csv");
  const auto t = truth.numbers("t");
  const auto phase = truth.texts("phase");
  const auto tw = truth.numbers("q_w"), tx = truth.numbers("q_x"), ty = truth.numbers("q_y"), tz = truth.numbers("q_z");
  for (const std::string name : {"paper", "mahony6"}) {
    const CsvTable est = readCsv(out / ("est_" + name + ".csv"));
    const auto w = est.numbers("q_w"), x = est.numbers("q_x"), y = est.numbers("q_y"), z = est.numbers("q_z");
    ASSERT_EQ(w.size(), t.size());
    // evaluation.md: q_e = q_est * q_true^-1, inclination 2 acos(sqrt(w^2 + z^2)), t >= warmup
    double sum[2] = {0.0, 0.0}, peak[2] = {0.0, 0.0};
    int n[2] = {0, 0};
    for (std::size_t k = 0; k < t.size(); ++k) {
      if (t[k] - t[0] < 2.0) continue;
      const Eigen::Quaterniond e = Eigen::Quaterniond(w[k], x[k], y[k], z[k]).normalized() *
                                   Eigen::Quaterniond(tw[k], tx[k], ty[k], tz[k]).normalized().conjugate();
      const double inc = 2.0 * std::acos(std::min(1.0, std::sqrt(e.w() * e.w() + e.z() * e.z()))) * kRadToDeg;
      const int in = phase[k] == "free_acceleration" ? 0 : 1;
      sum[in] += inc * inc;
      peak[in] = std::max(peak[in], inc);
      ++n[in];
    }
    EXPECT_EQ(n[0], 400) << name;  // 3 s .. 7 s at 100 Hz
    EXPECT_EQ(metric(json, name, "samples_free_accel"), n[0]) << name;
    EXPECT_NEAR(metric(json, name, "inclination_rmse_free_accel_deg"), std::sqrt(sum[0] / n[0]), 1e-6) << name;
    EXPECT_NEAR(metric(json, name, "inclination_max_free_accel_deg"), peak[0], 1e-6) << name;
    EXPECT_NEAR(metric(json, name, "inclination_rmse_outside_free_accel_deg"), std::sqrt(sum[1] / n[1]), 1e-6)
        << name;
    EXPECT_NEAR(metric(json, name, "inclination_max_outside_free_accel_deg"), peak[1], 1e-6) << name;
  }
}

}  // namespace
}  // namespace imubench::app::test

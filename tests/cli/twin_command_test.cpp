// imubench twin on the BROAD excerpt with a profile identify wrote: each estimator's real and
// simulated error side by side, with --diagnostics every run's estimates and diagnostics; a log
// without a reference and bad options refused before anything is written.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>

#include "imubench/app/device_profile_yaml.hpp"
#include "log_test_support.hpp"
#include "test_support.hpp"

namespace imubench::app::test {
namespace {

// the excerpt's first 2 s are at rest (too short for the automatic rule's 5 s)
const std::string kRest = "24.6:26.3";

const std::string kTwoEstimators =
    "name: twin_test\nestimators:\n  - {name: madgwick9_raw, type: madgwick9_raw}\n  - {name: vqf, type: vqf}\n";

TEST(TwinCommand, ScoresEachEstimatorOnTheRealLogAndItsTwins) {
  const fs::path dir = scratchDir();
  ASSERT_EQ(cli({"identify", excerptPath().string(), "--rest", kRest, "--out", (dir / "p.yaml").string()}).code, 0);
  writeFile(dir / "config.yaml", kTwoEstimators);
  const CliResult r = cli({"twin", excerptPath().string(), "--config", (dir / "config.yaml").string(), "--profile",
                           (dir / "p.yaml").string(), "--seeds", "2", "--out", (dir / "twin").string(), "--no-plots",
                           "--diagnostics"});
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string summary = readFile(dir / "twin" / "summary.md");
  EXPECT_NE(summary.find("| madgwick9_raw | "), std::string::npos) << summary;
  EXPECT_NE(summary.find("| vqf | "), std::string::npos) << summary;
  EXPECT_NE(summary.find("| gyroscope (rad/s) | "), std::string::npos) << summary;
  const std::string csv = readFile(dir / "twin" / "twin.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3);  // header and two estimators
  EXPECT_EQ(readFile(dir / "twin" / "profile.yaml"), readFile(dir / "p.yaml"));
  // --diagnostics: replay's est_<name>.csv of the real log and of each twin, one row per log row,
  // and the twins' reference
  const std::string real = readFile(dir / "twin" / "est_vqf_real.csv");
  const std::string twin2 = readFile(dir / "twin" / "est_madgwick9_raw_twin2.csv");
  EXPECT_EQ(real.rfind("t,q_w,q_x,q_y,q_z,heading_deg", 0), 0u) << real.substr(0, 80);
  EXPECT_EQ(std::count(real.begin(), real.end(), '\n'), std::count(twin2.begin(), twin2.end(), '\n'));
  const std::string reference = readFile(dir / "twin" / "twin_reference.csv");
  EXPECT_EQ(reference.rfind("t,q_w,q_x,q_y,q_z\n", 0), 0u);
  EXPECT_EQ(std::count(reference.begin(), reference.end(), '\n'), std::count(real.begin(), real.end(), '\n'));
  EXPECT_FALSE(fs::exists(dir / "twin" / "est_vqf_twin3.csv"));

  const CliResult zero = cli({"twin", excerptPath().string(), "--seeds", "0"});
  EXPECT_EQ(zero.code, 2);
  EXPECT_NE(zero.err.find("--seeds 0: expected a whole number >= 1"), std::string::npos) << zero.err;
}

TEST(TwinCommand, RefusesALogWithoutAReferenceBeforeWritingAnything) {
  const fs::path dir = scratchDir();
  CsvCells csv = excerptCells();
  for (const char* column : {"q_w", "q_x", "q_y", "q_z"}) csv.header[csv.column(column)] += "_unused";
  csv.write(dir / "no_reference.csv");
  const CliResult twin = cli({"twin", (dir / "no_reference.csv").string(), "--out", (dir / "twin").string()});
  EXPECT_EQ(twin.code, 2);
  EXPECT_NE(twin.err.find("has no reference orientation: a twin follows the recorded motion"), std::string::npos)
      << twin.err;
  EXPECT_FALSE(fs::exists(dir / "twin"));
}

}  // namespace
}  // namespace imubench::app::test

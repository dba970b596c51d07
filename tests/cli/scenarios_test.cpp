// The shipped scenarios parse and describe the paper's runs; their README lists every parameter
// exactly as `imubench params` prints it.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "imubench/app/scenario.hpp"
#include "test_support.hpp"

namespace imubench::app::test {
namespace {

const fs::path kScenarios = fs::path(IMUBENCH_SOURCE_DIR) / "scenarios";

TEST(Scenarios, PaperNineAxisIsTable3) {
  const Scenario s = loadScenario(kScenarios / "paper_desk_rotation_9axis.yaml");
  EXPECT_EQ(s.name, "paper_desk_rotation_9axis");
  EXPECT_DOUBLE_EQ(sim::totalDuration(s.motion), 670.0);
  EXPECT_EQ(sim::totalTurns(s.motion), 117);
  std::vector<std::string> names;
  for (const auto& e : s.estimators) names.push_back(e.name);
  EXPECT_EQ(names, (std::vector<std::string>{"paper", "paper_literal", "mahony6", "mahony9_raw", "madgwick6",
                                             "madgwick9_raw"}));
  EXPECT_EQ(s.estimators[0].type, EstimatorType::kPaper);
  EXPECT_DOUBLE_EQ(s.sensor.gyro.noise_density, 0.007 * kDegToRad);
  EXPECT_EQ(s.sensor.mag.hard_iron, Eigen::Vector3d(25, -40, 15));
}

TEST(Scenarios, PaperSixAxisIsTable2) {
  const Scenario s = loadScenario(kScenarios / "paper_desk_rotation_6axis.yaml");
  EXPECT_DOUBLE_EQ(sim::totalDuration(s.motion), 615.0);
  EXPECT_EQ(sim::totalTurns(s.motion), 105);
}

TEST(Scenarios, ReadmeListsEveryParameter) {
  const std::string readme = readFile(kScenarios / "README.md");
  EXPECT_NE(readme.find(parametersMarkdown()), std::string::npos)
      << "scenarios/README.md is stale: regenerate its last section with `imubench params`";
}

}  // namespace
}  // namespace imubench::app::test

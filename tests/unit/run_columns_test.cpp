// RunColumns (app/run_columns.hpp): what a streamed run keeps of its truth, chunk by chunk. The
// true hard iron is held as a series only from its first change, and then sample for sample.

#include <gtest/gtest.h>

#include <vector>

#include "imubench/app/run.hpp"
#include "imubench/app/run_columns.hpp"

namespace imubench::app {
namespace {

const Eigen::Vector3d kV0{25, -40, 15}, kV1{37, -48, 25};

/// Samples [first, first + n) of a stream whose V is kV0 before step_index and kV1 from it.
struct Chunk {
  TruthStream truth;
  ImuStream imu;
  sim::SensorTruth series;
};

Chunk chunk(std::size_t first, std::size_t n, std::size_t step_index) {
  Chunk c;
  for (std::size_t k = first; k < first + n; ++k) {
    TruthSample s;
    s.t_s = 0.01 * static_cast<double>(k);
    s.h_B = Eigen::Vector3d(20, 0, -40 + static_cast<double>(k));
    c.truth.push_back(s);
    ImuSample m;
    m.t_s = s.t_s;
    c.imu.push_back(m);
    c.series.hard_iron_V_series_uT.push_back(k < step_index ? kV0 : kV1);
  }
  return c;
}

RunColumns columnsOf(std::size_t step_index) {
  ColumnNeeds needs;
  needs.mag = true;
  RunColumns columns(needs, 0.0, 0.06, 7);
  sim::SensorTruth constants;
  constants.hard_iron_V_uT = kV0;
  columns.setConstants(constants);
  for (const auto& [first, n] : {std::pair<std::size_t, std::size_t>{0, 3}, {3, 4}}) {
    const Chunk c = chunk(first, n, step_index);
    columns.append(c.truth, c.imu, c.series);
  }
  columns.finish();
  return columns;
}

TEST(RunColumns, AConstantHardIronIsNoSeries) {
  const RunColumns columns = columnsOf(99);
  EXPECT_EQ(columns.t_s.size(), 7u);
  EXPECT_EQ(columns.h_B_uT.size(), 7u);
  EXPECT_TRUE(columns.sensor.hard_iron_V_series_uT.empty());
  ASSERT_EQ(effectiveMagCalibrations(columns.sensor).size(), 1u);
  EXPECT_EQ(effectiveMagCalibrations(columns.sensor)[0].V_uT, kV0);
}

TEST(RunColumns, AHardIronStepIsHeldSampleForSampleFromTheStart) {
  for (const std::size_t step : {1u, 3u, 4u, 6u}) {  // in the first chunk, at the second's start, inside it, last
    const RunColumns columns = columnsOf(step);
    const auto& V = columns.sensor.hard_iron_V_series_uT;
    ASSERT_EQ(V.size(), 7u) << step;
    for (std::size_t k = 0; k < V.size(); ++k) EXPECT_EQ(V[k], k < step ? kV0 : kV1) << step << " " << k;
    EXPECT_EQ(effectiveMagCalibrations(columns.sensor).size(), 7u);
  }
}

}  // namespace
}  // namespace imubench::app

#pragma once
// The run's scored outputs as text: metrics.json (one object per estimator, units in the key
// names) and summary.md (tables laid out like the paper's tables 2 and 3, the paper's own rows
// beside ours, an RMSE table, links to the PNGs).

#include <cstddef>
#include <string>
#include <vector>

#include "imubench/app/json.hpp"
#include "imubench/app/run.hpp"

namespace imubench::app {

struct RunRecord {
  const Scenario& scenario;                     ///< seed = the seed used
  double duration_s;                            ///< length of the run (s)
  int turns;                                    ///< desk-rotation turns
  std::size_t samples_simulated;                ///< truth samples at the sample rate
  std::size_t samples_dropped;                  ///< of those, absent from the sensor stream (sensor.timing)
  const std::vector<EstimatorResult>& estimators;  ///< those that ran
  const std::vector<DisabledEstimator>& disabled;  ///< those that could not run, with the reason
  std::vector<std::string> plots;               ///< PNG file names in the run folder
  const EllipsoidBaseline& ellipsoid;           ///< the ellipsoid-fit baseline on the hand-held window
};

/// How long and big a run was, from its stream.
struct RunSize {
  double duration_s = 0.0;            ///< last minus first kept sample (s)
  std::size_t samples_simulated = 0;  ///< truth samples at the sample rate
  std::size_t samples_dropped = 0;    ///< of those, absent from the sensor stream
};

/// The record of a run (plots: the PNG file names written).
RunRecord runRecord(const Scenario& scenario, const RunSize& size, const Estimates& estimates,
                    std::vector<std::string> plots);
/// The same from a measurement held whole.
RunRecord runRecord(const Scenario& scenario, const Measurement& measurement, const Estimates& estimates,
                    std::vector<std::string> plots);

/// numbers, if given, also gets every scalar written (JsonWriter::captureNumbers).
std::string metricsJson(const RunRecord& run, JsonWriter::Numbers* numbers = nullptr);
std::string summaryMarkdown(const RunRecord& run);

}  // namespace imubench::app

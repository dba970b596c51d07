#pragma once
// A parameter sweep (YAML): a base scenario, axes over any of its keys, several seeds per point.
//
//   name: sweep_trust_functions
//   scenario: free_acceleration.yaml
//   estimators: [paper]
//   seeds: [1, 2, 3]            # each point runs once per seed (the scenario's `seed`)
//   axes:
//     - {path: "estimators[paper].params.fusion.lambda_a_per_mps2", values: [0, 0.5, 1, 2, 4]}
//     - {path: "estimators[paper].params.fusion.lambda_m_per_uT",
//        range: {from: 0.01, to: 1, count: 5, scale: log}}
//   sampling: grid              # or {random: 20, seed: 1}: 20 points drawn uniformly (log-uniformly)
//   objectives: [min heading_rmse_deg, min abs(final_heading_deviation_deg)]
//
// An axis is a list of values, or a range: {from, to, step} (linear, from up to to) or
// {from, to, count, scale: linear | log}. Grid sampling runs every combination (the first axis
// varies slowest); random sampling draws each axis uniformly over its range (log-uniformly on a
// log range) or picks from its values. Objectives say which figure of every estimator
// summary.md ranks the points by (best: the lowest, or highest, mean over the seeds); without
// them: min heading_rmse_deg, min inclination_rmse_deg, min abs(final_heading_deviation_deg),
// min abs(drift_rate_deg_per_min). Every point is validated before anything runs.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "imubench/app/batch_spec.hpp"
#include "imubench/app/preflight.hpp"

namespace imubench::app {

struct SweepAxis {
  std::string path_text;   ///< as written: names the column
  std::string index_path;
  std::string where;       ///< "file:line:col: " of the axis
  std::vector<YAML::Node> values;  ///< grid values (a list, or the range's points)
  bool numeric = false;    ///< every value is a number (then x holds them)
  std::vector<double> x;   ///< the numbers, when numeric
  bool log = false;        ///< a log range (plots on a log axis; random sampling log-uniform)
  bool range = false;      ///< from a range (random sampling draws within [lo, hi])
  double lo = 0.0, hi = 0.0;
};

struct SweepObjective {
  std::string key;      ///< metric key after the estimator, e.g. "heading_rmse_deg"
  bool abs = false;
  bool maximize = false;
  std::string text() const;  ///< "min abs(final_heading_deviation_deg)"
};

struct SweepSpec {
  BatchBase base;
  std::vector<std::uint64_t> seeds;
  std::vector<SweepAxis> axes;
  std::size_t random_points = 0;  ///< 0: grid
  std::uint64_t sampling_seed = 1;
  std::vector<SweepObjective> objectives;
};

SweepSpec parseSweepSpec(const std::string& text, const std::string& file, const ReadFile& read = readFileFromDisk);

/// One point: the axes' values (YAML, and as numbers where numeric; NaN otherwise).
struct SweepPoint {
  std::size_t index = 0;
  std::vector<YAML::Node> values;
  std::vector<double> x;
};

/// Every point of the sweep, in order.
std::vector<SweepPoint> sweepPoints(const SweepSpec& spec);

/// One run of the sweep: point p with seed s, index p * seeds + s.
struct SweepRun {
  std::size_t index = 0, point = 0;
  std::uint64_t seed = 0;
  Scenario scenario;
};

/// The runs [first, last), validated and preflight-checked under limits before any is returned
/// (InputError at the axes' positions).
std::vector<SweepRun> makeSweepRuns(const SweepSpec& spec, const std::vector<SweepPoint>& points, std::size_t first,
                                    std::size_t last, const RunLimits& limits);

}  // namespace imubench::app

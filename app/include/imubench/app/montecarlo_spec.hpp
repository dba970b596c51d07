#pragma once
// A Monte Carlo batch (YAML): a base scenario run for N draws, each with its own device, field,
// handling and noise, and gates on the statistics over the draws.
//
//   name: mc_paper_desk_rotation
//   scenario: paper_desk_rotation_9axis.yaml
//   estimators: [paper, mahony6, mahony9_ellipsoid]   # optional subset
//   draws: 1000
//   seed: 1                    # every draw's randomness comes from (seed, draw index) alone
//   vary: [...]                # distribution.hpp; the sensor noise is always drawn afresh
//   gates:                     # eval/gate.hpp
//     - p95(abs(paper.final_heading_deviation_deg)) < 1
//
// Draw k's scenario is the base with sensor_seed set from (seed, k) and every variation drawn
// from its own stream of (seed, k): whatever the order, the jobs or the sharding, draw k is the
// same. Validation covers every draw to be run before anything runs: a distribution whose draws leave a
// key's valid range is reported at its `vary:` item with the draw and the scenario's message.

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "imubench/app/batch_spec.hpp"
#include "imubench/app/distribution.hpp"
#include "imubench/app/preflight.hpp"
#include "imubench/eval/gate.hpp"

namespace imubench::app {

/// A gate of a spec and where it is written.
struct SpecGate {
  eval::Gate gate;
  std::string where;  ///< "file:line:col: "
};

struct MonteCarloSpec {
  BatchBase base;
  std::size_t draws = 0;
  std::uint64_t seed = 1;
  std::vector<Variation> vary;
  std::vector<SpecGate> gates;
};

/// Parses and validates a spec (not yet its draws: makeDraws()). Throws InputError with every
/// problem at its file:line:column.
MonteCarloSpec parseMonteCarloSpec(const std::string& text, const std::string& file,
                                   const ReadFile& read = readFileFromDisk);

/// One draw: its scenario and the values drawn for it, named as drawnColumns() names them.
struct Draw {
  std::size_t index = 0;
  Scenario scenario;
  std::vector<std::pair<std::string, double>> drawn;
};

/// The drawn columns: sensor_seed, then each variation's (drawnColumns(Variation)).
std::vector<std::string> drawnColumns(const MonteCarloSpec& spec);

/// Draw k (0-based), validated and preflight-checked under limits (ScenarioTemplate::instantiate).
/// Throws InputError at the spec positions of the variations.
Draw makeDraw(const MonteCarloSpec& spec, const ScenarioTemplate& base, std::size_t k, const RunLimits& limits);

/// Draws [first, last), all checked before any is returned: an InputError lists the problems
/// of the first few bad draws and how many are bad.
std::vector<Draw> makeDraws(const MonteCarloSpec& spec, std::size_t first, std::size_t last, const RunLimits& limits);

}  // namespace imubench::app

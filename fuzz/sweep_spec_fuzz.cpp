// libFuzzer target: the sweep spec reader (sweep_spec.hpp). Any bytes in; a validated spec or
// InputError out, nothing else (no other exception, no crash, hang, leak or undefined behaviour).
// The spec's base scenario file is served from scenarios/ (scenario_files.hpp). For an accepted
// spec of at most kMaxPoints points it also makes the first runs, as `imubench sweep` does before
// running anything, and checks two properties:
//   - sweepPoints() gives as many points as the spec's axes (or random sample) ask for;
//   - a slice of the runs (a shard) is the same runs as the whole: index, point, seed and the
//     resolved scenario.

#include <cstddef>
#include <cstdint>
#include <algorithm>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include "imubench/app/errors.hpp"
#include "imubench/app/scenario.hpp"
#include "imubench/app/sweep_spec.hpp"
#include "scenario_files.hpp"

namespace {

[[noreturn]] void fail(const std::string& what, const std::string& text) {
  std::cerr << "sweep_spec_fuzz: " << what << "\n--- input ---\n" << text << "\n";
  std::abort();
}

// points expanded and runs made per input: enough for every property, few enough for speed
constexpr double kMaxPoints = 1000;
constexpr std::size_t kRunsMade = 3;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace imubench::app;
  const std::string text(reinterpret_cast<const char*>(data), size);
  SweepSpec spec;
  try {
    spec = parseSweepSpec(text, "fuzz.yaml", imubench::fuzz::kReadScenarioFile);
  } catch (const InputError&) {
    return 0;
  }
  double expected_points = 1.0;
  for (const auto& axis : spec.axes) expected_points *= static_cast<double>(axis.values.size());
  if (spec.random_points > 0) expected_points = static_cast<double>(spec.random_points);
  if (expected_points > kMaxPoints) return 0;
  const std::vector<SweepPoint> points = sweepPoints(spec);
  if (static_cast<double>(points.size()) != expected_points) fail("sweepPoints() gives another number of points", text);

  // the model file is I/O, not reading: the fuzzer is not to load the files it names
  spec.base.scenario.simulation.model_file.clear();
  const RunLimits limits{2e9, false};
  const std::size_t n = std::min(points.size() * spec.seeds.size(), kRunsMade);
  std::vector<SweepRun> runs;
  try {
    runs = makeSweepRuns(spec, points, 0, n, limits);
  } catch (const InputError&) {
    return 0;
  }
  if (runs.size() != n) fail("makeSweepRuns() returned another number of runs", text);
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<SweepRun> one;
    try {
      one = makeSweepRuns(spec, points, i, i + 1, limits);
    } catch (const InputError& e) {
      fail("run " + std::to_string(i) + " refused alone, accepted in the whole: " + e.what(), text);
    }
    if (one.size() != 1 || one[0].index != runs[i].index || one[0].point != runs[i].point ||
        one[0].seed != runs[i].seed || resolvedYaml(one[0].scenario) != resolvedYaml(runs[i].scenario)) {
      fail("run " + std::to_string(i) + " alone differs from the same run of the whole", text);
    }
  }
  return 0;
}

// libFuzzer target: the Monte Carlo spec reader (montecarlo_spec.hpp, with the distributions of
// distribution.hpp). Any bytes in; a validated spec or InputError out, nothing else (no other
// exception, no crash, hang, leak or undefined behaviour). The spec's base scenario file is
// served from scenarios/ (scenario_files.hpp). For an accepted spec it also makes the first
// draws, as `imubench montecarlo` does before running anything, and checks that a draw depends
// on (seed, index) alone: makeDraw(k) and a slice of the draws (a shard) give the same scenario
// and drawn values as the whole, with one value per drawn column.

#include <algorithm>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include "imubench/app/errors.hpp"
#include "imubench/app/montecarlo_spec.hpp"
#include "imubench/app/scenario.hpp"
#include "scenario_files.hpp"

namespace {

[[noreturn]] void fail(const std::string& what, const std::string& text) {
  std::cerr << "montecarlo_spec_fuzz: " << what << "\n--- input ---\n" << text << "\n";
  std::abort();
}

constexpr std::size_t kDrawsMade = 3;

bool sameDraw(const imubench::app::Draw& a, const imubench::app::Draw& b) {
  if (a.index != b.index || a.drawn.size() != b.drawn.size()) return false;
  for (std::size_t i = 0; i < a.drawn.size(); ++i) {
    if (a.drawn[i].first != b.drawn[i].first ||
        std::bit_cast<std::uint64_t>(a.drawn[i].second) != std::bit_cast<std::uint64_t>(b.drawn[i].second)) {
      return false;
    }
  }
  return resolvedYaml(a.scenario) == resolvedYaml(b.scenario);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace imubench::app;
  const std::string text(reinterpret_cast<const char*>(data), size);
  MonteCarloSpec spec;
  try {
    spec = parseMonteCarloSpec(text, "fuzz.yaml", imubench::fuzz::kReadScenarioFile);
  } catch (const InputError&) {
    return 0;
  }
  // the model file is I/O, not reading: the fuzzer is not to load the files it names
  spec.base.scenario.simulation.model_file.clear();
  const RunLimits limits{2e9, false};
  const std::size_t n = std::min<std::size_t>(spec.draws, kDrawsMade);
  std::vector<Draw> draws;
  try {
    draws = makeDraws(spec, 0, n, limits);
  } catch (const InputError&) {
    return 0;
  }
  if (draws.size() != n) fail("makeDraws() returned another number of draws", text);
  const std::vector<std::string> columns = drawnColumns(spec);
  const ScenarioTemplate base(spec.base.scenario);
  for (std::size_t k = 0; k < n; ++k) {
    if (draws[k].drawn.size() != columns.size()) fail("draw " + std::to_string(k) + ": not one value per drawn column", text);
    for (std::size_t c = 0; c < columns.size(); ++c) {
      if (draws[k].drawn[c].first != columns[c]) fail("draw " + std::to_string(k) + ": values out of column order", text);
    }
    try {
      if (!sameDraw(makeDraw(spec, base, k, limits), draws[k]) || !sameDraw(makeDraws(spec, k, k + 1, limits).at(0), draws[k])) {
        fail("draw " + std::to_string(k) + " alone differs from the same draw of the whole", text);
      }
    } catch (const InputError& e) {
      fail("draw " + std::to_string(k) + " refused alone, accepted in the whole: " + e.what(), text);
    }
  }
  return 0;
}

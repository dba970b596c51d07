// Cost of the truth simulation (issue 3: "simulation cost of 10 minutes of handling at 1 kHz
// physics"): simulate() of 600 s of random handling, 1 kHz MuJoCo physics, 100 Hz truth. The
// counters give the physics steps and the real-time factor (simulated s per wall s).
#include <benchmark/benchmark.h>

#include "imubench/sim/simulate.hpp"

namespace imubench::sim {
namespace {

void simulateRandomHandlingBench(benchmark::State& bench) {
  RandomHandlingBlock handling;
  handling.duration_s = static_cast<double>(bench.range(0));
  MotionScript script;
  script.steps = {handling};
  const SimParams params;  // physics_dt_s = 0.001, sample_rate_hz = 100
  SimStats stats;
  double wall_s = 0.0;
  for (auto _ : bench) {
    TruthStream truth = simulate(script, Environment{}, params, 1, &stats);
    benchmark::DoNotOptimize(truth.data());
    wall_s += stats.wall_time_s;
  }
  bench.counters["physics_steps"] = static_cast<double>(stats.physics_steps);
  bench.counters["real_time_factor"] =
      benchmark::Counter(handling.duration_s * static_cast<double>(bench.iterations()) / wall_s);
  bench.counters["ns_per_step"] =
      benchmark::Counter(1e9 * wall_s / (static_cast<double>(stats.physics_steps) * static_cast<double>(bench.iterations())));
}
BENCHMARK(simulateRandomHandlingBench)->Arg(600)->Unit(benchmark::kSecond)->Iterations(3);

}  // namespace
}  // namespace imubench::sim

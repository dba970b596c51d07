// Time of one ellipsoid fit (algebraic seed + Ceres refinement) on 5,000 points covering the sphere
// (uniform noise of +-0.3 uT per axis), the size of a 50 s hand-held window at 100 Hz (issue 4: target < 50 ms, Release build).
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "imubench/magfit/ellipsoid_fit.hpp"

namespace imubench {
namespace {

std::vector<Eigen::Vector3d> benchPoints(int n) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Matrix3d W;
  W << 1.10, 0.05, -0.03, 0.02, 0.92, 0.04, -0.06, 0.04, 1.02;
  const Eigen::Vector3d V(25.0, -40.0, 15.0);
  std::vector<Eigen::Vector3d> m;
  while (static_cast<int>(m.size()) < n) {
    const Eigen::Vector3d d(u(rng), u(rng), u(rng));
    if (d.squaredNorm() > 1.0 || d.squaredNorm() < 1e-6) continue;  // uniform directions by rejection
    m.push_back(W * (54.5 * d.normalized()) + V + 0.3 * Eigen::Vector3d(u(rng), u(rng), u(rng)));
  }
  return m;
}

void fitEllipsoidBench(benchmark::State& bench) {
  const std::vector<Eigen::Vector3d> m = benchPoints(static_cast<int>(bench.range(0)));
  for (auto _ : bench) {
    EllipsoidFitResult fit = fitEllipsoid(m);
    benchmark::DoNotOptimize(fit.hard_iron_uT);
    if (!fit.ok) bench.SkipWithError(fit.refusal.c_str());
  }
}
BENCHMARK(fitEllipsoidBench)->Arg(500)->Arg(5000)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace imubench

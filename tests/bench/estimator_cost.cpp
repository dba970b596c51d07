// Instructions per sample of every estimator of a scenario, counted by callgrind on the scenario's
// own samples (tools/callgrind_cost.sh runs it). The simulation and the sensor model run
// uninstrumented; each estimator's loop - step(), q_WB() and diagnostics(), as a run calls them -
// is counted on its own and dumped under the estimator's name. Outside valgrind the client
// requests are no-ops and the program only prints the sample count.
#include <valgrind/callgrind.h>

#include <cstdio>
#include <exception>
#include <vector>

#include "imubench/app/run.hpp"
#include "imubench/app/scenario.hpp"
#include "imubench/estimator/registry.hpp"

namespace {

using namespace imubench;

// noinline: one place for callgrind to attribute the loop to
[[gnu::noinline]] double runSamples(Estimator& estimator, const ImuStream& imu, double nominal_dt_s,
                                    std::vector<double>& diagnostics) {
  double sink = 0.0;
  for (std::size_t k = 0; k < imu.size(); ++k) {
    estimator.step(imu[k], k == 0 ? nominal_dt_s : imu[k].t_s - imu[k - 1].t_s);
    sink += estimator.q_WB().w();
    estimator.diagnostics(diagnostics);
    sink += diagnostics.empty() ? 0.0 : diagnostics.front();
  }
  return sink;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: estimator_cost SCENARIO.yaml\n");
    return 2;
  }
  try {
    const app::Scenario scenario = app::loadScenario(argv[1]);
    const app::Handling handling = app::simulateHandling(scenario);
    const app::Measurement m = app::measureSensor(scenario, app::truthOnHandling(handling, scenario));
    const ImuStream& imu = m.imu;
    const app::EllipsoidBaseline ellipsoid = app::fitEllipsoidBaseline(m.truth, imu, m.sensor_truth, scenario.evaluation,
                                                                       scenario.calibration_window);
    const auto specs = app::withFixedCalibration(scenario.estimators, ellipsoid.fit).run;
    std::printf("samples %zu\n", imu.size());
    for (const auto& spec : specs) {
      auto estimator = makeEstimator(spec);
      estimator->reset();
      std::vector<double> diagnostics(estimator->diagnosticNames().size());
      CALLGRIND_START_INSTRUMENTATION;
      CALLGRIND_ZERO_STATS;
      const double sink = runSamples(*estimator, imu, 1.0 / scenario.simulation.sample_rate_hz, diagnostics);
      CALLGRIND_DUMP_STATS_AT(spec.name.c_str());
      CALLGRIND_STOP_INSTRUMENTATION;
      std::printf("estimator %s %s %.17g\n", spec.name.c_str(), spec.typeName(), sink);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "estimator_cost: %s\n", e.what());
    return 1;
  }
  return 0;
}

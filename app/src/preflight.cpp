#include "imubench/app/preflight.hpp"

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <string_view>
#include <utility>

#include "imubench/app/errors.hpp"
#include "imubench/app/run.hpp"
#include "imubench/app/yaml_reader.hpp"
#include "imubench/core/format.hpp"

namespace imubench::app {
namespace {

// Memory model of a run (runScenario() streams its stages in chunks and holds per sample only the
// columns its whole-series scores and figures read, run_columns.hpp), set against the peak RSS
// (/usr/bin/time) with PNGs of static_day (8,640,001 samples, mahony6, no magnetometer columns:
// 181 MB), static_day_paper (the same with paper: 8 channels kept, the magnetometer, 1.54 GB),
// static_long (720,001 samples) and paper_desk_rotation_9axis (67,001 samples, 8 estimators, the
// magnetometer and the stream for the two fitted estimators): the time and phase columns and a
// figure's transient; the readings and the true field when the run reads the magnetometer (V only
// once it changes); the kept stream when *_ellipsoid estimators step after it; per estimator its
// heading errors and the channels it keeps (keptWhenStreamed(): its est_*.csv is streamed, the
// other channels are never held, each kept one copied once for a score or figure), and for one
// that calibrates, its direction error and field norm while it is scored (its V^ and W^ are
// scored as it steps, not held). It errs high.
constexpr double kBaseBytes = 64e6;                    // the process before the run: libraries, model
constexpr double kBytesPerSample = 16.0;               // t, phase, labels
constexpr double kBytesPerMagSample = 72.0;            // m_B, h_B; the scoring mask, a figure's norms
constexpr double kBytesPerKeptStreamSample = 128.0;    // the imu sample and true attitude, for the fitted
constexpr double kBytesPerEstimatorSample = 16.0;      // signed and unsigned heading error
constexpr double kBytesPerCalibratingSample = 24.0;    // the direction error and |h^| while scored
constexpr double kBytesPerChannelSample = 16.0;        // a kept diagnostic value and its copy for scoring
constexpr double kBytesPerSegment = 1024.0;          // expanded timeline and its seeded data
constexpr double kChannelsUnknown = 32.0;            // kept channels assumed when not constructed
constexpr double kSecondsPerPhysicsStep = 2.2e-6;    // random_handling.yaml, README
constexpr double kLeastSamples = 2.0;                // one interval: the estimators' first dt

std::string bytesText(double bytes) {
  if (bytes >= 1e9) return formatNumber("%.3g", bytes / 1e9) + " GB";
  return formatNumber("%.3g", bytes / 1e6) + " MB";
}

std::string durationText(double seconds) {
  if (seconds >= 86400.0) return formatNumber("%.3g", seconds / 86400.0) + " days";
  if (seconds >= 3600.0) return formatNumber("%.3g", seconds / 3600.0) + " h";
  if (seconds >= 60.0) return formatNumber("%.3g", seconds / 60.0) + " min";
  return formatNumber("%.3g", seconds) + " s";
}

/// An exact integer while it is one (below 2^53), else three digits.
std::string countText(double n) { return formatNumber(n < 9e15 ? "%.0f" : "%.3g", n); }

/// The channels of spec a run keeps in memory (keptWhenStreamed(), with plots: the larger count).
double channelsOf(const EstimatorSpec& spec, bool construct) {
  if (!construct) return kChannelsUnknown;
  const auto names = makeEstimator(spec)->diagnosticNames();
  return static_cast<double>(
      std::count_if(names.begin(), names.end(), [](std::string_view name) { return keptWhenStreamed(std::string(name), true); }));
}

/// Whether an estimator of spec exposes V^ and W^ (assumed without constructing it).
bool calibrates(const EstimatorSpec& spec, bool construct) {
  if (!construct) return true;
  std::vector<std::string> names;
  for (const auto name : makeEstimator(spec)->diagnosticNames()) names.emplace_back(name);
  return exposesCalibration(names);
}

RunCost estimate(const Scenario& scenario, bool construct_estimators) {
  const sim::TimelineSize timeline = sim::timelineSize(scenario.motion);
  RunCost cost;
  cost.duration_s = timeline.duration_s;
  cost.samples = scenario.simulation.sampleCount(timeline.duration_s);
  cost.physics_steps = scenario.simulation.physicsStepCount(timeline.duration_s);
  cost.timeline_segments = timeline.segments;
  // the rough estimate (estimators not constructed, the timeline not expanded) assumes the worst
  double per_sample = kBytesPerSample;
  if (!construct_estimators || readsMagnetometer(scenario)) per_sample += kBytesPerMagSample;
  if (!construct_estimators || streamsWithFit(scenario)) per_sample += kBytesPerKeptStreamSample;
  for (const auto& spec : scenario.estimators) {
    per_sample += kBytesPerEstimatorSample + kBytesPerChannelSample * channelsOf(spec, construct_estimators);
    if (calibrates(spec, construct_estimators)) per_sample += kBytesPerCalibratingSample;
  }
  cost.memory_bytes = kBaseBytes + per_sample * cost.samples + kBytesPerSegment * timeline.segments;
  return cost;
}

/// The model file a scenario names: present, a regular file (not a FIFO or /dev/zero, which would
/// block the loader) and a model simulate() can use.
void checkModelFile(const sim::SimParams& simulation, std::vector<std::string>& problems) {
  if (simulation.model_file.empty()) return;
  const std::string key = "simulation.model_file = " + simulation.model_file + ": ";
  std::error_code ec;
  const auto status = std::filesystem::status(simulation.model_file, ec);
  if (!std::filesystem::exists(status)) {
    problems.push_back(key + "no such file (a path is relative to the working directory)");
  } else if (!std::filesystem::is_regular_file(status)) {
    problems.push_back(key + "not a regular file");
  } else if (const std::string problem = sim::modelProblem(simulation); !problem.empty()) {
    problems.push_back(key + problem);
  }
}

}  // namespace

RunLimits RunLimits::ofThisMachine(bool allow_large) {
  RunLimits limits;
  limits.machine_memory_bytes =
      static_cast<double>(::sysconf(_SC_PHYS_PAGES)) * static_cast<double>(::sysconf(_SC_PAGE_SIZE));
  limits.allow_large = allow_large;
  return limits;
}

RunCost estimateRunCost(const Scenario& scenario) { return estimate(scenario, true); }

std::vector<std::string> preflightProblems(const Scenario& scenario, const RunLimits& limits) {
  std::vector<std::string> problems;
  checkModelFile(scenario.simulation, problems);

  const sim::SimParams& sim = scenario.simulation;
  const sim::TimelineSize timeline = sim::timelineSize(scenario.motion);
  const double samples = sim.sampleCount(timeline.duration_s);
  const std::string rate = "simulation.sample_rate_hz = " + formatExact(sim.sample_rate_hz);
  if (samples < kLeastSamples) {
    problems.push_back(rate + ": " + formatExact(timeline.duration_s) + " s of motion gives " +
                       countText(samples) + " sample; the estimators need at least 2 (raise the rate or lengthen the motion)");
  }
  if (timeline.shortest_phase_s > 0.0 && timeline.shortest_phase_s < sim.physics_dt_s) {
    problems.push_back("motion: a phase of " + formatExact(timeline.shortest_phase_s) +
                       " s is shorter than one physics step (simulation.physics_dt_s = " + formatExact(sim.physics_dt_s) +
                       " s); every phase must last at least one step");
  }

  const double drop = scenario.sensor.timing.drop_probability;
  if (drop > 0.0 && samples * (1.0 - drop) < kLeastSamples) {
    problems.push_back("sensor.timing.drop_probability = " + formatExact(drop) + ": keeps about " +
                       formatNumber("%.3g", samples * (1.0 - drop)) + " of the " + countText(samples) +
                       " samples; at least 2 must remain");
  }

  // cost: the estimators are built (to count their channels) only once their buffers are known to
  // fit, so that the check never allocates what it refuses
  const double memory_allowed = limits.machine_memory_bytes * (limits.allow_large ? 1.0 : 0.5);
  const RunCost rough = estimate(scenario, false);
  const RunCost cost = rough.memory_bytes <= memory_allowed ? estimate(scenario, true) : rough;
  const std::string size_text = countText(cost.samples) + " samples and " + countText(cost.physics_steps) +
                                " physics steps over " + formatExact(cost.duration_s) + " s of motion";
  const std::string remedy = " (shorten the motion, lower simulation.sample_rate_hz or raise simulation.physics_dt_s)";
  const std::string steps_text =
      "about " + durationText(cost.physics_steps * kSecondsPerPhysicsStep) + " of simulation at " +
      formatNumber("%.2g", kSecondsPerPhysicsStep * 1e6) + " us a step";
  if (cost.physics_steps > kMaxRunPhysicsSteps) {
    problems.push_back("simulation.physics_dt_s = " + formatExact(sim.physics_dt_s) + ": " + size_text + ", " +
                       steps_text + "; more than " + formatNumber("%.2g", kMaxRunPhysicsSteps) +
                       " steps cannot finish" + remedy);
  } else if (cost.physics_steps > kLargePhysicsSteps && !limits.allow_large) {
    problems.push_back("simulation.physics_dt_s = " + formatExact(sim.physics_dt_s) + ": " + size_text + ", " +
                       steps_text + "; more than " + formatNumber("%.2g", kLargePhysicsSteps) +
                       " steps needs --allow-large" + remedy);
  }
  const std::string memory_text = "estimated peak memory " + bytesText(cost.memory_bytes) + " for " + size_text;
  if (cost.memory_bytes > limits.machine_memory_bytes) {
    problems.push_back("motion: " + memory_text + ", more than this machine's " +
                       bytesText(limits.machine_memory_bytes) + remedy);
  } else if (cost.memory_bytes > memory_allowed) {
    problems.push_back("motion: " + memory_text + ", more than half of this machine's " +
                       bytesText(limits.machine_memory_bytes) + "; needs --allow-large" + remedy);
  }
  return problems;
}

void checkPreflight(const Scenario& scenario, const RunLimits& limits) {
  std::vector<std::string> problems = preflightProblems(scenario, limits);
  if (problems.empty()) return;
  for (auto& p : problems) p = scenario.source + ": " + p;
  throw InputError(problems);
}

}  // namespace imubench::app

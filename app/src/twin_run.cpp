#include "imubench/app/twin_run.hpp"

#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

#include "imubench/app/errors.hpp"
#include "imubench/app/parallel.hpp"
#include "imubench/app/recorded_motion.hpp"
#include "imubench/app/run.hpp"
#include "imubench/twin/device_profile.hpp"
#include "imubench/twin/reference_alignment.hpp"
#include "imubench/twin/still_at_rest.hpp"

namespace imubench::app {
namespace {

LoadedProfile loadedProfileOf(const twin::DeviceProfile& p) {
  LoadedProfile out;
  out.sensor = p.sensor;
  out.environment = p.environment;
  out.disturbances = p.disturbances;
  if (p.alignment) {
    out.has_alignment = true;
    out.alignment.lever_arm = p.alignment->lever_arm_S_m;
    out.alignment.rotation = p.alignment->rotation_MS;
    out.alignment.time_offset_s = p.alignment->time_offset_s.value;
  }
  return out;
}

/// The twin's stream in the real log's shape: its readings, the reference its motion would have
/// given on the rows where the real log has one, every row's step the nominal one.
RecordedLog twinLog(const RecordedLog& log, const Measurement& m, const twin::RecordedReference& reference) {
  RecordedLog out;
  out.path = log.path;
  out.layout = log.layout;
  out.imu = m.imu;
  out.nominal_dt_s = log.nominal_dt_s;
  out.dt_s.assign(m.imu.size(), log.nominal_dt_s);
  out.line_of = log.line_of;
  out.movement = log.movement;
  out.phase = log.phase;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  out.q_ref_WB.resize(m.truth.size());
  out.p_ref_W.resize(m.truth.size());
  for (std::size_t k = 0; k < m.truth.size(); ++k) {
    const bool real_has = log.q_ref_WB[k].coeffs().allFinite();
    out.q_ref_WB[k] = real_has ? reference.q_WM[k] : Eigen::Quaterniond(nan, nan, nan, nan);
    out.p_ref_W[k] = reference.p_W[k];
  }
  return out;
}

}  // namespace

Scenario twinScenario(const RecordedLog& log, const LoadedProfile& profile) {
  Scenario s;
  s.name = logStem(log.path) + "_twin";
  // the rate of the log's span over its intervals (not 1 / the median step, whose last digit would
  // cost the twin its last row), physics at a whole multiple of it, 1 kHz or faster
  const double duration_s = log.imu.back().t_s - log.imu.front().t_s;
  s.simulation.sample_rate_hz = static_cast<double>(log.rows() - 1) / duration_s;
  const double steps = std::ceil(1000.0 / s.simulation.sample_rate_hz);
  s.simulation.physics_dt_s = 1.0 / (steps * s.simulation.sample_rate_hz);
  s.environment = profile.environment;
  s.sensor = profile.sensor;
  s.disturbances = profile.disturbances;
  sim::RecordedPhase phase;
  phase.file = log.path.string();
  // the reference's own noise where the module rests is no motion (twin/still_at_rest.hpp)
  phase.poses = std::make_shared<const sim::RecordedPoses>(
      twin::stillAtRest(recordedPoses(log), twin::findRestSegments(log.imu, log.nominal_dt_s)));
  phase.duration_s = duration_s;
  if (profile.has_alignment) phase.alignment = profile.alignment;
  s.motion.steps = {phase};
  std::vector<std::string> errors;
  s.motion.validate("motion", errors);
  if (!errors.empty()) throw InputError(errors);
  return s;
}

void requireTwinReference(const RecordedLog& log) {
  if (!log.hasReference() || log.p_ref_W.empty()) {
    throw InputError(log.path.string() + ": has no reference " +
                     std::string(log.hasReference() ? "position" : "orientation") +
                     ": a twin follows the recorded motion and is scored against it, so it needs the reference "
                     "orientation and position (`imubench identify` works without them)");
  }
}

TwinTrial runTwin(const RecordedLog& log, const ReplayConfig& config, const LoadedProfile* given_profile, int seeds,
                  unsigned threads, bool keep_every_twin) {
  requireTwinReference(log);
  TwinTrial trial;
  trial.name = logStem(log.path);
  trial.real = &log;
  trial.seeds = seeds;
  const sim::RecordedPoses poses = recordedPoses(log);
  if (given_profile != nullptr) {
    trial.profile = *given_profile;
  } else {
    try {
      const twin::DeviceProfile identified = twin::identifyDevice(log.imu, log.nominal_dt_s, {}, &poses, log.movement);
      trial.profile = loadedProfileOf(identified);
      trial.profile_yaml = deviceProfileYaml(identified, log.path.string());
    } catch (const std::invalid_argument& e) {
      throw InputError(log.path.string() + ": cannot identify its device: " + e.what() +
                       " (identify it with `imubench identify LOG --rest FROM:TO` and give it with --profile)");
    }
  }

  Scenario scenario = twinScenario(log, trial.profile);
  const Handling handling = simulateHandling(scenario);
  if (handling.truth.size() != log.rows()) {
    throw std::runtime_error(log.path.string() + ": the twin has " + std::to_string(handling.truth.size()) +
                             " truth samples for " + std::to_string(log.rows()) + " rows");
  }
  const TruthStream truth = truthOnHandling(handling, scenario);
  const twin::RecordedReference reference = twin::referenceAsRecorded(
      truth, trial.profile.has_alignment ? trial.profile.alignment : sim::RecordedAlignment{});
  std::vector<RecordedLog> twins(static_cast<std::size_t>(seeds));
  for (int i = 0; i < seeds; ++i) {
    scenario.sensor_seed = static_cast<std::uint64_t>(i + 1);
    const Measurement m = measureSensor(scenario, truth);
    if (m.imu.size() != log.rows()) {
      throw InputError(log.path.string() + ": the profile drops samples; a twin needs one per row");
    }
    twins[static_cast<std::size_t>(i)] = twinLog(log, m, reference);
  }
  trial.residuals = twin::truthResiduals(log.imu, truth, twin::comparableRows(poses, log.movement, 0.1),
                                         trial.profile.sensor.gyro.turn_on_bias, trial.profile.sensor.accel.bias);

  // every estimator on the real log and on each twin: one job each, written to its own slot
  const std::size_t n_est = config.estimators.size(), per = static_cast<std::size_t>(seeds) + 1;
  trial.estimates.resize(n_est);
  for (auto& e : trial.estimates) {
    e.simulated.resize(static_cast<std::size_t>(seeds));
    if (keep_every_twin) e.later_twins.resize(static_cast<std::size_t>(seeds) - 1);
  }
  parallelFor(n_est * per, threads, [&](std::size_t job) {
    const std::size_t e = job / per, j = job % per;
    const EstimatorSpec& spec = config.estimators[e];
    if (j == 0) {
      trial.estimates[e].real = replayEstimator(spec, log, config.evaluation, true);
      return;
    }
    ReplayEstimate estimate = replayEstimator(spec, twins[j - 1], config.evaluation, j == 1 || keep_every_twin);
    trial.estimates[e].simulated[j - 1] = estimate.score;
    if (j == 1) {
      trial.estimates[e].first_twin = std::move(estimate);
    } else if (keep_every_twin) {
      trial.estimates[e].later_twins[j - 2] = std::move(estimate.result);
    }
  });
  trial.twin_log = std::move(twins.front());
  return trial;
}

}  // namespace imubench::app

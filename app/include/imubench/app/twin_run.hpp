#pragma once
// A recorded trial and its simulated twins (`imubench twin`): the recorded motion (the log's
// reference, sim/motion/recorded.hpp) driven through MuJoCo once, the identified (or given)
// sensor profile measuring it with N sensor seeds, and every configured estimator run on the real
// log and on each twin, scored with the same protocol (replay.hpp) against each one's reference:
// the real log's optical reference, the twin's truth (on the rows where the real reference
// exists, so both score the same instants).

#include <cstdint>
#include <string>
#include <vector>

#include "imubench/app/device_profile_yaml.hpp"
#include "imubench/app/recorded_log.hpp"
#include "imubench/app/replay.hpp"
#include "imubench/app/replay_config.hpp"
#include "imubench/twin/truth_residuals.hpp"

namespace imubench::app {

/// One estimator on the real log and on the twins.
struct TwinEstimate {
  ReplayEstimate real;                    ///< with its streams
  std::vector<ReplayScore> simulated;     ///< one per seed
  ReplayEstimate first_twin;              ///< seed 1 with its streams (for the figures)
  std::vector<EstimatorResult> later_twins;  ///< seeds 2..N with their streams (only with keep_every_twin)
};

struct TwinTrial {
  std::string name;                      ///< the log's stem
  const RecordedLog* real = nullptr;     ///< the recorded log (the caller's; must outlive the trial)
  LoadedProfile profile;                 ///< what the twin was simulated with
  std::string profile_yaml;              ///< the identified profile's text (empty when given)
  twin::TruthResiduals residuals;        ///< the twin's truth against the recording (movement rows)
  RecordedLog twin_log;                  ///< seed 1's stream in the log's shape, its truth as reference
  std::vector<TwinEstimate> estimates;   ///< in config order
  int seeds = 0;
};

/// The scenario a twin is simulated with: the log's rate, physics at an integer multiple of it
/// (1 kHz or faster), the recorded motion with the profile's alignment, held still over the
/// log's rest segments (twin/still_at_rest.hpp), its sensor and field.
Scenario twinScenario(const RecordedLog& log, const LoadedProfile& profile);

/// InputError unless the log has a reference orientation and position (a twin follows the
/// recorded motion and is scored against it).
void requireTwinReference(const RecordedLog& log);

/// Builds the twins and scores every estimator. InputError if the log has no reference
/// orientation and position (a twin follows the recorded motion) or if the profile cannot be
/// identified from it. threads: worker threads (the results do not depend on them).
/// keep_every_twin: keep every seed's estimates and diagnostics (later_twins), not only seed 1's.
TwinTrial runTwin(const RecordedLog& log, const ReplayConfig& config, const LoadedProfile* given_profile, int seeds,
                  unsigned threads, bool keep_every_twin = false);

}  // namespace imubench::app

#pragma once
// Replay: the configured estimators on a recorded log, scored against the log's own reference
// with BROAD's protocol (docs/replay.md), written as a run folder:
//   est_<name>.csv   one row per log row, in the log's order: t,q_w,q_x,q_y,q_z,heading_deg,diagnostics
//   metrics.json     the log's check figures and findings, per estimator the RMSEs (with and without a
//                    constant heading offset) and per phase; the same bytes as `benchmark` writes
//   summary.md, resolved.yaml, timing.json, PNGs (attitude error over time, Euler angles)
// Each estimator gets each row's real step (RecordedLog::dt_s) and its fresh bits.

#include <Eigen/Geometry>
#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "imubench/app/recorded_log.hpp"
#include "imubench/app/replay_config.hpp"
#include "imubench/app/run.hpp"
#include "imubench/eval/attitude_error.hpp"
#include "imubench/eval/phase_split.hpp"

namespace imubench::app {

/// Everything a replay reports of one estimate (an estimator's or the logger's own).
struct ReplayScore {
  eval::AttitudeMetrics attitude;             ///< over the scored rows with a reference
  eval::HeadingOffsetRemoved offset_removed;  ///< the same with one constant heading offset removed
  std::vector<eval::LabelledMetrics> phases;  ///< per phase label over every row with a reference
  double mag_calibrated_time_s = std::numeric_limits<double>::quiet_NaN();  ///< first row its mag_calibrated flag is set
  double mag_calibrated_fraction = std::numeric_limits<double>::quiet_NaN();  ///< rows with the flag set (estimators with one)
  /// NaN, zero or non-unit quaternions over every row, scored or not (eval::isValidEstimate()):
  /// with any, the estimate is flagged and not reported as a score, as in a run's metrics.json
  eval::InvalidEstimates invalid;
  double first_invalid_t_s = std::numeric_limits<double>::quiet_NaN();  ///< time of the first one (s)

  /// invalidEstimatesText() of this score.
  std::string invalidText() const { return invalidEstimatesText(invalid, first_invalid_t_s); }
};

/// The environment the log's estimators may know: the config's values where set, the rest from the
/// log by ReplayEnvironment's rules.
KnownEnvironment logEnvironment(const ReplayEnvironment& config, const RecordedLog& log);

/// config for one log: its environment completed by logEnvironment() and applied to the estimators
/// (EstimatorSpec::applyEnvironment: what a spec sets, it keeps).
ReplayConfig configForLog(const ReplayConfig& config, const RecordedLog& log);

/// The rows that are scored: at or after warmup_s from the first row and, with movement_only,
/// labelled movement (rows without a reference are skipped by the scoring itself).
std::vector<std::uint8_t> replayMask(const RecordedLog& log, const ReplayEvalParams& params);

/// The phase of each row: the log's phase column, else "rest"/"movement" from its movement
/// column; empty if it has neither.
std::vector<std::string> replayPhases(const RecordedLog& log);

/// Scores an estimate of every row against the log's reference (all NaN without a reference).
/// mag_calibrated: the estimator's flag channel per row, or empty.
ReplayScore scoreReplay(const RecordedLog& log, std::span<const Eigen::Quaterniond> q_est_WB,
                        std::span<const double> mag_calibrated, std::span<const std::uint8_t> mask,
                        std::span<const std::string> phases);

/// One estimator run on a log and its score.
struct ReplayEstimate {
  EstimatorResult result;  ///< its output per row (empty streams if not kept)
  ReplayScore score;
};

/// Runs spec on the log (each row's real step) and scores it; keep_streams = false frees the
/// estimates and diagnostics after scoring (a benchmark keeps only the scores).
ReplayEstimate replayEstimator(const EstimatorSpec& spec, const RecordedLog& log, const ReplayEvalParams& params,
                               bool keep_streams);

/// The logger's own estimate scored like an estimator (nullopt if the log has none).
std::optional<ReplayScore> scoreDeviceEstimate(const RecordedLog& log, const ReplayEvalParams& params);

struct ReplayOptions {
  std::filesystem::path out_dir;  ///< the run folder to create
  bool force = false;             ///< replace out_dir if it exists (only once the replay completed)
  unsigned threads = 0;           ///< worker threads; 0 = hardware threads; results do not depend on it
  bool plots = true;
};

struct ReplayResult {
  std::filesystem::path folder;
  std::filesystem::path summary;
  std::vector<std::filesystem::path> plots;
  std::vector<ReplayEstimate> estimates;  ///< in config order
};

/// The folder a replay writes by default: results/<config name>/<log name without .csv/.csv.gz>.
std::filesystem::path defaultReplayFolder(const ReplayConfig& config, const std::filesystem::path& log_path);

/// The log's file name without .csv or .csv.gz: the trial's name in tables and folders.
std::string logStem(const std::filesystem::path& log_path);

/// timing.json of a replay or benchmark: the worker count under workers_key, extra counts, each
/// stage's wall time and the total (s).
std::string stageTimingJson(const char* workers_key, unsigned workers,
                            const std::vector<std::pair<std::string, std::int64_t>>& counts,
                            const std::vector<std::pair<std::string, double>>& stages_wall_s, double total_wall_s);

/// Reads and checks the log (InputError on a bad log, before anything is written), runs every
/// estimator and writes the run folder atomically. Progress lines go to out, the log's warnings to
/// err.
ReplayResult replayLog(const ReplayConfig& config, const std::filesystem::path& log_path, const ReplayOptions& options,
                       std::ostream& out, std::ostream& err);

}  // namespace imubench::app

#pragma once
// What `imubench twin` writes for a trial (into a folder that exists):
//   profile.yaml        the profile the twin was simulated with (identified, or the given file's text)
//   twin.csv            per estimator: real and simulated (mean, std over seeds) RMSE, and their ratio
//   summary.md          the truth residuals and that table
//   heading_error.png   heading error over time of every estimator, real against simulated (seed 1)
//   signals.png         the real against the simulated gyroscope and magnetometer, per axis
// with --diagnostics also (writeTwinDiagnostics)
//   est_<name>_real.csv, est_<name>_twin<seed>.csv   replay's est_<name>.csv of the real log and of
//                       each twin (estimate, heading, every diagnostic channel)
//   twin_reference.csv  t,q_w,q_x,q_y,q_z: the reference each twin is scored against (empty where
//                       the real log has none; the real log's is in the log)
// and over a folder one table of every trial (twinFolderMarkdown, twinCsv).

#include <filesystem>
#include <string>
#include <vector>

#include "imubench/app/twin_run.hpp"

namespace imubench::app {

/// The simulated figure over seeds: mean and sample std (0 with one seed).
struct SeedSpread {
  double mean = 0.0, std = 0.0;
};
SeedSpread seedSpread(const std::vector<ReplayScore>& scores, double eval::AttitudeMetrics::*figure);

/// twin.csv rows of a trial (with the header when header is true).
std::string twinCsv(const std::vector<const TwinTrial*>& trials);

/// summary.md of one trial.
std::string twinTrialMarkdown(const TwinTrial& trial);

/// summary.md over a folder: one table of every trial and estimator, the mean ratio per estimator.
std::string twinFolderMarkdown(const std::vector<const TwinTrial*>& trials, const std::filesystem::path& folder);

/// Writes a trial's files into dir; returns the PNG names (none unless plots).
std::vector<std::string> writeTwinTrial(const std::filesystem::path& dir, const TwinTrial& trial,
                                        const std::string& given_profile_text, bool plots, unsigned threads);

/// The est_*.csv of the real log and of every twin and twin_reference.csv (the trial must come
/// from runTwin with keep_every_twin).
void writeTwinDiagnostics(const std::filesystem::path& dir, const TwinTrial& trial);

}  // namespace imubench::app

#pragma once
// The PNGs of a run are drawn in parallel with its other files: each figure is a job that writes
// one file into the run folder. The jobs run after the figure builders have returned, so a job
// owns the data it draws (copied into it) and may refer only to what outlives it: the run's
// scenario, truth and estimator results.

#include <filesystem>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "imubench/app/run.hpp"
#include "imubench/eval/plot.hpp"

namespace imubench::app {

class FigureJobs {
 public:
  using Draw = std::function<bool(const std::string& path, std::string* error)>;

  /// Figures go into dir; their file names are appended to plots and their jobs to jobs.
  FigureJobs(std::filesystem::path dir, std::vector<std::string>& plots, std::vector<std::function<void()>>& jobs)
      : dir_(std::move(dir)), plots_(plots), jobs_(jobs) {}

  /// Adds file, drawn by draw(path, &error); the job throws std::runtime_error naming the file
  /// if draw returns false.
  void add(const std::string& file, Draw draw);
  /// Adds file drawn from figure by eval::writePlotPng.
  void add(const std::string& file, eval::Figure figure);

 private:
  std::filesystem::path dir_;
  std::vector<std::string>& plots_;
  std::vector<std::function<void()>>& jobs_;
};

/// A line series named name through (x, y), reduced by eval::decimateForPlot() (x ascending).
eval::Series lineSeries(std::string name, std::span<const double> x, std::span<const double> y, double y_scale = 1.0);

/// One series of a diagnostic channel for every estimator that has it, named "<estimator> <label>".
std::vector<eval::Series> channelSeries(const std::vector<EstimatorResult>& results, const std::vector<double>& t,
                                        const std::string& channel, const std::string& label);

/// The diagnostic channels the figures of a run read (run_figures, calibration_figures): a run keeps
/// them in memory only when it draws.
const std::vector<std::string>& figureChannels();

}  // namespace imubench::app

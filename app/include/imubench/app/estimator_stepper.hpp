#pragma once
// One estimator stepped over a stream a sample at a time: what a run, a replay and a twin share.
// It streams every channel of every sample into est_<name>.csv as it goes and keeps in memory only
// the channels asked for, so that a run fed in chunks holds neither its stream nor its diagnostics.

#include <Eigen/Geometry>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "imubench/app/estimate_csv.hpp"
#include "imubench/app/run.hpp"
#include "imubench/core/streams.hpp"
#include "imubench/estimator/registry.hpp"

namespace imubench::app {

class EstimatorStepper {
 public:
  /// A fresh estimator of spec. keep(name) picks the channels held; csv_path, if not empty, gets
  /// every channel of every sample. expected_samples (if known) sizes the kept channels once.
  EstimatorStepper(const EstimatorSpec& spec, const std::function<bool(const std::string&)>& keep,
                   const std::filesystem::path& csv_path, std::size_t expected_samples = 0);

  /// Feeds one sample, the step into it dt_s; returns the estimate after it.
  Eigen::Quaterniond step(const ImuSample& sample, double dt_s);
  /// Every diagnostic channel's name, and its value after the last step (all of them, kept or not).
  std::span<const std::string_view> rowNames() const { return estimator_->diagnosticNames(); }
  std::span<const double> row() const { return row_; }

  /// The result so far: spec, the kept channels' names and values (q_WB and the scores left to the
  /// caller). Closes the csv; call once, at the end (throws std::runtime_error if writing failed).
  EstimatorResult finish();

 private:
  EstimatorResult result_;
  std::unique_ptr<Estimator> estimator_;
  std::vector<std::size_t> kept_;  // indices into row_
  std::vector<double> row_;
  std::optional<EstimateCsv> csv_;
};

}  // namespace imubench::app

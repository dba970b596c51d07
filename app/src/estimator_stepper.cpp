#include "imubench/app/estimator_stepper.hpp"

#include <span>
#include <utility>

namespace imubench::app {

EstimatorStepper::EstimatorStepper(const EstimatorSpec& spec, const std::function<bool(const std::string&)>& keep,
                                   const std::filesystem::path& csv_path, std::size_t expected_samples)
    : estimator_(makeEstimator(spec)) {
  result_.spec = spec;
  estimator_->reset();
  std::vector<std::string> names;
  for (const auto name : estimator_->diagnosticNames()) {
    names.emplace_back(name);
    if (!keep(names.back())) continue;
    kept_.push_back(names.size() - 1);
    result_.diagnostic_names.push_back(names.back());
  }
  row_.resize(names.size());
  result_.diagnostics.reserve(expected_samples * kept_.size());
  if (!csv_path.empty()) csv_.emplace(csv_path, names);
}

Eigen::Quaterniond EstimatorStepper::step(const ImuSample& sample, double dt_s) {
  estimator_->step(sample, dt_s);
  const Eigen::Quaterniond q = estimator_->q_WB();
  estimator_->diagnostics(std::span<double>(row_));
  for (const std::size_t j : kept_) result_.diagnostics.push_back(row_[j]);
  if (csv_) csv_->row(sample.t_s, q, row_);
  return q;
}

EstimatorResult EstimatorStepper::finish() {
  if (csv_) csv_->close();
  return std::move(result_);
}

}  // namespace imubench::app

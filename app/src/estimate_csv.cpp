#include "imubench/app/estimate_csv.hpp"

#include "imubench/app/sample_digits.hpp"
#include "imubench/core/params.hpp"
#include "imubench/estimator/quaternion.hpp"

namespace imubench::app {
namespace {

std::vector<std::string> estimateColumns(const std::vector<std::string>& diagnostic_names) {
  std::vector<std::string> columns = {"t", "q_w", "q_x", "q_y", "q_z", "heading_deg"};
  columns.insert(columns.end(), diagnostic_names.begin(), diagnostic_names.end());
  return columns;
}

}  // namespace

EstimateCsv::EstimateCsv(const std::filesystem::path& path, const std::vector<std::string>& diagnostic_names)
    : csv_(path, estimateColumns(diagnostic_names), sampleDigits(6 + diagnostic_names.size())) {}

void EstimateCsv::row(double t_s, const Eigen::Quaterniond& q_WB, std::span<const double> diagnostics) {
  csv_ << t_s << q_WB.w() << q_WB.x() << q_WB.y() << q_WB.z() << headingRad(q_WB) * kRadToDeg;
  for (const double d : diagnostics) csv_ << d;
  csv_.endRow();
}

}  // namespace imubench::app

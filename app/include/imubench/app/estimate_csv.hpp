#pragma once
// est_<name>.csv, an estimator's output row by row: t (of the imu sample), q_w, q_x, q_y, q_z,
// heading_deg and every diagnostic channel. A run streams each row as the estimator steps, so
// that the diagnostics of the whole run never sit in memory; replays write theirs from a result.

#include <Eigen/Geometry>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "imubench/app/csv.hpp"

namespace imubench::app {

class EstimateCsv {
 public:
  /// Creates (truncates) path and writes the header: the fixed columns, then diagnostic_names.
  EstimateCsv(const std::filesystem::path& path, const std::vector<std::string>& diagnostic_names);
  /// One sample's row; diagnostics in the order of the header's names.
  void row(double t_s, const Eigen::Quaterniond& q_WB, std::span<const double> diagnostics);
  /// Flushes and closes; throws std::runtime_error if anything failed.
  void close() { csv_.close(); }

 private:
  CsvWriter csv_;
};

}  // namespace imubench::app

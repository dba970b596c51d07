#pragma once
// The one interface every attitude estimator implements (paper, Mahony, Madgwick, ...).
// Samples and dt in, orientation and diagnostics out. No I/O, no clock, no allocation per step,
// no exceptions on the hot path: numerical trouble is reported through diagnostic flags.

#include <Eigen/Geometry>
#include <span>
#include <string_view>

#include "imubench/core/streams.hpp"

namespace imubench {

class Estimator {
 public:
  virtual ~Estimator() = default;

  /// Back to the initial state given by the parameters.
  virtual void reset() = 0;

  /// Consume one sample. dt_s is the time since the previous sample (s, > 0); for the first
  /// sample the caller passes the nominal sample period.
  virtual void step(const ImuSample& sample, double dt_s) = 0;

  /// Current orientation estimate, body to world (ENU).
  virtual Eigen::Quaterniond q_WB() const = 0;

  /// Names of the diagnostic channels (CSV column names with units, e.g. "gyro_bias_x_radps",
  /// "xi_a", "mag_calibrated"). Fixed for the estimator's lifetime.
  virtual std::span<const std::string_view> diagnosticNames() const = 0;

  /// Current diagnostic values, one per name, into out (size >= diagnosticNames().size()).
  virtual void diagnostics(std::span<double> out) const = 0;
};

}  // namespace imubench

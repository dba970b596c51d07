#pragma once
// Heading deviation at stops: the paper's tables 2 and 3 (evaluation.md).
//
// A stop is a contiguous run of Phase::kPause samples lasting at least min_stop_duration_s
// (from its first to its last sample time). Its mean is the circular mean of the signed heading
// error over the stop with stop_trim_s dropped at both ends (settling after the put-back).
// The reference is either the first stop that starts after the calibration shake, the first
// contiguous run of Phase::kHandheld samples (later hand-held runs, e.g. the shakes of random
// handling, are handling to be scored, not calibration; with no hand-held sample, the first stop),
// or the samples of a named time range. The deviation of a stop is its mean minus the reference mean, wrapped to (-180, 180],
// so stops on either side of +-180 deg do not jump by 360.
// The drift rate is the least-squares slope of the deviation against stop mid time, over every
// stop including the reference (deviation 0), in deg/min.

#include <span>
#include <string>
#include <vector>

#include "imubench/core/params.hpp"
#include "imubench/core/streams.hpp"

namespace imubench::eval {

/// Evaluation settings of a scenario (YAML group "evaluation").
struct EvalParams {
  enum class ReferenceMode { kFirstStopAfterCalibration, kTimeRange };

  double warmup_s = 0.0;  ///< samples earlier than this after the first one are not scored in the RMSE (s)
  ReferenceMode reference = ReferenceMode::kFirstStopAfterCalibration;  ///< how the reference segment is chosen
  double reference_start_s = 0.0;  ///< start of the reference segment when reference is time_range (s)
  double reference_end_s = 0.0;    ///< end of the reference segment when reference is time_range (s)
  double stop_trim_s = 0.5;        ///< dropped at both ends of each stop before averaging (s)
  double min_stop_duration_s = 1.5;  ///< shorter pause runs are not stops; > 2 stop_trim_s (s)

  template <class V>
  void visit(V& v) {
    v.value({"warmup_s", "s", 1.0, Range::atLeast(0), "not scored in the RMSE before this time"}, warmup_s);
    v.choice(Choice<ReferenceMode>{"reference",
                                   {{"first_stop_after_calibration", ReferenceMode::kFirstStopAfterCalibration},
                                    {"time_range", ReferenceMode::kTimeRange}},
                                   "reference segment of the heading deviation"},
             reference);
    v.value({"reference_start_s", "s", 1.0, Range::atLeast(0), "reference segment start (time_range)"},
            reference_start_s);
    v.value({"reference_end_s", "s", 1.0, Range::atLeast(0), "reference segment end (time_range)"},
            reference_end_s);
    v.value({"stop_trim_s", "s", 1.0, Range::atLeast(0), "dropped at both ends of each stop"}, stop_trim_s);
    v.value({"min_stop_duration_s", "s", 1.0, Range::above(0), "shorter pauses are not stops"},
            min_stop_duration_s);
  }

  /// Cross-field rules: reference_end_s > reference_start_s for time_range;
  /// min_stop_duration_s > 2 stop_trim_s (a trimmed stop keeps some samples).
  void validate(const std::string& path, std::vector<std::string>& errors) const;
};

/// One stop (or the reference segment, for time_range).
struct Stop {
  double t_start_s = 0.0;  ///< first sample time of the stop, untrimmed (s)
  double t_end_s = 0.0;    ///< last sample time of the stop, untrimmed (s)
  double mean_heading_error_deg = 0.0;  ///< circular mean of the trimmed signed heading error, (-180, 180]
  double deviation_deg = 0.0;           ///< mean minus the reference mean, wrapped to (-180, 180]
  double midTimeS() const { return 0.5 * (t_start_s + t_end_s); }
};

struct StopDeviation {
  std::vector<Stop> stops;             ///< reference first, then every later stop in time order
  double start_deviation_deg = 0.0;    ///< 0 by definition (the reference)
  double final_deviation_deg = 0.0;    ///< deviation of the last stop
  double max_abs_deviation_deg = 0.0;  ///< largest |deviation| over the stops
  double drift_rate_deg_per_min = 0.0;  ///< least-squares slope of deviation vs stop mid time
  bool valid = false;                  ///< false: no reference or no later stop; the figures are NaN
  std::string note;                    ///< why it is invalid (empty when valid)
};

/// Inputs are per sample and of equal length: time (s, increasing), phase label, and the signed
/// heading error (rad, e.g. RunAttitudeScore::heading_signed_rad; NaN samples are left out of the means).
StopDeviation stopDeviation(std::span<const double> t_s, std::span<const Phase> phase,
                            std::span<const double> heading_error_signed_rad, const EvalParams& params);

/// Circular mean (rad, (-pi, pi]) of the finite angles; NaN if there is none.
double circularMeanRad(std::span<const double> angles_rad);

}  // namespace imubench::eval

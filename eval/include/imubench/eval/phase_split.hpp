#pragma once
// Attitude error split by phase: inside and outside the free-acceleration phases of a simulated
// run (evaluation.md, "Under free acceleration": there the accelerometer reads f = a - g, not -g,
// so the inclination suffers first), and per label of a recorded log's phase column. A simulated
// run's scores come from one pass that computes each sample's error once (the error's inverse
// trigonometric functions are most of the cost of scoring).

#include <Eigen/Geometry>
#include <span>
#include <string>
#include <vector>

#include "imubench/core/streams.hpp"
#include "imubench/eval/attitude_error.hpp"

namespace imubench::eval {

struct FreeAccelerationSplit {
  AttitudeMetrics inside;   ///< scored samples (t >= warmup_s) labelled Phase::kFreeAcceleration
  AttitudeMetrics outside;  ///< scored samples (t >= warmup_s) with any other label
};

/// What a simulated run scores from its attitude error, each sample's error computed once.
struct RunAttitudeScore {
  AttitudeMetrics all;                      ///< scoreAttitude() over the samples at t >= warmup_s
  FreeAccelerationSplit free_accel;         ///< the same samples split by phase
  std::vector<double> heading_signed_rad;   ///< every sample's AttitudeError::heading_signed_rad (NaN: not scorable)
};

/// scoreRunAttitude() a sample at a time, so that a run streamed in chunks scores without holding
/// its truth or estimates: the same sums in the same order, so the same bits.
class RunAttitudeScorer {
 public:
  /// t_first_s: the run's first truth sample, from which warmup_s counts; expected_samples sizes the
  /// heading column once.
  RunAttitudeScorer(double t_first_s, double warmup_s, std::size_t expected_samples = 0)
      : t_first_s_(t_first_s), warmup_s_(warmup_s) {
    heading_signed_rad_.reserve(expected_samples);
  }
  /// The estimate q_est_WB at t_s against the truth q_true_WB there (labelled phase); returns the
  /// sample's error (its heading_rad, unsigned, is what the disturbance scores read).
  AttitudeError add(double t_s, Phase phase, const Eigen::Quaterniond& q_true_WB, const Eigen::Quaterniond& q_est_WB);
  /// The scores; heading_signed_rad is moved out (call once, at the end).
  RunAttitudeScore result();

 private:
  double t_first_s_, warmup_s_;
  AttitudeAccumulator all_, inside_, outside_;
  std::vector<double> heading_signed_rad_;
};

/// q_est_WB[i] is the estimate at truth[i].t_s (the shorter stream rules). warmup_s counts from the
/// first truth sample, as in scoringMask(). free_accel.inside.samples_scored == 0 when the run has
/// no free-acceleration sample after the warm-up (its figures are then NaN).
RunAttitudeScore scoreRunAttitude(const TruthStream& truth, std::span<const Eigen::Quaterniond> q_est_WB,
                                  double warmup_s);

/// The attitude error over the samples of one label.
struct LabelledMetrics {
  std::string label;
  AttitudeMetrics attitude;
};

/// One entry per distinct label, in order of first appearance, scored over the samples with that
/// label and mask != 0 (an empty mask: every sample; truth NaN skipped as in scoreAttitude()).
/// The shortest of q_est, q_true and labels rules.
std::vector<LabelledMetrics> scoreByLabel(std::span<const Eigen::Quaterniond> q_est,
                                          std::span<const Eigen::Quaterniond> q_true,
                                          std::span<const std::string> labels, std::span<const std::uint8_t> mask = {});

}  // namespace imubench::eval

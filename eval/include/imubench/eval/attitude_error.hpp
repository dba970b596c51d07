#pragma once
// Attitude error against truth, BROAD's definitions (evaluation.md, "Attitude").
//
//   error quaternion, world frame:  q_e = q_est_WB (x) q_true_WB^-1 = (w, x, y, z)
//   total error        2 acos(|w|)
//   heading error      2 atan(|z / w|)          (rotation about world z)
//   inclination error  2 acos(sqrt(w^2 + z^2))  (the rest: tilt of the world z axis)
//   signed heading     ZYX yaw of q_e, wrapped to (-pi, pi]  (for drift plots and stops)
// q and -q are the same rotation; every figure above is invariant to the sign of either input.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace imubench::eval {

/// The error of one estimate against its truth. All angles in rad.
struct AttitudeError {
  double total_rad = 0.0;           ///< 2 acos(|w|), [0, pi]
  double heading_rad = 0.0;         ///< 2 atan(|z/w|), [0, pi]
  double inclination_rad = 0.0;     ///< 2 acos(sqrt(w^2 + z^2)), [0, pi]
  double heading_signed_rad = 0.0;  ///< yaw of q_e, (-pi, pi]: > 0 when the estimate is yawed counter-clockwise
};

/// [decision] How far from 1 the norm of an estimate may be: an estimator renormalises every step,
/// so in double precision its norm is 1 within about 1e-15; 1e-6 leaves room for a filter in single
/// precision (about 1e-7) and none for a broken one (a zero or unnormalised quaternion).
inline constexpr double kUnitNormTolerance = 1e-6;

/// An estimate that can be scored: finite and of unit norm (within kUnitNormTolerance). A NaN, zero
/// or non-unit quaternion is an invalid estimate: it scores as NaN, never as zero error.
bool isValidEstimate(const Eigen::Quaterniond& q_est_WB);

/// Error of q_est_WB against q_true_WB (both body to world; the truth is normalised here).
/// NaN in the truth, or an invalid estimate (isValidEstimate()), gives NaN in every field.
AttitudeError attitudeError(const Eigen::Quaterniond& q_est_WB, const Eigen::Quaterniond& q_true_WB);

/// RMS errors over the scored samples (deg) and their peaks.
struct AttitudeMetrics {
  double total_rmse_deg = 0.0;
  double heading_rmse_deg = 0.0;
  double inclination_rmse_deg = 0.0;
  double total_max_deg = 0.0;
  double heading_max_deg = 0.0;
  double inclination_max_deg = 0.0;
  std::size_t samples_scored = 0;   ///< samples in the mask whose truth is finite
  std::size_t samples_skipped_nan = 0;  ///< samples in the mask skipped because the truth has NaN
  std::size_t samples_invalid = 0;  ///< scored samples whose estimate is invalid (isValidEstimate())
};

/// One sample as the scores see it: its error (NaN in every field when it cannot be scored) and why.
struct ScoredSample {
  AttitudeError error;
  bool truth_nan = false;       ///< the truth has NaN: the sample is skipped, not scored
  bool estimate_valid = true;   ///< isValidEstimate(): an invalid one is scored, as NaN
};
ScoredSample scoredSample(const Eigen::Quaterniond& q_est_WB, const Eigen::Quaterniond& q_true_WB);

/// scoreAttitude()'s sums and peaks, a sample at a time, so that one pass over a run can fill
/// several scores from each error computed once (phase_split.hpp).
class AttitudeAccumulator {
 public:
  void add(const ScoredSample& sample);
  AttitudeMetrics result() const;

 private:
  AttitudeMetrics m_;
  double sum_total_ = 0.0, sum_heading_ = 0.0, sum_inclination_ = 0.0;  // rad^2
};

/// Scores sample i when mask[i] != 0 (an empty mask scores every sample) and the truth has no NaN.
/// An invalid estimate is not skipped: it is counted and makes every figure NaN, so a diverged or
/// broken filter cannot hide.
/// Preconditions: q_est.size() == q_true.size(); mask empty or of the same size (the shortest
/// length is used if not). With no scored sample every figure is NaN.
AttitudeMetrics scoreAttitude(std::span<const Eigen::Quaterniond> q_est,
                              std::span<const Eigen::Quaterniond> q_true,
                              std::span<const std::uint8_t> mask = {});

/// The signed heading part of an error quaternion in BROAD's split q_e = q_z(psi) (x) q_tilt
/// (q_tilt about a horizontal axis): psi = 2 atan2(z, w) with the sign of q_e chosen so w >= 0,
/// wrapped to (-pi, pi]. |psi| is AttitudeError::heading_rad; NaN for a NaN input.
double headingComponentRad(const Eigen::Quaterniond& q_e);

/// The attitude error with one constant heading offset removed (a six-axis filter's heading is
/// arbitrary): q_est is replaced by q_z(-offset) (x) q_est, so psi becomes psi - offset and the
/// inclination error is unchanged.
struct HeadingOffsetRemoved {
  AttitudeMetrics attitude;           ///< of the shifted estimate, over the same samples
  double heading_offset_deg = 0.0;    ///< the offset removed, (-180, 180] (NaN if nothing is scored or a scored estimate is invalid)
};

/// The offset is the least-squares one: the mean of psi over the scored samples (as in
/// scoreAttitude()), taken about their circular mean so that it does not depend on where the angles
/// wrap. A NaN estimate makes every figure NaN, as in scoreAttitude().
HeadingOffsetRemoved scoreAttitudeHeadingOffsetRemoved(std::span<const Eigen::Quaterniond> q_est,
                                                       std::span<const Eigen::Quaterniond> q_true,
                                                       std::span<const std::uint8_t> mask = {});

/// The invalid estimates of a run (isValidEstimate()), every sample counted.
struct InvalidEstimates {
  std::size_t samples = 0;  ///< how many
  std::size_t first = 0;    ///< index of the first one (meaningful when samples > 0)
};
InvalidEstimates countInvalidEstimates(std::span<const Eigen::Quaterniond> q_est);

/// Mask of the samples at or after warmup_s from the first sample time, AND-ed with movement when
/// movement is not empty (the BROAD `movement` column). Same length as t_s.
std::vector<std::uint8_t> scoringMask(std::span<const double> t_s, double warmup_s,
                                      std::span<const std::uint8_t> movement = {});

/// ZYX Euler angles (roll about x, pitch about y, yaw about z; rad) of q_WB, the same convention as
/// the heading: yaw in (-pi, pi], pitch in [-pi/2, pi/2], roll in (-pi, pi].
Eigen::Vector3d eulerZyxRad(const Eigen::Quaterniond& q_WB);

}  // namespace imubench::eval

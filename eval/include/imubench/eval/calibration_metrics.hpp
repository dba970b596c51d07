#pragma once
// Magnetometer calibration against truth (evaluation.md, "Magnetometer calibration").
//
// Model (paper eqs. 4-5): m = W h_B + V + noise. A calibration is the pair (W, V); an estimate
// (W^, V^) corrects a reading as h^ = W^^-1 (m - V^). For an ellipsoid fit (h^ = A (m - b)) the
// estimate is W^ = A^-1, V^ = b.
//
//   direction error   angle between W^^-1 (W h_B + V - V^) and h_B: the noise-free distorted field
//                     through the estimated correction, against the true field (rad per sample)
//   hard-iron error   |V^ - V| (uT)
//   soft-iron error   |W^ / cbrt(det W^) - W / cbrt(det W)|_F, scale-free (-)
//   shape error       the same on S = W W^T: |S^ / cbrt(det S^) - S / cbrt(det S)|_F, which is blind to
//                     the rotation U in W = (W W^T)^(1/2) U that an ellipsoid fit cannot see (-)
//   sphericity        std and max of | |h^| - mean |h^| | relative to mean |h^|, for a set of vectors
//   convergence (a)   the paper's fig. 8 count, see paperConvergence()
//   convergence (b)   samples and seconds until the direction error stays below a threshold
//   hard-iron step    when the true V changes during the run: time from the step until the direction
//                     error stays below 2 and 5 deg again, and the heading deviation meanwhile
// The truth may be one calibration for the whole run or one per sample (V changing, e.g. a magnet
// attached mid-run); the "final" figures compare the final estimate with the final truth.

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

namespace imubench::eval {

/// A magnetometer calibration m = W h + V.
struct MagCalibration {
  Eigen::Matrix3d W = Eigen::Matrix3d::Identity();  ///< soft iron (-)
  Eigen::Vector3d V_uT = Eigen::Vector3d::Zero();   ///< hard iron (uT)
};

/// Estimates held as rows of doubles and read in place, as a run keeps an estimator's diagnostics:
/// row k (row_size values from rows[k * row_size]) has V^ at columns[0..2] and W^ row-major at
/// columns[3..11]. Scoring them this way copies no calibration per sample (96 bytes each).
class CalibrationRows {
 public:
  CalibrationRows(std::span<const double> rows, std::size_t row_size, const std::array<std::size_t, 12>& columns);
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  MagCalibration operator[](std::size_t k) const;
  MagCalibration back() const { return (*this)[size_ - 1]; }

 private:
  std::span<const double> rows_;
  std::size_t row_size_, size_;
  std::array<std::size_t, 12> columns_;
};

/// Angle (rad, [0, pi]) between W^^-1 (W h_B + V - V^) and h_B. NaN if either vector is zero or
/// not finite, or W^ is singular.
double fieldDirectionErrorRad(const MagCalibration& estimate, const MagCalibration& truth, const Eigen::Vector3d& h_B);

/// fieldDirectionErrorRad() in degrees, as fieldDirectionErrorsDeg() gives it per sample.
double fieldDirectionErrorDeg(const MagCalibration& estimate, const MagCalibration& truth, const Eigen::Vector3d& h_B);

/// fieldDirectionErrorRad() per sample in degrees: estimates[k] against h_B[k] (the shorter length
/// rules). A single estimate (size 1) is applied to every sample (the ellipsoid fit's case).
std::vector<double> fieldDirectionErrorsDeg(std::span<const MagCalibration> estimates, const MagCalibration& truth,
                                            std::span<const Eigen::Vector3d> h_B);
/// The same against a truth per sample (truth[k] at sample k; a single one applies to every sample).
std::vector<double> fieldDirectionErrorsDeg(std::span<const MagCalibration> estimates,
                                            std::span<const MagCalibration> truth, std::span<const Eigen::Vector3d> h_B);
/// The same with the estimates read from rows.
std::vector<double> fieldDirectionErrorsDeg(const CalibrationRows& estimates, std::span<const MagCalibration> truth,
                                            std::span<const Eigen::Vector3d> h_B);

/// RMS of values[k] over mask[k] != 0 (an empty mask takes every value). A NaN value makes it NaN
/// (a diverged estimate cannot hide); NaN when nothing is scored.
double rmsOverMask(std::span<const double> values, std::span<const std::uint8_t> mask = {});

/// |V^ - V| (uT).
double hardIronErrorUt(const Eigen::Vector3d& V_hat_uT, const Eigen::Vector3d& V_uT);

/// |W^ / cbrt(det W^) - W / cbrt(det W)|_F (-). NaN when a determinant is 0.
double softIronErrorScaleFree(const Eigen::Matrix3d& W_hat, const Eigen::Matrix3d& W);

/// softIronErrorScaleFree() on W^ W^^T and W W^T: 0 for W^ = W U with U any rotation (-).
double softIronShapeError(const Eigen::Matrix3d& W_hat, const Eigen::Matrix3d& W);

struct Sphericity {
  double mean_norm_uT = std::numeric_limits<double>::quiet_NaN();  ///< mean |h^| (uT)
  double std_rel = std::numeric_limits<double>::quiet_NaN();       ///< population std of |h^| / mean |h^| (-)
  double max_rel = std::numeric_limits<double>::quiet_NaN();       ///< max | |h^| - mean | / mean |h^| (-)
  std::size_t count = 0;                                          ///< finite vectors used
};

/// Sphericity of the finite vectors (non-finite ones are skipped); NaN figures when none is left.
Sphericity sphericity(std::span<const Eigen::Vector3d> h_uT);

struct PaperConvergence {
  double mean_norm_uT = std::numeric_limits<double>::quiet_NaN();  ///< mean |h_wv| (uT)
  double std_norm_uT = std::numeric_limits<double>::quiet_NaN();   ///< population std of |h_wv| (uT)
  double level_uT = std::numeric_limits<double>::quiet_NaN();      ///< the level: mean + std of |h_wv| (uT)
  double samples = std::numeric_limits<double>::quiet_NaN();       ///< the count; NaN if |h^| never holds the level
  std::size_t start = 0;                                           ///< sample index where the count starts
};

/// The paper's convergence count (fig. 8). h_wv = W_end^-1 (m - V_end) with the final estimate;
/// "the level just above the mean of |h_wv|" [decision] is mean + 1 std of |h_wv| over all finite
/// readings. [decision] The count starts at sample `start` (the first sample of the calibration
/// window: the paper's fig. 8 data begin with its shake; before it, at rest, |h^| is steady whatever
/// the calibration and noise crosses the level) and is the 1-based number, counted from `start`, of
/// the first sample k at which the online |h^| reaches the level from the side where it started
/// (at or below it if the first value was above, at or above it if it was below) and then holds it:
/// the mean of the values among the hold_samples samples from k on (fewer at the end of the series)
/// is not on the starting side either. A mean, not every value: the level is only one std above the
/// mean, so a converged but noisy |h^| is above it about one sample in six. hold_samples = 1 is the
/// plain "first reaches" count. Values of field_norm_uT that are not finite or <= 0 (the estimator
/// had no field) are not values: they neither start, reach nor enter a mean, but are counted.
PaperConvergence paperConvergence(std::span<const Eigen::Vector3d> m_uT, const MagCalibration& final_estimate,
                                  std::span<const double> field_norm_uT, std::size_t start = 0,
                                  std::size_t hold_samples = 1);

/// Time until a series stays below a threshold.
struct Convergence {
  double samples = std::numeric_limits<double>::quiet_NaN();  ///< index k of the first sample from which every value is < threshold; NaN if never
  double time_s = std::numeric_limits<double>::quiet_NaN();   ///< t[k] - t[0] (s); NaN if never
};

/// First k such that values[j] < threshold for every j >= k (NaN is not below). values and t_s are
/// sample-aligned (the shorter rules); never when the series is empty or its last value is not below.
Convergence convergenceBelow(std::span<const double> t_s, std::span<const double> values, double threshold);

/// Recovery after a step of the true hard iron (the first sample whose V differs from the one before).
struct HardIronStep {
  std::size_t index = 0;                                          ///< first sample with the new V
  double time_s = std::numeric_limits<double>::quiet_NaN();       ///< its time (s)
  double step_uT = std::numeric_limits<double>::quiet_NaN();      ///< |V after - V before| (uT)
  Convergence below_2deg, below_5deg;  ///< of the direction error from the step on; time_s counts from the step
  /// Largest |signed heading error - its mean over the second before the step| from the step until the
  /// direction error stays below 2 deg (the end of the run if it never does) (deg); NaN without heading.
  double heading_deviation_max_deg = std::numeric_limits<double>::quiet_NaN();
};

/// The first step of the true V over the run; nullopt-like (time_s NaN) when V never changes.
/// direction_error_deg and heading_error_signed_rad (rad, may be empty) are sample-aligned with t_s.
HardIronStep hardIronStepRecovery(std::span<const double> t_s, std::span<const MagCalibration> truth,
                                  std::span<const double> direction_error_deg,
                                  std::span<const double> heading_error_signed_rad = {});

/// Every calibration figure of one estimate series against the truth.
struct CalibrationScore {
  std::vector<double> direction_error_deg;  ///< fieldDirectionErrorsDeg() per sample (deg)
  double direction_error_rmse_deg = std::numeric_limits<double>::quiet_NaN();  ///< RMS over the mask (deg)
  double hard_iron_error_uT = std::numeric_limits<double>::quiet_NaN();        ///< of the final estimate (uT)
  double soft_iron_error_scale_free = std::numeric_limits<double>::quiet_NaN();  ///< of the final estimate (-)
  double soft_iron_shape_error = std::numeric_limits<double>::quiet_NaN();       ///< of the final estimate (-)
  Sphericity raw;         ///< of the readings m over the mask
  Sphericity calibrated;  ///< of W_end^-1 (m - V_end) over the mask, the final estimate on every reading
  PaperConvergence paper_convergence;  ///< NaN count when no field_norm series is given
  Convergence below_1deg, below_2deg, below_5deg;  ///< of direction_error_deg
  HardIronStep hard_iron_step;  ///< time_s NaN when the true V is constant
};

/// How scoreCalibration() scores: which samples, where the paper's count starts, the heading error.
struct CalibrationScoring {
  std::span<const std::uint8_t> mask;     ///< samples of the RMS and the sphericity (empty: all)
  std::size_t calibration_start = 0;      ///< first sample of the calibration window: the paper's count starts here
  std::size_t paper_hold_samples = 1;     ///< the paper's count: samples the level must hold
  std::span<const double> heading_error_signed_rad;  ///< per sample (rad), for the hard-iron step (may be empty)
};

/// Scores estimates (one per sample, or a single one for every sample; the last is "final")
/// against truth (one per sample, or a single one; the last is "final"): the direction error at
/// every sample, its RMS over the mask, the final estimate's hard-, soft-iron and shape errors
/// against the final truth, the sphericity of m_uT raw and corrected by the final estimate, the
/// paper's convergence count on field_norm_uT (may be empty), the truth-based convergence and the
/// recovery after a step of the true V. t_s, h_B and m_uT are sample-aligned.
CalibrationScore scoreCalibration(std::span<const double> t_s, std::span<const MagCalibration> estimates,
                                  std::span<const MagCalibration> truth, std::span<const Eigen::Vector3d> h_B,
                                  std::span<const Eigen::Vector3d> m_uT, std::span<const double> field_norm_uT,
                                  const CalibrationScoring& scoring);
/// The same with the estimates read from rows.
CalibrationScore scoreCalibration(std::span<const double> t_s, const CalibrationRows& estimates,
                                  std::span<const MagCalibration> truth, std::span<const Eigen::Vector3d> h_B,
                                  std::span<const Eigen::Vector3d> m_uT, std::span<const double> field_norm_uT,
                                  const CalibrationScoring& scoring);
/// The same from the direction error per sample, taken as the estimator stepped
/// (fieldDirectionErrorDeg() of each estimate against the truth there), and the final estimate.
CalibrationScore scoreCalibration(std::span<const double> t_s, std::vector<double> direction_error_deg,
                                  const MagCalibration& final_estimate, std::span<const MagCalibration> truth,
                                  std::span<const Eigen::Vector3d> m_uT, std::span<const double> field_norm_uT,
                                  const CalibrationScoring& scoring);

/// The same with one truth for the whole run, the count from the first sample and no hold.
CalibrationScore scoreCalibration(std::span<const double> t_s, std::span<const MagCalibration> estimates,
                                  const MagCalibration& truth, std::span<const Eigen::Vector3d> h_B,
                                  std::span<const Eigen::Vector3d> m_uT, std::span<const double> field_norm_uT,
                                  std::span<const std::uint8_t> mask = {});

}  // namespace imubench::eval

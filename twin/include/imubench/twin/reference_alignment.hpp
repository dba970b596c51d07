#pragma once
// How the optical reference lines up with the IMU: the clock offset, the fixed rotation from the
// marker body's axes to the sensor's, the lever arm from the marker body's origin to the sensor,
// and the accelerometer bias, identified from the recording itself (the gyro and the
// accelerometer against the reference's smoothed motion, pose_spline.hpp).
//
// Steps, each over the comparable rows (movement rows with a reference, away from its gaps):
//   time offset  delta minimising sum |g_k - b_g - R_SM omega_M(t_k + delta)|^2 (golden section in
//                [-max, max]), b_g the gyro's rest bias
//   rotation     R_SM minimising sum |g_k - b_g - R_SM omega_M|^2 (orthogonal Procrustes, SVD);
//                the offset (with R_SM in its cost) and the rotation found alternately, twice
//   lever arm    f_k - R_SM f_M(t_k + delta) = (alpha_S x) r + (omega_S x)(omega_S x) r + b_a:
//                linear least squares in r (sensor axes) and b_a (the rigid body's specific force
//                at r, omega_S = R_SM omega_M, alpha_S = R_SM alpha_M)
// Uncertainty. Each figure is identified again on each of `blocks` consecutive blocks of the
// comparable rows; its uncertainty is the spread of the block values / sqrt(blocks). This keeps
// the correlation of the residuals (smoothing, the reference's own error) in the figure.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <span>
#include <vector>

#include "imubench/core/streams.hpp"
#include "imubench/sim/motion/recorded.hpp"
#include "imubench/sim/pose_spline.hpp"
#include "imubench/twin/figure.hpp"

namespace imubench::twin {

struct AlignmentParams {
  double max_time_offset_s = 0.05;        ///< search range of the clock offset (s)
  double gap_margin_s = 0.1;              ///< rows this close to a missing reference row are not compared (s)
  int blocks = 8;                         ///< blocks for the uncertainty
  /// the smoothing of the reference: a recorded motion's (sim/motion/recorded.hpp)
  double attitude_knot_spacing_s = sim::RecordedPhase{}.attitude_knot_spacing_s;
  double position_knot_spacing_s = sim::RecordedPhase{}.position_knot_spacing_s;
};

struct ReferenceAlignment {
  Figure time_offset_s;             ///< reference clock minus IMU clock (s)
  Eigen::Vector3d rotation_MS = Eigen::Vector3d::Zero();  ///< marker-to-sensor rotation vector (rad)
  Figure rotation_angle_rad;        ///< its angle
  Eigen::Vector3d lever_arm_S_m = Eigen::Vector3d::Zero();  ///< sensor from the marker origin, sensor axes (m)
  AxisFigures lever_arm_m;          ///< per axis, with uncertainty
  AxisFigures accel_bias_mps2;      ///< b_a of the lever-arm fit
  Eigen::Vector3d gyro_bias_radps = Eigen::Vector3d::Zero();  ///< the rest bias used
  std::size_t rows = 0;             ///< comparable rows
};

/// The sensor's attitude and position the aligned reference gives at each row: the smoothed
/// reference at the row's time plus the offset, rotated into sensor axes, the lever arm applied.
/// NaN where the row itself has no reference (a bridged gap is not the real motion).
struct AlignedReference {
  std::vector<Eigen::Quaterniond> q_WS;
  std::vector<Eigen::Vector3d> p_S_W;
};
/// delay_s: the pose at t_k - delay_s instead (what a sensor that reads that late sees: the
/// magnetometer's latency, mag_latency.hpp).
AlignedReference alignedReference(const sim::RecordedPoses& poses, const ReferenceAlignment& alignment,
                                  const AlignmentParams& params = {}, double delay_s = 0.0);

/// The other way: what the reference system records of a sensor's true motion (a twin's truth),
/// the marker body's pose q_WM = q_WS q_MS^-1, p_M = p_S - R_WS lever arm, on the reference's
/// clock: row k reports the truth at t_k - time_offset (slerp and linear interpolation between
/// the truth's samples, held beyond its ends). A twin scored against it has the reference's
/// latency and mounting in its error, as the real log has.
struct RecordedReference {
  std::vector<Eigen::Quaterniond> q_WM;
  std::vector<Eigen::Vector3d> p_W;
};
RecordedReference referenceAsRecorded(std::span<const TruthSample> truth, const sim::RecordedAlignment& alignment);

/// Movement rows with a reference orientation and position, at least margin_s away from a row
/// without one (bridged data is not the real motion). movement empty: every row.
std::vector<std::uint8_t> comparableRows(const sim::RecordedPoses& poses, std::span<const std::uint8_t> movement,
                                         double margin_s);

/// The alignment of the reference to the IMU (model above). gyro_bias_radps: the gyro's bias.
/// Throws std::invalid_argument with fewer than 100 comparable rows per block.
ReferenceAlignment alignReference(std::span<const ImuSample> imu, const sim::RecordedPoses& poses,
                                  std::span<const std::uint8_t> movement, const Eigen::Vector3d& gyro_bias_radps,
                                  const AlignmentParams& params = {});

}  // namespace imubench::twin

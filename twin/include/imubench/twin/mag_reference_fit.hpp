#pragma once
// The magnetometer's hard and soft iron against the reference orientation: a batch fit that uses
// the truth, so an upper bound on what any calibration can reach from the same readings.
//
// Model. m_k = W R_k^T e + V + n_k at the fresh readings with a reference (R_k = R(q_WS,k)),
// unknowns W (3x3), V (uT) and the Earth field e in W (uT). Up to scale (W s, e / s give the same
// readings) it is fixed by det W = 1 (the project's gauge, docs/metrics.md), so |e| is the field
// magnitude the readings imply.
// Fit. With W = I the model is linear in (e, V): solved first. Then alternately, least squares in
// (W, V) for the current e, and in e for the current (W, V), until the residual stops falling.
// Disturbed readings (a magnet nearby) do not follow the model: after the fit, readings whose
// residual exceeds trim_factor times the median residual are left out and the fit repeated
// (trim_rounds times); what is left out is counted.
// Uncertainty. Jackknife over `blocks` consecutive blocks of the readings (each left out once).

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

#include "imubench/core/streams.hpp"
#include "imubench/twin/figure.hpp"

namespace imubench::twin {

struct MagFitParams {
  double trim_factor = 3.0;  ///< residual / median residual beyond which a reading is left out
  int trim_rounds = 3;
  int iterations = 50;       ///< alternations at most
  int blocks = 8;            ///< jackknife blocks; below 2, no uncertainty (NaN)
};

struct MagReferenceFit {
  Eigen::Matrix3d soft_iron = Eigen::Matrix3d::Identity();  ///< W, det 1
  Eigen::Vector3d hard_iron_uT = Eigen::Vector3d::Zero();   ///< V
  Eigen::Vector3d field_W_uT = Eigen::Vector3d::Zero();     ///< e
  Eigen::Matrix3d soft_iron_sigma = Eigen::Matrix3d::Zero();
  AxisFigures hard_iron;                ///< V with its uncertainty
  Figure field_norm_uT, inclination_rad, declination_rad;
  AxisFigures residual_rms_uT;          ///< per axis over the kept readings
  std::size_t readings = 0;             ///< fresh readings with a reference
  std::size_t kept = 0;                 ///< after the trimming
};

/// The inclination (below the horizon) and declination (east of north) of a field e in W (ENU),
/// as sim::Environment holds them.
double inclinationOf(const Eigen::Vector3d& e_W);
double declinationOf(const Eigen::Vector3d& e_W);

/// The fit over rows where use[k] != 0, the magnetometer is fresh and finite and q_WS[k] finite.
/// Throws std::invalid_argument with fewer than 50 readings.
MagReferenceFit fitMagAgainstReference(std::span<const ImuSample> imu, std::span<const Eigen::Quaterniond> q_WS,
                                       std::span<const std::uint8_t> use, const MagFitParams& params = {});

/// The field the reference says the sensor should see, W R^T e + V, and its residual in W
/// (R (W^-1 (m - V)) - e) per row (NaN where there is no fresh reading or reference).
std::vector<Eigen::Vector3d> residualField_W(std::span<const ImuSample> imu, std::span<const Eigen::Quaterniond> q_WS,
                                             const MagReferenceFit& fit);

/// The residual in sensor axes, m - W R^T e - V, per row (NaN as above): a hard iron the fit
/// lacks is constant in it.
std::vector<Eigen::Vector3d> residualField_S(std::span<const ImuSample> imu, std::span<const Eigen::Quaterniond> q_WS,
                                             const MagReferenceFit& fit);

}  // namespace imubench::twin

#pragma once
// A magnetic dipole fixed in the world, fitted to the field the iron fit leaves unexplained
// (mag_reference_fit.hpp): the magnet of a disturbed trial, with its position and moment.
//
// Model. r_k = d(p_k) + c: the residual field in W at the sensor positions p_k is a dipole
//   d(p) = 0.1 (3 u (mu . u) - mu) / |p - x|^3,  u = (p - x) / |p - x|   (uT, m, A m^2)
// (the form of sim/mag_disturbance.hpp) plus a constant c (what the Earth-field fit absorbed of
// the magnet's mean field). For a given position x the model is linear in (mu, c): solved by
// least squares, so only x is searched (Nelder-Mead from starts around the sensor position of the
// largest residual) on at most 2,000 rows evenly spread in time, the moment and offset then solved
// on all. Uncertainty: jackknife over `blocks` consecutive blocks of the searched rows.

#include <Eigen/Core>
#include <span>
#include <vector>

#include "imubench/twin/figure.hpp"

namespace imubench::twin {

struct DipoleFit {
  Eigen::Vector3d position_W_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d moment_W_Am2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d offset_W_uT = Eigen::Vector3d::Zero();
  AxisFigures position_m, moment_Am2;  ///< with their uncertainty
  Figure residual_rms_before_uT;       ///< |r| RMS
  Figure residual_rms_after_uT;        ///< |r - d - c| RMS
  Figure closest_distance_m;           ///< of the sensor to the dipole over the rows
  std::size_t rows = 0;
};

/// Fits the rows where residual_W and p_W are finite. Throws std::invalid_argument with fewer
/// than 50 of them.
DipoleFit fitDipole(std::span<const Eigen::Vector3d> residual_W, std::span<const Eigen::Vector3d> p_W, int blocks = 8);

/// Whether the dipole is the magnet of the trial: it removes at least half of the residual
/// field's power (after^2 <= before^2 / 2). A dipole that explains less is fitting the reference's
/// and the sensor's own errors (on the undisturbed BROAD trials it removes 2-17 %).
bool explainsTheResidual(const DipoleFit& fit);

/// The dipole's field at p (uT).
Eigen::Vector3d dipoleField(const Eigen::Vector3d& position_W, const Eigen::Vector3d& moment_W, const Eigen::Vector3d& p_W);

}  // namespace imubench::twin

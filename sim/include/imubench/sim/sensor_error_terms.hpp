#pragma once
// The individual error terms of the MEMS sensor model (sensor_model.hpp composes them).
//
// Per axis i, with dt the sample interval:
//   bias random walk   b_k = b_k-1 + q_i sqrt(dt) r_k                      r_k ~ N(0, 1)
//   Gauss-Markov bias  b_0 = sigma_i n_0,
//                      b_k = phi_i b_k-1 + sigma_i sqrt(1 - phi_i^2) n_k,   phi_i = e^(-dt / tau_i)
//                      the exact discretisation of db/dt = -b / tau + w: stationary from k = 0 with
//                      std sigma_i and lag-j autocorrelation phi_i^j. For t << tau its increments
//                      have variance 2 sigma^2 t / tau, a random walk of q = sigma sqrt(2 / tau);
//                      tau = infinity is the limit, a bias constant over the run (b_0).
//   scale, misalignment, cross-axis   y = (I + M) x, M = 0 off (scale on the diagonal)
//   quantisation       y = lsb_i round(x_i / lsb_i), lsb_i = 0 off
//   saturation         y = clamp(x_i, -range_i, range_i), range_i = 0 or infinity off
//   mag misalignment   h_mag = R_mis h_B, R_mis = exp([phi]x) from a rotation vector
// A term that is off returns its input untouched (same bits), so adding a term to the model
// never changes a run that leaves it off.

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "imubench/sim/rng.hpp"

namespace imubench::sim {

/// Three standard-normal draws, in the order x, y, z.
Eigen::Vector3d gaussian3(Rng& rng);

/// True if every element is exactly zero (a term that is off).
bool isAllZero(const Eigen::Vector3d& v);
bool isAllZero(const Eigen::Matrix3d& m);

/// Bias random walk, one sample at a time: b_0 given, b_k = b_k-1 + random_walk .* sqrt(dt) .*
/// N(0, I); random_walk per axis (unit of b / sqrt(s)); 3 draws per step after the first.
class RandomWalk {
 public:
  RandomWalk(const Eigen::Vector3d& b_0, const Eigen::Vector3d& random_walk, double dt_s);
  /// b_k of the next sample (b_0 first, without a draw).
  const Eigen::Vector3d& next(Rng& rng);

 private:
  Eigen::Vector3d b_, step_sigma_;
  bool started_ = false;
};

/// Stationary first-order Gauss-Markov process, one sample at a time: per axis stationary std
/// sigma and correlation time tau_s (> 0, infinity allowed); 3 draws for b_0, then 3 per step.
class GaussMarkov {
 public:
  GaussMarkov(const Eigen::Vector3d& sigma, const Eigen::Vector3d& tau_s, double dt_s);
  /// b_k of the next sample.
  const Eigen::Vector3d& next(Rng& rng);

 private:
  Eigen::Vector3d sigma_, phi_, drive_, b_;
  bool started_ = false;
};

/// (I + M) x: scale-factor errors on the diagonal of M, misalignment and cross-axis
/// sensitivity off it. M = 0 returns x.
Eigen::Vector3d applyScaleMisalignment(const Eigen::Matrix3d& M, const Eigen::Vector3d& x);

/// Nearest multiple of lsb per axis (ties away from zero); an axis with lsb 0 is untouched.
Eigen::Vector3d quantise(const Eigen::Vector3d& x, const Eigen::Vector3d& lsb);

/// Clamps each axis to [-range, range] in place (range 0 or infinity: unlimited).
/// Returns true if any axis was clamped.
bool saturate(Eigen::Vector3d& x, const Eigen::Vector3d& range);

/// A converter's reading: quantised, then clamped, so a saturated axis reads exactly +-range
/// and every other one a multiple of lsb. Returns true if clamped.
bool digitise(Eigen::Vector3d& x, const Eigen::Vector3d& lsb, const Eigen::Vector3d& range);

/// R_mis of a rotation vector (rad): the rotation from the gyro's axes to the magnetometer's.
Eigen::Matrix3d misalignmentRotation(const Eigen::Vector3d& rotation_vector_rad);

}  // namespace imubench::sim

#pragma once
// Algebraic ("ten-parameter") ellipsoid fit: the closed-form seed of the Ceres refinement.
//
// Model: the points satisfy the general quadric
//   x^T M x + 2 n^T x + d = 0,   M symmetric (6), n (3), d (1): ten coefficients p, defined up to scale.
// Each point gives one row D_i = [x^2, y^2, z^2, 2xy, 2xz, 2yz, 2x, 2y, 2z, 1], and p minimises
// |D p| subject to |p| = 1: the eigenvector of the smallest eigenvalue of the scatter D^T D (10x10).
// The points are centred on their mean and scaled by their RMS radius first, so that the ten columns
// are of similar size (otherwise D^T D is hopelessly conditioned for fields of ~50 uT).
// Completing the square gives the centre and the shape:
//   b = -M^-1 n,   (x - b)^T Q (x - b) = 1,   Q = M / (b^T M b - d),
// an ellipsoid exactly when M is definite and b^T M b - d has the same sign (Q positive definite).
// This minimises an algebraic distance, not a geometric one: unbiased only without noise, and it
// weights points unevenly, hence the refinement in ellipsoid_fit.cpp.

#include <Eigen/Core>
#include <span>
#include <string>

namespace imubench {

struct AlgebraicEllipsoid {
  bool ok = false;
  std::string refusal;                                   ///< why it is not an ellipsoid (empty when ok)
  Eigen::Vector3d centre_uT = Eigen::Vector3d::Zero();   ///< b (uT)
  Eigen::Matrix3d shape = Eigen::Matrix3d::Identity();   ///< Q, symmetric positive definite (1/uT^2)
};

/// Ten-parameter least-squares quadric through m_B_uT (at least 10 finite points; the caller checks
/// degeneracy). Refuses, with the eigenvalue signs in the message, when the quadric is not an ellipsoid.
AlgebraicEllipsoid fitQuadric(std::span<const Eigen::Vector3d> m_B_uT);

}  // namespace imubench

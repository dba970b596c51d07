#pragma once
// Batch magnetometer calibration by ellipsoid fitting: the baseline the paper argues against.
//
// Model (paper eqs. 4-5 without noise): m = W h + V with |h| constant over the window, so the
// points m lie on the ellipsoid (m - V)^T (W W^T)^-1 (m - V) = |h|^2.
// Fit: h^ = A (m - b) with A symmetric positive definite, b the centre and R the radius:
//   (1) algebraic ten-parameter quadric fit (algebraic_fit.hpp) -> b0, A0 = Q^(1/2), the seed;
//   (2) Ceres nonlinear least squares on r_i = |A (m_i - b)| - R (uT), A = L L^T with L lower
//       triangular and exp() on its diagonal, so A stays positive definite by construction.
// Outputs: V^ = b, W^-1 estimate = A, the residual RMS, the coverage and the solver's report.
//
// Scale gauge [decision]: (A, R) -> (s A, s R) leaves every residual scaled by s and the fit
// unchanged, so one scalar is unobservable. It is fixed by det A = 1 (the last log-diagonal entry of
// L is minus the sum of the other two), the same gauge as MagEkf's default det(W) = 1; R is then
// |h| cbrt(det W), the field magnitude when det W = 1.
//
// Rotation ambiguity: any A with A W = s U, U a rotation, fits equally well, and A symmetric picks
// A^-1 = s^-1 (W W^T)^(1/2), the symmetric polar factor of W. The fit therefore recovers V and the
// shape W W^T (up to scale) but not the rotation part U of W = (W W^T)^(1/2) U: the calibrated field
// A (m - b) is off by U in direction. That is exact when W is symmetric positive definite and wrong
// by the angle of U otherwise, the paper's argument against ellipsoid fitting for soft iron.
//
// Refusals, in this order: fewer than min_points points or a non-finite one; planar data (the
// smallest eigenvalue of the point scatter about the mean below min_scatter_ratio times the largest:
// a rotation about one axis, e.g. on a desk, traces a circle); a quadric that is not an ellipsoid
// (indefinite M: a hyperboloid); coverage of the seed below min_coverage; a Ceres solution that is
// not usable; coverage of the refined fit below min_coverage (measured: on caps of coverage < 0.1 the
// refinement often runs off to ellipsoids hundreds of uT wide, which fit a cap nearly as well).
// A refused fit keeps whatever it computed (solver report, A, b) for diagnosis; only ok is false.

#include <Eigen/Core>
#include <span>
#include <string>

#include "imubench/core/params.hpp"

namespace imubench {

struct EllipsoidFitParams {
  int min_points = 50;                 ///< fewer points are refused (-)
  double min_scatter_ratio = 0.02;     ///< smallest / largest eigenvalue of the point scatter, else planar (-)
  double min_coverage = 0.1;           ///< least directionCoverage() of the seed; 0.1 ~ a cap of 70 deg half-angle (-)
  int max_iterations = 100;            ///< Ceres Levenberg-Marquardt iterations (-)
  double residual_tolerance = 1e-10;   ///< Ceres function_tolerance: stop when the cost decreases by less, relatively (-)

  template <class V>
  void visit(V& v) {
    v.value({"min_points", "-", 1.0, Range::atLeast(10.0), "fewer magnetometer samples are refused"}, min_points);
    v.value({"min_scatter_ratio", "-", 1.0, Range::closed(0.0, 1.0),
             "smallest/largest eigenvalue of the point scatter below this is refused as planar"},
            min_scatter_ratio);
    v.value({"min_coverage", "-", 1.0, Range::closed(0.0, 1.0),
             "directional coverage of the seed fit below this is refused"},
            min_coverage);
    v.value({"max_iterations", "-", 1.0, Range::atLeast(1.0), "Ceres iterations"}, max_iterations);
    v.value({"residual_tolerance", "-", 1.0, Range::above(0.0),
             "Ceres function_tolerance (relative decrease of the cost)"},
            residual_tolerance);
  }
};

struct EllipsoidFitResult {
  bool ok = false;
  std::string refusal;                                       ///< why the fit refused (empty when ok)
  Eigen::Vector3d hard_iron_uT = Eigen::Vector3d::Zero();    ///< V^ = b (uT)
  Eigen::Matrix3d correction = Eigen::Matrix3d::Identity();  ///< A ~ W^-1 up to a rotation: h^ = A (m - b); SPD, det 1
  double radius_uT = 0.0;                                    ///< R = |h^| on the fitted ellipsoid (uT)
  double residual_rms_uT = 0.0;                              ///< RMS of |A (m_i - b)| - R (uT)
  double coverage = 0.0;                                     ///< directionCoverage() of A (m_i - b), in [0, 1]
  std::string solver_report;                                 ///< ceres::Solver::Summary::BriefReport()
  bool solution_usable = false;                              ///< ceres::Solver::Summary::IsSolutionUsable()
  int iterations = 0;                                        ///< Ceres iterations (successful and not)

  /// The calibrated field A (m_B - b) (uT).
  Eigen::Vector3d correct(const Eigen::Vector3d& m_B_uT) const { return correction * (m_B_uT - hard_iron_uT); }
};

/// Fit an ellipsoid to the magnetometer samples m_B_uT (uT). Never throws for bad data: ok = false
/// and refusal says why. Deterministic (single-threaded solver).
EllipsoidFitResult fitEllipsoid(std::span<const Eigen::Vector3d> m_B_uT, const EllipsoidFitParams& params = {});

/// How evenly the vectors v_i (any length; zero vectors are skipped) cover the sphere of directions:
/// 3 lambda_min(C), C the covariance of the unit directions u_i = v_i / |v_i| (C = E[u u^T] - E[u] E[u]^T).
/// trace C = 1 - |E[u]|^2 <= 1, so the value lies in [0, 1]: 1 for directions spread evenly over the
/// whole sphere, 1/4 for a hemisphere, (1 - cos a)^2 / 4 for a cap of half-angle a <= 90 deg, 0 for a circle
/// (directions in one plane) or a single direction. It is the Schur complement of the 4x4 matrix
/// behind MagEkf::observability(), per sample, so it measures how well the directions determine V and W.
double directionCoverage(std::span<const Eigen::Vector3d> v);

}  // namespace imubench

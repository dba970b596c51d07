#include "imubench/core/format.hpp"
#include "imubench/magfit/ellipsoid_fit.hpp"

#include <ceres/ceres.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <vector>

#include "imubench/magfit/algebraic_fit.hpp"

namespace imubench {

namespace {

// Parameter blocks of the refinement (9 unknowns in all, the 10th, the scale, fixed by det A = 1):
//   shape[5]  = [log L00, log L11, L10, L20, L21], L lower triangular with L22 = exp(-log L00 - log L11),
//               so det L = 1 and A = L L^T is symmetric positive definite with det A = 1;
//   centre[3] = b (uT);  radius[1] = R (uT).
constexpr int kShapeSize = 5;

template <class T>
Eigen::Matrix<T, 3, 3> lowerFactor(const T* shape) {
  using std::exp;
  Eigen::Matrix<T, 3, 3> L = Eigen::Matrix<T, 3, 3>::Zero();
  L(0, 0) = exp(shape[0]);
  L(1, 1) = exp(shape[1]);
  L(2, 2) = exp(-shape[0] - shape[1]);
  L(1, 0) = shape[2];
  L(2, 0) = shape[3];
  L(2, 1) = shape[4];
  return L;
}

// Residual of one magnetometer sample m (uT) for the parameter blocks above:
//   r = |A (m - b)| - R  (uT),  A = L L^T.
// Why this residual: A (m - b) is the calibrated field, so r is the distance of that sample from the
// sphere of radius R in the calibrated space, the quantity of the paper's fig. 7, in uT and nearly the
// magnetometer noise along the field. The algebraic residual (x^T M x + 2 n^T x + d) instead grows with
// the square of the distance and weights points by where they lie on the ellipsoid. The norm is not
// differentiable at A (m - b) = 0, which needs a sample at the centre, i.e. a field of zero.
// The closed-form alternative, the ten-parameter fit of algebraic_fit.hpp, is the seed.
struct EllipsoidResidual {
  explicit EllipsoidResidual(const Eigen::Vector3d& m_uT) : m_uT_(m_uT) {}

  template <class T>
  bool operator()(const T* shape, const T* centre, const T* radius, T* residual) const {
    const Eigen::Matrix<T, 3, 3> L = lowerFactor(shape);
    const Eigen::Matrix<T, 3, 1> d = m_uT_.cast<T>() - Eigen::Map<const Eigen::Matrix<T, 3, 1>>(centre);
    const Eigen::Matrix<T, 3, 1> h = L * (L.transpose() * d);
    residual[0] = h.norm() - radius[0];
    return true;
  }

 private:
  const Eigen::Vector3d m_uT_;
};

std::vector<Eigen::Vector3d> calibrated(std::span<const Eigen::Vector3d> m_B_uT, const Eigen::Matrix3d& A,
                                        const Eigen::Vector3d& b) {
  std::vector<Eigen::Vector3d> h;
  h.reserve(m_B_uT.size());
  for (const Eigen::Vector3d& m : m_B_uT) h.push_back(A * (m - b));
  return h;
}

// Eigenvalues (ascending) of the scatter of the points about their mean (uT^2).
Eigen::Vector3d pointScatterEigenvalues(std::span<const Eigen::Vector3d> m_B_uT) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& m : m_B_uT) mean += m;
  mean /= static_cast<double>(m_B_uT.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& m : m_B_uT) scatter += (m - mean) * (m - mean).transpose();
  return Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(scatter, Eigen::EigenvaluesOnly).eigenvalues();
}

// A0 = Q^(1/2) / cbrt(det Q^(1/2)) and R0 = 1 / cbrt(det Q^(1/2)): the seed in the det A = 1 gauge.
void seedShape(const AlgebraicEllipsoid& seed, double shape[kShapeSize], double& radius_uT) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(seed.shape);
  const Eigen::Matrix3d sqrt_Q = eig.operatorSqrt();
  const double scale = std::cbrt(sqrt_Q.determinant());
  radius_uT = 1.0 / scale;
  const Eigen::Matrix3d L = Eigen::LLT<Eigen::Matrix3d>(sqrt_Q / scale).matrixL();
  // det L = 1 up to rounding; L22 is implied by the other two diagonal entries
  shape[0] = std::log(L(0, 0));
  shape[1] = std::log(L(1, 1));
  shape[2] = L(1, 0);
  shape[3] = L(2, 0);
  shape[4] = L(2, 1);
}

}  // namespace

double directionCoverage(std::span<const Eigen::Vector3d> v) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  int count = 0;
  for (const Eigen::Vector3d& x : v) {
    const double norm = x.norm();
    if (!(norm > 0.0)) continue;
    const Eigen::Vector3d u = x / norm;
    mean += u;
    second += u * u.transpose();
    ++count;
  }
  if (count == 0) return 0.0;
  mean /= count;
  const Eigen::Matrix3d covariance = second / count - mean * mean.transpose();
  const double lambda_min =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(covariance, Eigen::EigenvaluesOnly).eigenvalues()(0);
  return std::clamp(3.0 * lambda_min, 0.0, 1.0);
}

EllipsoidFitResult fitEllipsoid(std::span<const Eigen::Vector3d> m_B_uT, const EllipsoidFitParams& params) {
  EllipsoidFitResult out;
  const int n = static_cast<int>(m_B_uT.size());

  // data that cannot determine an ellipsoid
  if (n < params.min_points || n < 10) {
    out.refusal = "too few points: " + std::to_string(n) + " samples, at least " +
                  std::to_string(std::max(params.min_points, 10)) + " needed";
    return out;
  }
  for (int i = 0; i < n; ++i) {
    if (!m_B_uT[static_cast<std::size_t>(i)].allFinite()) {
      out.refusal = "sample " + std::to_string(i) + " is not finite";
      return out;
    }
  }
  const Eigen::Vector3d lambda = pointScatterEigenvalues(m_B_uT);
  const double scatter_ratio = lambda(0) / lambda(2);
  if (!(scatter_ratio >= params.min_scatter_ratio)) {
    out.refusal = "planar data, too little coverage: smallest/largest eigenvalue of the point scatter = " +
                  formatNumber("%.3g", scatter_ratio) + " < " + formatNumber("%.3g", params.min_scatter_ratio) +
                  " (a rotation about one axis only, e.g. on a desk, traces a circle)";
    return out;
  }

  // (1) algebraic seed
  const AlgebraicEllipsoid seed = fitQuadric(m_B_uT);
  if (!seed.ok) {
    out.refusal = seed.refusal;
    return out;
  }
  double shape[kShapeSize];
  double centre[3] = {seed.centre_uT.x(), seed.centre_uT.y(), seed.centre_uT.z()};
  double radius = 0.0;
  seedShape(seed, shape, radius);
  const double seed_coverage = directionCoverage(calibrated(m_B_uT, lowerFactor(shape) * lowerFactor(shape).transpose(),
                                                            seed.centre_uT));
  if (!(seed_coverage >= params.min_coverage)) {
    out.refusal = "too little coverage of the sphere of directions: " + formatNumber("%.3f", seed_coverage) +
                  " < " + formatNumber("%.3f", params.min_coverage) + " (the samples see only part of the sphere)";
    return out;
  }

  // (2) geometric refinement
  ceres::Problem problem;
  for (const Eigen::Vector3d& m : m_B_uT) {
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<EllipsoidResidual, 1, kShapeSize, 3, 1>(
                                 new EllipsoidResidual(m)),
                             nullptr, shape, centre, &radius);
  }
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = params.max_iterations;
  options.function_tolerance = params.residual_tolerance;
  options.num_threads = 1;
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);

  out.solver_report = summary.BriefReport();
  out.solution_usable = summary.IsSolutionUsable();
  out.iterations = static_cast<int>(summary.iterations.size()) - 1;  // entry 0 is the initial state
  const Eigen::Matrix3d L = lowerFactor(shape);
  out.correction = L * L.transpose();
  out.hard_iron_uT = Eigen::Vector3d(centre[0], centre[1], centre[2]);
  out.radius_uT = radius;
  if (!out.solution_usable || !out.correction.allFinite() || !out.hard_iron_uT.allFinite() || !(radius > 0.0)) {
    out.refusal = "solver not usable: " + out.solver_report;
    return out;
  }

  const std::vector<Eigen::Vector3d> h = calibrated(m_B_uT, out.correction, out.hard_iron_uT);
  double sum_sq = 0.0;
  for (const Eigen::Vector3d& x : h) sum_sq += (x.norm() - radius) * (x.norm() - radius);
  out.residual_rms_uT = std::sqrt(sum_sq / n);
  out.coverage = directionCoverage(h);
  // on a cap, larger and larger ellipsoids fit nearly as well: a refinement that ran off that way
  // shows as the samples covering less of the refined ellipsoid than of the seed
  if (!(out.coverage >= params.min_coverage)) {
    out.refusal = "too little coverage of the sphere of directions after refinement: " +
                  formatNumber("%.3f", out.coverage) + " < " + formatNumber("%.3f", params.min_coverage) +
                  " (the refined ellipsoid grew until the samples cover only a cap of it)";
    return out;
  }
  out.ok = true;
  return out;
}

}  // namespace imubench

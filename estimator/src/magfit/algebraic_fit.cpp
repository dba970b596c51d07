#include "imubench/magfit/algebraic_fit.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>
#include <utility>

namespace imubench {

AlgebraicEllipsoid fitQuadric(std::span<const Eigen::Vector3d> m_B_uT) {
  AlgebraicEllipsoid out;
  const double n = static_cast<double>(m_B_uT.size());

  // normalise: u = (m - c) / s, c the mean, s the RMS distance from it
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& m : m_B_uT) c += m;
  c /= n;
  double s2 = 0.0;
  for (const Eigen::Vector3d& m : m_B_uT) s2 += (m - c).squaredNorm();
  const double s = std::sqrt(s2 / n);

  // scatter of the design rows [x^2, y^2, z^2, 2xy, 2xz, 2yz, 2x, 2y, 2z, 1]
  using Vector10 = Eigen::Matrix<double, 10, 1>;
  Eigen::Matrix<double, 10, 10> scatter = Eigen::Matrix<double, 10, 10>::Zero();
  for (const Eigen::Vector3d& m : m_B_uT) {
    const Eigen::Vector3d u = (m - c) / s;
    Vector10 row;
    row << u.x() * u.x(), u.y() * u.y(), u.z() * u.z(), 2.0 * u.x() * u.y(), 2.0 * u.x() * u.z(),
        2.0 * u.y() * u.z(), 2.0 * u.x(), 2.0 * u.y(), 2.0 * u.z(), 1.0;
    scatter.selfadjointView<Eigen::Lower>().rankUpdate(row);
  }
  scatter.triangularView<Eigen::StrictlyUpper>() = scatter.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 10, 10>> eig(scatter);
  const Vector10 p = eig.eigenvectors().col(0);  // eigenvalues ascending

  Eigen::Matrix3d M;
  M << p(0), p(3), p(4), p(3), p(1), p(5), p(4), p(5), p(2);
  const Eigen::Vector3d nvec = p.segment<3>(6);
  const Eigen::Vector3d lambda = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(M).eigenvalues();
  int positive = static_cast<int>((lambda.array() > 0.0).count());
  int negative = static_cast<int>((lambda.array() < 0.0).count());
  if (positive != 3 && negative != 3) {
    if (negative > positive) std::swap(positive, negative);  // p has no sign: name the majority positive
    out.refusal = "not an ellipsoid: the fitted quadric is indefinite or degenerate (eigenvalues of M: " +
                  std::to_string(positive) + " positive, " + std::to_string(negative) +
                  " negative, up to the overall sign; e.g. a hyperboloid)";
    return out;
  }

  // complete the square: (u - b_u)^T M (u - b_u) = k
  const Eigen::Vector3d b_u = -M.inverse() * nvec;
  const double k = b_u.dot(M * b_u) - p(9);
  if (!(k * lambda(0) > 0.0)) {
    out.refusal = "not an ellipsoid: the fitted quadric is definite but has no real points";
    return out;
  }
  out.ok = true;
  out.centre_uT = c + s * b_u;
  out.shape = M / (k * s * s);
  return out;
}

}  // namespace imubench

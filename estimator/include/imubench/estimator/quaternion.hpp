#pragma once
// Small SO(3) helpers shared by every filter (no filter keeps its own copy).
// Quaternions are Hamilton, scalar first, q_WB maps body vectors into the world (streams.hpp).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

namespace imubench {

/// [v]x such that skew(a) * b = a.cross(b).
inline Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0.0, -v.z(), v.y(),
       v.z(), 0.0, -v.x(),
       -v.y(), v.x(), 0.0;
  return s;
}

/// exp([phi]x): rotation matrix of the rotation vector phi (rad), Rodrigues, exact near 0.
inline Eigen::Matrix3d rotationFromVector(const Eigen::Vector3d& phi) {
  const double angle = phi.norm();
  const Eigen::Matrix3d k = skew(phi);
  if (angle < 1e-8) return Eigen::Matrix3d::Identity() + k + 0.5 * k * k;
  const double a = std::sin(angle) / angle;
  const double b = (1.0 - std::cos(angle)) / (angle * angle);
  return Eigen::Matrix3d::Identity() + a * k + b * k * k;
}

/// Unit quaternion of the rotation vector phi (rad): (cos(|phi|/2), sin(|phi|/2) phi/|phi|).
inline Eigen::Quaterniond quaternionFromVector(const Eigen::Vector3d& phi) {
  const double angle = phi.norm();
  if (angle < 1e-8) {
    Eigen::Quaterniond q(1.0, 0.5 * phi.x(), 0.5 * phi.y(), 0.5 * phi.z());
    return q.normalized();
  }
  const Eigen::Vector3d axis = phi / angle;
  const double s = std::sin(0.5 * angle);
  return Eigen::Quaterniond(std::cos(0.5 * angle), s * axis.x(), s * axis.y(), s * axis.z());
}

/// Strapdown step with a body-frame rate: q_k = q_{k-1} (x) exp(omega_B dt / 2), normalised.
inline Eigen::Quaterniond integrateBodyRate(const Eigen::Quaterniond& q_WB,
                                            const Eigen::Vector3d& omega_B, double dt_s) {
  return (q_WB * quaternionFromVector(omega_B * dt_s)).normalized();
}

/// Wrap an angle to (-pi, pi].
inline double wrapPi(double angle_rad) {
  double a = std::remainder(angle_rad, 2.0 * M_PI);  // [-pi, pi]
  if (a <= -M_PI) a += 2.0 * M_PI;
  return a;
}

/// Heading = yaw about world z (rad, (-pi, pi]): the ZYX yaw of q_WB.
inline double headingRad(const Eigen::Quaterniond& q_WB) {
  const double w = q_WB.w(), x = q_WB.x(), y = q_WB.y(), z = q_WB.z();
  return wrapPi(std::atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z)));
}

}  // namespace imubench

#include "imubench/estimator/attitude_init.hpp"

#include <cmath>

namespace imubench {

Eigen::Quaterniond tiltFromAccelerometer(const Eigen::Vector3d& f_B) {
  if (!usableDirection(f_B)) return Eigen::Quaterniond::Identity();
  const double roll = std::atan2(f_B.y(), f_B.z());
  const double pitch = std::atan2(-f_B.x(), std::hypot(f_B.y(), f_B.z()));
  return Eigen::Quaterniond(Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()));
}

bool alignHeadingToField(const Eigen::Vector3d& h_B, double declination_rad,
                         Eigen::Quaterniond& q_WB) {
  if (!usableDirection(h_B)) return false;
  const Eigen::Vector3d h_W = q_WB * h_B;
  // a field within ~0.06 deg of vertical carries no heading
  if (std::hypot(h_W.x(), h_W.y()) < 1e-3 * h_W.norm()) return false;
  const double azimuth = std::atan2(h_W.x(), h_W.y());
  q_WB = (Eigen::AngleAxisd(azimuth - declination_rad, Eigen::Vector3d::UnitZ()) * q_WB)
             .normalized();
  return true;
}

Eigen::Quaterniond attitudeFromSample(const Eigen::Vector3d& f_B, const Eigen::Vector3d* h_B,
                                      double declination_rad) {
  Eigen::Quaterniond q_WB = tiltFromAccelerometer(f_B);
  if (h_B != nullptr) alignHeadingToField(*h_B, declination_rad, q_WB);
  return q_WB;
}

}  // namespace imubench

#include "imubench/sim/sensor_error_terms.hpp"

#include <algorithm>
#include <cmath>

#include "imubench/estimator/quaternion.hpp"

namespace imubench::sim {

Eigen::Vector3d gaussian3(Rng& rng) {
  // named draws fix the order x, y, z (the order of evaluation of arguments is unspecified)
  const double x = rng.gaussian();
  const double y = rng.gaussian();
  const double z = rng.gaussian();
  return {x, y, z};
}

bool isAllZero(const Eigen::Vector3d& v) { return (v.array() == 0.0).all(); }
bool isAllZero(const Eigen::Matrix3d& m) { return (m.array() == 0.0).all(); }

RandomWalk::RandomWalk(const Eigen::Vector3d& b_0, const Eigen::Vector3d& random_walk, double dt_s)
    : b_(b_0), step_sigma_(random_walk * std::sqrt(dt_s)) {}

const Eigen::Vector3d& RandomWalk::next(Rng& rng) {
  if (started_) b_ = b_ + step_sigma_.cwiseProduct(gaussian3(rng));
  started_ = true;
  return b_;
}

GaussMarkov::GaussMarkov(const Eigen::Vector3d& sigma, const Eigen::Vector3d& tau_s, double dt_s) : sigma_(sigma) {
  for (int i = 0; i < 3; ++i) {
    phi_(i) = std::exp(-dt_s / tau_s(i));
    // 1 - e^(-2 dt / tau) via expm1: exact to rounding even when dt / tau is ~1e-12
    drive_(i) = sigma(i) * std::sqrt(-std::expm1(-2.0 * dt_s / tau_s(i)));
  }
}

const Eigen::Vector3d& GaussMarkov::next(Rng& rng) {
  b_ = started_ ? Eigen::Vector3d(phi_.cwiseProduct(b_) + drive_.cwiseProduct(gaussian3(rng)))
                : Eigen::Vector3d(sigma_.cwiseProduct(gaussian3(rng)));
  started_ = true;
  return b_;
}

Eigen::Vector3d applyScaleMisalignment(const Eigen::Matrix3d& M, const Eigen::Vector3d& x) {
  if (isAllZero(M)) return x;
  return (Eigen::Matrix3d::Identity() + M) * x;
}

Eigen::Vector3d quantise(const Eigen::Vector3d& x, const Eigen::Vector3d& lsb) {
  Eigen::Vector3d y = x;
  for (int i = 0; i < 3; ++i) {
    if (lsb(i) > 0.0) y(i) = lsb(i) * std::round(x(i) / lsb(i));
  }
  return y;
}

bool saturate(Eigen::Vector3d& x, const Eigen::Vector3d& range) {
  bool clamped = false;
  for (int i = 0; i < 3; ++i) {
    if (!(range(i) > 0.0) || std::isinf(range(i)) || !(std::abs(x(i)) > range(i))) continue;
    x(i) = std::clamp(x(i), -range(i), range(i));
    clamped = true;
  }
  return clamped;
}

bool digitise(Eigen::Vector3d& x, const Eigen::Vector3d& lsb, const Eigen::Vector3d& range) {
  x = quantise(x, lsb);
  return saturate(x, range);
}

Eigen::Matrix3d misalignmentRotation(const Eigen::Vector3d& rotation_vector_rad) {
  return rotationFromVector(rotation_vector_rad);
}

}  // namespace imubench::sim

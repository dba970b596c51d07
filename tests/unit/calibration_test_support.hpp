#pragma once
// Small deterministic generators for the calibration tests (no dependence on sim/): a seeded
// Gaussian with a hand-written Box-Muller transform, smooth random rotation streams, the paper's
// magnetometer distortion, and the calibrated-field direction error of evaluation.md.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "imubench/core/params.hpp"
#include "imubench/estimator/mag_ekf.hpp"
#include "imubench/estimator/quaternion.hpp"

namespace imubench::testing {

/// std::mt19937 (fully specified) with Box-Muller on top, so streams are the same on every compiler.
class Gaussian {
 public:
  explicit Gaussian(std::uint32_t seed) : engine_(seed) {}

  /// uniform in the open interval (0, 1)
  double uniform() { return (static_cast<double>(engine_()) + 0.5) / 4294967296.0; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double radius = std::sqrt(-2.0 * std::log(uniform()));
    const double angle = 2.0 * kPi * uniform();
    spare_ = radius * std::sin(angle);
    has_spare_ = true;
    return radius * std::cos(angle);
  }
  /// The draws in sequence: the order in which a call's arguments are evaluated is unspecified
  /// (gcc right to left, clang left to right), so Vector3d(normal(), normal(), normal()) gave other
  /// data under clang; this is gcc's order, which the tests' tolerances were set with.
  Eigen::Vector3d normal3(double sigma) {
    const double z = normal(), y = normal(), x = normal();
    return sigma * Eigen::Vector3d(x, y, z);
  }

 private:
  std::mt19937 engine_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

/// Beijing-like Earth field in ENU: 54.5 uT, inclination 59 deg, declination -7 deg (design.md).
inline Eigen::Vector3d earthField_W() {
  const double m = 54.5, inc = 59.0 * kDegToRad, dec = -7.0 * kDegToRad;
  return m * Eigen::Vector3d(std::cos(inc) * std::sin(dec), std::cos(inc) * std::cos(dec), -std::sin(inc));
}

/// One sample of a motion: omega_B is the (constant) body rate over [t_k, t_k + dt].
struct MotionSample {
  Eigen::Quaterniond q_WB;
  Eigen::Vector3d omega_B;
  Eigen::Vector3d h_B;
};

/// Integrate a body-rate function into a stream; h_B = R(q_WB)^T m_W.
template <class RateFn>
std::vector<MotionSample> integrateMotion(double seconds, double rate_hz, const Eigen::Quaterniond& q0, RateFn rate) {
  const double dt = 1.0 / rate_hz;
  const int n = static_cast<int>(std::lround(seconds * rate_hz));
  std::vector<MotionSample> out;
  out.reserve(static_cast<std::size_t>(n));
  Eigen::Quaterniond q = q0;
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector3d omega = rate(k * dt);
    out.push_back({q, omega, q.toRotationMatrix().transpose() * earthField_W()});
    q = integrateBodyRate(q, omega, dt);
  }
  return out;
}

/// A smooth random hand-held shake: each body-rate axis is a sum of three sines, 0.2-1.2 Hz.
inline std::vector<MotionSample> shakeMotion(double seconds, double rate_hz, std::uint32_t seed,
                                             double amplitude_radps = 2.5) {
  Gaussian rng(seed);
  double amp[3][3], freq[3][3], phase[3][3];
  for (int a = 0; a < 3; ++a)
    for (int i = 0; i < 3; ++i) {
      amp[a][i] = amplitude_radps * rng.uniform(0.3, 0.7);
      freq[a][i] = rng.uniform(0.2, 1.2);
      phase[a][i] = rng.uniform(0.0, 2.0 * kPi);
    }
  const Eigen::Quaterniond q0 = quaternionFromVector(rng.normal3(1.0));
  return integrateMotion(seconds, rate_hz, q0, [&](double t) {
    Eigen::Vector3d w = Eigen::Vector3d::Zero();
    for (int a = 0; a < 3; ++a)
      for (int i = 0; i < 3; ++i) w(a) += amp[a][i] * std::sin(2.0 * kPi * freq[a][i] * t + phase[a][i]);
    return w;
  });
}

/// Flat on a desk, turning about the vertical only (body z = world z), at a varying rate.
inline std::vector<MotionSample> deskMotion(double seconds, double rate_hz) {
  return integrateMotion(seconds, rate_hz, Eigen::Quaterniond::Identity(), [](double t) {
    return Eigen::Vector3d(0.0, 0.0, 1.5 + 0.8 * std::sin(2.0 * kPi * 0.3 * t));
  });
}

/// Soft and hard iron as in the paper scenario: W = R (I + E), E non-symmetric within +-8%, a
/// rotation part R of a few degrees; V = (25, -40, 15) uT.
struct MagDistortion {
  Eigen::Matrix3d W;
  Eigen::Vector3d V;
  Eigen::Vector3d distort(const Eigen::Vector3d& h_B) const { return W * h_B + V; }
};

inline MagDistortion paperDistortion(std::uint32_t seed) {
  Gaussian rng(seed);
  Eigen::Matrix3d E;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) E(i, j) = rng.uniform(-0.08, 0.08);
  const double z = rng.uniform(-0.05, 0.05), y = rng.uniform(-0.05, 0.05), x = rng.uniform(-0.05, 0.05);  // see normal3()
  const Eigen::Matrix3d R = rotationFromVector(Eigen::Vector3d(x, y, z));
  return {R * (Eigen::Matrix3d::Identity() + E), Eigen::Vector3d(25.0, -40.0, 15.0)};
}

/// W / cbrt(det W): the scale-free soft iron that the gauge cannot fake.
inline Eigen::Matrix3d scaleFree(const Eigen::Matrix3d& W) { return W / std::cbrt(W.determinant()); }

/// evaluation.md: angle between W^-1 (W h + V - V^) and h, in degrees.
inline double directionErrorDeg(const MagEkf& ekf, const MagDistortion& d, const Eigen::Vector3d& h_B) {
  const Eigen::Vector3d c = ekf.correct(d.distort(h_B));
  return std::atan2(c.cross(h_B).norm(), c.dot(h_B)) * kRadToDeg;
}

/// Feeds a motion through the EKF as a sensor would: update at k = 0 starts it, then for each k
/// predict with the noisy gyro of the interval [k-1, k] and update with the noisy m~_k.
/// after(k) is called after each sample.
template <class After>
void runEkf(MagEkf& ekf, const std::vector<MotionSample>& motion, const MagDistortion& d, double sigma_m_uT,
            double gyro_sigma_radps, std::uint32_t seed, After after) {
  Gaussian noise(seed);
  const double dt = 0.01;
  for (std::size_t k = 0; k < motion.size(); ++k) {
    if (k > 0) ekf.predict(motion[k - 1].omega_B + noise.normal3(gyro_sigma_radps), dt);
    ekf.update(d.distort(motion[k].h_B) + noise.normal3(sigma_m_uT));
    after(k);
  }
}

/// Per-sample gyro noise std at 100 Hz for the LPMS-B2 density, 7 mdps/sqrt(Hz) (rad/s).
inline constexpr double kGyroSigma100Hz = 7e-3 * kDegToRad * 10.0;

}  // namespace imubench::testing

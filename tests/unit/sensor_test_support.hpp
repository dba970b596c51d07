#pragma once
// Helpers shared by the sensor-model suites: a smooth truth stream, noise-free parameters, a
// non-symmetric soft iron, and bitwise comparison.
#include <Eigen/Core>
#include <cmath>
#include <cstring>
#include <string>

#include "imubench/sim/sensor_model.hpp"

namespace imubench::sim::testing {

/// A non-symmetric soft iron with off-diagonal terms, as a key taped to the module gives.
inline Eigen::Matrix3d nonSymmetricW() {
  Eigen::Matrix3d W;
  W << 1.1, 0.2, 0.0,
       -0.1, 0.9, 0.05,
       0.3, 0.0, 1.2;
  return W;
}

/// n samples at rate_hz whose truth varies smoothly with k (so that errors cannot hide in a constant).
inline TruthStream makeTruth(std::size_t n, double rate_hz) {
  TruthStream truth(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) / rate_hz;
    truth[k].t_s = t;
    truth[k].omega_B = Eigen::Vector3d(0.1 * std::sin(t), -0.2, 0.3 * std::cos(0.5 * t));
    truth[k].f_B = Eigen::Vector3d(0.5 * std::sin(2.0 * t), 0.1, 9.81);
    truth[k].h_B = Eigen::Vector3d(20.0 * std::cos(t), 20.0 * std::sin(t), -45.0);
  }
  return truth;
}

/// The error terms of the first sensor model on (turn-on biases, gyro walk, soft and hard iron),
/// for the independence and purity tests.
inline SensorParams allTermsOn() {
  SensorParams p;
  p.gyro.turn_on_bias = Eigen::Vector3d(0.01, -0.02, 0.005);
  p.gyro.turn_on_bias_sigma = 0.003;
  p.gyro.bias_random_walk = 1e-4;
  p.accel.bias = Eigen::Vector3d(0.05, -0.03, 0.02);
  p.accel.bias_sigma = 0.02;
  p.mag.soft_iron = nonSymmetricW();
  p.mag.hard_iron = Eigen::Vector3d(25.0, -40.0, 15.0);
  return p;
}

/// Default parameters with every white noise off.
inline SensorParams noiseFree() {
  SensorParams p;
  p.gyro.noise_density = 0.0;
  p.accel.noise_density = 0.0;
  p.mag.noise_density = 0.0;
  return p;
}

inline bool sameBits(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::memcmp(a.data(), b.data(), 3 * sizeof(double)) == 0;
}

inline bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

}  // namespace imubench::sim::testing

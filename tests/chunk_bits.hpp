#pragma once
// Bit-for-bit comparison of streams, for the tests of chunked production: doubles compared as
// their bits (a -0 or a NaN payload counts), never within a tolerance.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <bit>
#include <cstdint>
#include <vector>

#include "imubench/core/streams.hpp"

namespace imubench::testing {

inline bool sameBits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

template <int N>
bool sameBits(const Eigen::Matrix<double, N, 1>& a, const Eigen::Matrix<double, N, 1>& b) {
  for (int i = 0; i < N; ++i) {
    if (!sameBits(a(i), b(i))) return false;
  }
  return true;
}

inline bool sameBits(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  for (int i = 0; i < 9; ++i) {
    if (!sameBits(a.data()[i], b.data()[i])) return false;
  }
  return true;
}

inline bool sameBits(const TruthSample& a, const TruthSample& b) {
  return sameBits(a.t_s, b.t_s) && sameBits(Eigen::Vector4d(a.q_WB.coeffs()), Eigen::Vector4d(b.q_WB.coeffs())) &&
         sameBits(a.omega_B, b.omega_B) && sameBits(a.f_B, b.f_B) && sameBits(a.h_B, b.h_B) &&
         sameBits(a.p_W, b.p_W) && a.phase == b.phase && a.disturbance == b.disturbance;
}

inline bool sameBits(const ImuSample& a, const ImuSample& b) {
  return sameBits(a.t_s, b.t_s) && sameBits(a.gyr_B, b.gyr_B) && sameBits(a.acc_B, b.acc_B) &&
         sameBits(a.mag_B, b.mag_B) && a.fresh == b.fresh;
}

inline bool sameBits(std::uint8_t a, std::uint8_t b) { return a == b; }
inline bool sameBits(std::size_t a, std::size_t b) { return a == b; }

/// Whether two series are the same bits, element by element; names the first that differs.
template <class T>
::testing::AssertionResult sameSeries(const std::vector<T>& a, const std::vector<T>& b) {
  if (a.size() != b.size()) return ::testing::AssertionFailure() << "sizes " << a.size() << " and " << b.size();
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (!sameBits(a[k], b[k])) return ::testing::AssertionFailure() << "element " << k << " differs";
  }
  return ::testing::AssertionSuccess();
}

}  // namespace imubench::testing

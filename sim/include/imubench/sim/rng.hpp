#pragma once
// Portable, fixed-algorithm randomness for the sensor model.
//
// The C++ standard fixes the engines of <random> but not the distributions
// (std::normal_distribution differs between standard libraries), so the bits of a simulated
// stream would depend on the toolchain. Everything here is written out instead:
//   seeding    splitmix64 (Steele, Lea, Flood 2014), also used to derive per-channel seeds;
//   engine     xoshiro256** 1.0 (Blackman, Vigna 2018), 256-bit state, period 2^256 - 1;
//   uniform    the top 53 bits of one output, scaled to [0, 1);
//   Gaussian   Marsaglia's polar method (needs only std::log and std::sqrt; the second
//              value of each accepted pair is kept for the next call).
// The output is bit-identical wherever std::log is (glibc: everywhere on this platform).

#include <array>
#include <cstdint>

#include "imubench/sim/splitmix64.hpp"

namespace imubench::sim {

/// Seed of one random stream, from the scenario seed and the stream's channel id. Distinct
/// channels give unrelated streams, so adding or re-parameterising one never shifts another.
std::uint64_t deriveSeed(std::uint64_t scenario_seed, std::uint64_t channel_id);

/// One random stream per error term of the sensor model. The numbers are part of the file
/// format of a run (same seed, same bits): never renumber, only append.
enum class Channel : std::uint64_t {
  kGyroNoise = 1,   ///< gyro white noise, 3 draws per sample
  kGyroBiasWalk,    ///< gyro bias random-walk increments, 3 draws per sample
  kGyroTurnOn,      ///< random part of the gyro turn-on bias, 3 draws per run
  kAccelNoise,      ///< accelerometer white noise, 3 draws per sample
  kAccelTurnOn,     ///< random part of the accelerometer bias, 3 draws per run
  kMagNoise,        ///< magnetometer white noise, 3 draws per sample
  kGyroBiasInstability,   ///< gyro Gauss-Markov bias: 3 draws for b_0, then 3 per sample
  kAccelBiasInstability,  ///< accelerometer Gauss-Markov bias: 3 draws for b_0, then 3 per sample
  kAccelBiasWalk,         ///< accelerometer bias random-walk increments, 3 draws per sample
  kTimestampJitter,       ///< timestamp errors, 1 draw per truth sample (plus redraws)
  kDropSample,            ///< dropped samples, 1 uniform draw per truth sample
};

/// Seed of the stream of `channel` in a run seeded with `scenario_seed`.
inline std::uint64_t deriveSeed(std::uint64_t scenario_seed, Channel channel) {
  return deriveSeed(scenario_seed, static_cast<std::uint64_t>(channel));
}

/// xoshiro256** engine with a uniform and a standard-normal sampler.
class Rng {
 public:
  /// State filled by four splitmix64 steps from `seed` (the generator authors' recommendation).
  explicit Rng(std::uint64_t seed);
  /// Engine started from a raw state (not all zero); for checking against reference vectors.
  static Rng fromState(const std::array<std::uint64_t, 4>& state);

  /// Next raw 64-bit output.
  std::uint64_t next();
  /// Uniform on [0, 1), multiples of 2^-53.
  double uniform01();
  /// Standard normal N(0, 1).
  double gaussian();

 private:
  Rng() = default;
  std::array<std::uint64_t, 4> s_{};
  double spare_ = 0.0;       ///< second value of the last polar pair
  bool has_spare_ = false;
};

}  // namespace imubench::sim

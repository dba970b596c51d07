#include "imubench/sim/rng.hpp"

#include <cmath>

namespace imubench::sim {
namespace {

constexpr std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

}  // namespace

std::uint64_t deriveSeed(std::uint64_t scenario_seed, std::uint64_t channel_id) {
  // mixing the channel before combining keeps (seed, channel) and (seed', channel') with
  // seed ^ channel == seed' ^ channel' apart; the outer mix spreads the combination
  return mix64(mix64(scenario_seed + kGoldenGamma) ^ mix64(channel_id * kGoldenGamma + 1));
}

Rng::Rng(std::uint64_t seed) {
  for (auto& word : s_) word = splitmix64(seed);
}

Rng Rng::fromState(const std::array<std::uint64_t, 4>& state) {
  Rng rng;
  rng.s_ = state;
  return rng;
}

std::uint64_t Rng::next() {
  const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
  const std::uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = rotl(s_[3], 45);
  return result;
}

double Rng::uniform01() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

double Rng::gaussian() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  // polar method: a uniform point in the unit disc (rejecting the origin) gives two
  // independent normals u*f and v*f with f = sqrt(-2 ln s / s)
  double u = 0.0, v = 0.0, s = 0.0;
  do {
    u = 2.0 * uniform01() - 1.0;
    v = 2.0 * uniform01() - 1.0;
    s = u * u + v * v;
  } while (s >= 1.0 || s == 0.0);
  const double f = std::sqrt(-2.0 * std::log(s) / s);
  spare_ = v * f;
  has_spare_ = true;
  return u * f;
}

}  // namespace imubench::sim

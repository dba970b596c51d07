#include "imubench/sim/sensor_model.hpp"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <utility>

#include "imubench/sim/rng.hpp"

namespace imubench::sim {
namespace {

std::string num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

std::string matrixText(const Eigen::Matrix3d& m) {
  std::string s = "[";
  for (int r = 0; r < 3; ++r) {
    s += r ? ", [" : "[";
    for (int c = 0; c < 3; ++c) s += (c ? ", " : "") + num(m(r, c));
    s += "]";
  }
  return s + "]";
}

/// Nominal sample interval (s) of a stream whose times must be finite and strictly increasing.
double nominalDt(const TruthStream& truth) {
  if (truth.size() < 2) {
    throw std::invalid_argument("sensor model: the truth stream needs at least 2 samples, got " +
                                std::to_string(truth.size()));
  }
  for (std::size_t k = 0; k < truth.size(); ++k) {
    const bool finite = std::isfinite(truth[k].t_s);
    if (!finite || (k > 0 && !(truth[k].t_s > truth[k - 1].t_s))) {
      throw std::invalid_argument(
          "sensor model: truth times must be finite and strictly increasing, but t[" +
          std::to_string(k) + "] = " + num(truth[k].t_s) +
          (finite ? " s follows t[" + std::to_string(k - 1) + "] = " + num(truth[k - 1].t_s) + " s"
                  : " s"));
    }
  }
  return (truth.back().t_s - truth.front().t_s) / static_cast<double>(truth.size() - 1);
}

/// Per-sample std (unit of density * sqrt(Hz)) of white noise of the given density.
double whiteNoiseSigma(double noise_density, double dt_s) { return noise_density / std::sqrt(dt_s); }

Eigen::Vector3d gaussian3(Rng& rng) {
  // named draws fix the order x, y, z (the order of evaluation of arguments is unspecified)
  const double x = rng.gaussian();
  const double y = rng.gaussian();
  const double z = rng.gaussian();
  return {x, y, z};
}

/// Bias constant over a run: fixed part plus a per-axis N(0, sigma^2) draw.
Eigen::Vector3d drawConstantBias(const Eigen::Vector3d& fixed, double sigma, Rng& rng) {
  return fixed + sigma * gaussian3(rng);
}

/// Bias at each sample: b_0 given, b_k = b_k-1 + random_walk * sqrt(dt) * N(0, I).
std::vector<Eigen::Vector3d> biasRandomWalk(const Eigen::Vector3d& b_0, double random_walk,
                                            double dt_s, std::size_t n, Rng& rng) {
  const double step_sigma = random_walk * std::sqrt(dt_s);
  std::vector<Eigen::Vector3d> b(n);
  b[0] = b_0;
  for (std::size_t k = 1; k < n; ++k) b[k] = b[k - 1] + step_sigma * gaussian3(rng);
  return b;
}

void measureGyro(const TruthStream& truth, const GyroParams& p, std::uint64_t seed, double dt_s,
                 ImuStream& out, SensorTruth* sensor_truth) {
  Rng noise(deriveSeed(seed, Channel::kGyroNoise));
  Rng walk(deriveSeed(seed, Channel::kGyroBiasWalk));
  Rng turn_on(deriveSeed(seed, Channel::kGyroTurnOn));
  const Eigen::Vector3d b_0 = drawConstantBias(p.turn_on_bias, p.turn_on_bias_sigma, turn_on);
  std::vector<Eigen::Vector3d> b_g = biasRandomWalk(b_0, p.bias_random_walk, dt_s, truth.size(), walk);
  const double sigma = whiteNoiseSigma(p.noise_density, dt_s);
  for (std::size_t k = 0; k < truth.size(); ++k) {
    out[k].gyr_B = truth[k].omega_B + b_g[k] + sigma * gaussian3(noise);
  }
  if (sensor_truth) {
    sensor_truth->gyro_turn_on_bias_B = b_0;
    sensor_truth->gyro_bias_B = std::move(b_g);
  }
}

void measureAccel(const TruthStream& truth, const AccelParams& p, std::uint64_t seed, double dt_s,
                  ImuStream& out, SensorTruth* sensor_truth) {
  Rng noise(deriveSeed(seed, Channel::kAccelNoise));
  Rng turn_on(deriveSeed(seed, Channel::kAccelTurnOn));
  const Eigen::Vector3d b_a = drawConstantBias(p.bias, p.bias_sigma, turn_on);
  const double sigma = whiteNoiseSigma(p.noise_density, dt_s);
  for (std::size_t k = 0; k < truth.size(); ++k) {
    out[k].acc_B = truth[k].f_B + b_a + sigma * gaussian3(noise);
  }
  if (sensor_truth) sensor_truth->accel_bias_B = b_a;
}

void measureMag(const TruthStream& truth, const MagParams& p, std::uint64_t seed, double dt_s,
                ImuStream& out, SensorTruth* sensor_truth) {
  Rng noise(deriveSeed(seed, Channel::kMagNoise));
  const double sigma = whiteNoiseSigma(p.noise_density, dt_s);
  for (std::size_t k = 0; k < truth.size(); ++k) {
    out[k].mag_B = distortField(p.soft_iron, p.hard_iron, truth[k].h_B) + sigma * gaussian3(noise);
  }
  if (sensor_truth) {
    sensor_truth->soft_iron_W = p.soft_iron;
    sensor_truth->hard_iron_V_uT = p.hard_iron;
  }
}

}  // namespace

void MagParams::validate(const std::string& path, std::vector<std::string>& errors) const {
  bool finite = true;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      if (std::isfinite(soft_iron(r, c))) continue;
      finite = false;
      errors.push_back(path + ".soft_iron[" + std::to_string(r) + "][" + std::to_string(c) +
                       "] = " + num(soft_iron(r, c)) + ": must be a finite number");
    }
  }
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(hard_iron(i))) {
      errors.push_back(path + ".hard_iron_uT[" + std::to_string(i) + "] = " + num(hard_iron(i)) +
                       ": must be a finite number");
    }
  }
  if (!finite) return;
  const double det = soft_iron.determinant();
  const Eigen::Vector3d sv = Eigen::JacobiSVD<Eigen::Matrix3d>(soft_iron).singularValues();
  const double cond = sv(2) > 0.0 ? sv(0) / sv(2) : std::numeric_limits<double>::infinity();
  if (std::abs(det) < kMinAbsDet || !(cond <= kMaxCondition)) {
    errors.push_back(path + ".soft_iron = " + matrixText(soft_iron) + ": det = " + num(det) +
                     ", condition number = " + num(cond) +
                     "; must be invertible with |det| >= " + num(kMinAbsDet) +
                     " and condition number <= " + num(kMaxCondition));
  }
}

ImuStream measure(const TruthStream& truth, const SensorParams& params, std::uint64_t seed,
                  SensorTruth* sensor_truth) {
  const double dt_s = nominalDt(truth);
  ImuStream out(truth.size());
  for (std::size_t k = 0; k < truth.size(); ++k) out[k].t_s = truth[k].t_s;
  measureGyro(truth, params.gyro, seed, dt_s, out, sensor_truth);
  measureAccel(truth, params.accel, seed, dt_s, out, sensor_truth);
  measureMag(truth, params.mag, seed, dt_s, out, sensor_truth);
  return out;
}

Eigen::Vector3d distortField(const Eigen::Matrix3d& W, const Eigen::Vector3d& V,
                             const Eigen::Vector3d& h_B) {
  return W * h_B + V;
}

Eigen::Vector3d correctField(const Eigen::Matrix3d& W, const Eigen::Vector3d& V,
                             const Eigen::Vector3d& m_B) {
  return W.partialPivLu().solve(m_B - V);
}

}  // namespace imubench::sim

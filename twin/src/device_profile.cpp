#include "imubench/twin/device_profile.hpp"

#include <cmath>
#include <stdexcept>

namespace imubench::twin {
namespace {

double rmsOfAxes(const AxisFigures& f) {
  double sum = 0.0;
  for (const auto& axis : f) sum += axis.value * axis.value;
  return std::sqrt(sum / 3.0);
}

Eigen::Vector3d valuesOf(const AxisFigures& f) { return {f[0].value, f[1].value, f[2].value}; }

/// A Gauss-Markov bias where every axis' Allan curve has its hump (eval/allan.hpp reads its sigma
/// and correlation time off it, the white noise removed), else none.
template <class P>
void gaussMarkovFromAllan(const ChannelNoise& noise, P& params) {
  Eigen::Vector3d sigma, tau;
  for (int i = 0; i < 3; ++i) {
    sigma[i] = noise.allan[i].gauss_markov_sigma;
    tau[i] = noise.allan[i].gauss_markov_correlation_time_s;
  }
  if (!sigma.allFinite() || !tau.allFinite() || !(sigma.minCoeff() > 0.0) || !(tau.minCoeff() > 0.0)) return;
  params.bias_instability = sigma;
  params.bias_correlation_time = tau;
}

}  // namespace

DeviceProfile identifyDevice(std::span<const ImuSample> imu, double dt_s, std::vector<RowRange> rests,
                             const sim::RecordedPoses* reference, std::span<const std::uint8_t> movement,
                             const IdentifyParams& params) {
  if (rests.empty()) rests = findRestSegments(imu, dt_s, params.rest);
  DeviceProfile out;
  out.duration_s = imu.empty() ? 0.0 : imu.back().t_s - imu.front().t_s;
  out.noise = identifyNoise(imu, dt_s, rests);
  const NoiseProfile& n = out.noise;

  sim::GyroParams& gyro = out.sensor.gyro;
  gyro.noise_density = rmsOfAxes(n.gyro.noise_density);
  gyro.turn_on_bias = valuesOf(n.gyro.mean);
  gyro.lsb = valuesOf(n.gyro.quantisation);
  gaussMarkovFromAllan(n.gyro, gyro);
  sim::AccelParams& accel = out.sensor.accel;
  accel.noise_density = rmsOfAxes(n.accel.noise_density);
  accel.lsb = valuesOf(n.accel.quantisation);
  gaussMarkovFromAllan(n.accel, accel);
  sim::MagParams& mag = out.sensor.mag;
  mag.noise_density = rmsOfAxes(n.mag.noise_density);
  mag.lsb = valuesOf(n.mag.quantisation);
  if (n.mag_rate_hz.known() && n.mag_rate_hz.value < 0.999 / dt_s) out.sensor.timing.mag_rate_hz = n.mag_rate_hz.value;

  out.environment.field_magnitude_uT = n.field_norm_uT.value;
  out.environment.inclination = n.inclination_rad.value;
  out.environment.declination = 0.0;
  if (reference == nullptr) return out;

  out.reference_noise = referenceNoiseAtRest(reference->q_WM, n.rests);
  out.alignment = alignReference(imu, *reference, movement, gyro.turn_on_bias, params.alignment);
  accel.bias = valuesOf(out.alignment->accel_bias_mps2);
  // the magnetometer's noise of one reading, per axis: the density at its own rate
  const double mag_rate_hz = n.mag_rate_hz.known() ? n.mag_rate_hz.value : 1.0 / dt_s;
  const double reading_sigma_uT = mag.noise_density * std::sqrt(mag_rate_hz);
  const auto ironAgainst = [&](const AlignedReference& aligned) {
    return fitIronWithWindow(imu, aligned.q_WS, reading_sigma_uT, params.mag_fit, params.hard_iron_window);
  };
  // the latency, read off the readings without an attached magnet (its step, found on time first,
  // dwarfs what the latency does to the residual)
  AlignedReference aligned = alignedReference(*reference, *out.alignment, params.alignment);
  IronWithWindow iron = ironAgainst(aligned);
  const std::vector<ImuSample> without_attached =
      iron.window && explainsTheResidual(*iron.window) ? withoutTheStep(imu, *iron.window) : std::vector<ImuSample>{};
  out.mag_latency = identifyMagLatency(without_attached.empty() ? imu : std::span<const ImuSample>(without_attached),
                                       *reference, *out.alignment, params.alignment, params.mag_fit, params.mag_latency);
  const Figure& latency = out.mag_latency->latency_s;
  if (latency.value >= params.min_latency_sigmas * latency.uncertainty && latency.value > 0.0) {
    out.sensor.timing.mag_latency_s = latency.value;
    // the magnetometer's view of the reference: the pose of its latency ago
    aligned = alignedReference(*reference, *out.alignment, params.alignment, latency.value);
    iron = ironAgainst(aligned);
  }
  out.mag_fit = std::move(iron.fit);
  out.hard_iron_window = iron.window;
  std::vector<ImuSample> without_magnet;
  std::span<const ImuSample> readings = imu;
  if (out.hard_iron_window && explainsTheResidual(*out.hard_iron_window)) {
    const HardIronWindow& w = *out.hard_iron_window;
    mag.hard_iron_step = w.step_S_uT;
    mag.hard_iron_step_time_s = w.start_s;
    mag.hard_iron_step_end_time_s = w.to_the_end ? 0.0 : w.end_s;
    without_magnet = withoutTheStep(imu, w);
    readings = without_magnet;
  }
  mag.soft_iron = out.mag_fit->soft_iron;
  mag.hard_iron = out.mag_fit->hard_iron_uT;
  out.environment.field_magnitude_uT = out.mag_fit->field_norm_uT.value;
  out.environment.inclination = out.mag_fit->inclination_rad.value;
  out.environment.declination = out.mag_fit->declination_rad.value;
  try {
    out.dipole = fitDipole(residualField_W(readings, aligned.q_WS, *out.mag_fit), aligned.p_S_W);
  } catch (const std::invalid_argument&) {
    return out;  // too few fresh readings with a reference: no dipole
  }
  if (explainsTheResidual(*out.dipole)) {
    sim::DipoleDisturbance magnet;
    magnet.start_s = 0.0;
    magnet.end_s = out.duration_s;
    magnet.position_W_m = out.dipole->position_W_m;
    magnet.moment_W_Am2 = out.dipole->moment_W_Am2;
    out.disturbances.push_back(magnet);
    // the iron fit's Earth field took up the magnet's mean: the dipole fit's constant is its part
    const Eigen::Vector3d e = out.mag_fit->field_W_uT + out.dipole->offset_W_uT;
    out.environment.field_magnitude_uT = e.norm();
    out.environment.inclination = inclinationOf(e);
    out.environment.declination = declinationOf(e);
  }
  return out;
}

}  // namespace imubench::twin

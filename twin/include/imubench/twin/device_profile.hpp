#pragma once
// A device identified from a log, in the scenario's own schema: sim::SensorParams (the `sensor:`
// group) and sim::Environment (`environment:`), with the figures they came from.
//
// From the rest segments (noise_profile.hpp): the gyro's and accelerometer's white-noise density
// (the sensor model has one per sensor: the RMS of the three axes), the gyro's turn-on bias (the
// first rest's mean), every sensor's quantisation step, the magnetometer's noise at its own rate
// and that rate; a Gauss-Markov bias where the Allan deviation of the longest rest shows its hump (every axis).
// With a reference orientation (reference_alignment.hpp, mag_reference_fit.hpp): the
// accelerometer bias of the lever-arm fit, the magnetometer's latency against the gyro
// (mag_latency.hpp, read off the readings without an attached magnet; in the profile when it is
// at least 2 sigma from 0, the iron, window and dipole then fitted with it), the magnetometer's W
// and V, and the Earth field's
// magnitude, inclination and declination in the reference's world frame; a magnet attached for a
// while (hard_iron_window.hpp: the sensor's hard_iron_step over a window, the iron then fitted
// outside it), and a world-fixed dipole fitted to what the iron fit (and the window) leave
// (dipole_fit.hpp), a magnet near the path. Without one the field
// is the first rest's uncalibrated mean (magnitude and inclination, declination 0) and the
// magnetometer is left uncalibrated (W = I, V = 0). Gravity stays 9.81 m/s^2 (the accelerometer's
// own norm at rest is reported beside it: its scale error is not gravity).

#include <optional>
#include <span>
#include <vector>

#include "imubench/core/streams.hpp"
#include "imubench/sim/environment.hpp"
#include "imubench/sim/mag_disturbance.hpp"
#include "imubench/sim/motion/recorded.hpp"
#include "imubench/sim/sensor_model.hpp"
#include "imubench/twin/dipole_fit.hpp"
#include "imubench/twin/hard_iron_window.hpp"
#include "imubench/twin/mag_latency.hpp"
#include "imubench/twin/mag_reference_fit.hpp"
#include "imubench/twin/noise_profile.hpp"
#include "imubench/twin/reference_alignment.hpp"
#include "imubench/twin/reference_noise.hpp"
#include "imubench/twin/rest_segments.hpp"

namespace imubench::twin {

struct DeviceProfile {
  double duration_s = 0.0;                      ///< of the log
  NoiseProfile noise;
  std::optional<ReferenceAlignment> alignment;  ///< with a reference
  std::optional<ReferenceNoise> reference_noise;  ///< with a reference: its orientation's noise at rest
  std::optional<MagLatency> mag_latency;        ///< with a reference (in the profile when significant)
  std::optional<MagReferenceFit> mag_fit;       ///< with a reference
  std::optional<HardIronWindow> hard_iron_window;  ///< with a reference: a significant window (in the profile if it explains the residual)
  std::optional<DipoleFit> dipole;              ///< with a reference: a magnet in the residual field
  sim::SensorParams sensor;                     ///< the profile, `sensor:`
  sim::Environment environment;                 ///< `environment:`
  /// `disturbances:`: the dipole over the whole log where it explains the residual field
  /// (explainsTheResidual; the environment's field then has the fit's constant added)
  std::vector<sim::MagDisturbance> disturbances;
};

struct IdentifyParams {
  RestParams rest;
  AlignmentParams alignment;
  MagFitParams mag_fit;
  MagLatencyParams mag_latency;
  double min_latency_sigmas = 2.0;  ///< the latency goes into the profile when latency / its sigma is at least this
  HardIronWindowParams hard_iron_window;
};

/// Identifies the device. rests: the rest segments (empty: found with params.rest). reference:
/// the log's reference (nullptr: none); movement: its scoring rows (may be empty). Throws
/// std::invalid_argument when there is no rest, or a reference too short to align.
DeviceProfile identifyDevice(std::span<const ImuSample> imu, double dt_s, std::vector<RowRange> rests,
                             const sim::RecordedPoses* reference, std::span<const std::uint8_t> movement,
                             const IdentifyParams& params = {});

}  // namespace imubench::twin

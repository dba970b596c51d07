#pragma once
// The magnetometer's latency against the gyro's clock, from a log with a reference: a reading at
// t_k shows the field of t_k - L (the sensor model's timing.mag_latency_s, sensor_timing.hpp).
//
// The aligned reference is already on the IMU's clock (reference_alignment.hpp: its offset is
// found from the gyro), so L is the delay of that reference (alignedReference's delay_s) that
// minimises the iron fit's residual (mag_reference_fit.hpp, refitted at every L): in motion a
// reading L late is the field turned by omega L, so the residual grows on both sides of the
// true L. Search: a grid over [0, max_latency_s] in grid_step_s, then golden section between the
// best point's neighbours down to tolerance_s. Uncertainty: with the fit at L held, the L that
// minimises each of `blocks` consecutive blocks' residual (a grid of block_step_s over
// +-block_span_s about L, a parabola through the best three), their spread / sqrt(blocks).

#include <cstddef>
#include <span>

#include "imubench/core/streams.hpp"
#include "imubench/sim/motion/recorded.hpp"
#include "imubench/twin/figure.hpp"
#include "imubench/twin/mag_reference_fit.hpp"
#include "imubench/twin/reference_alignment.hpp"

namespace imubench::twin {

struct MagLatencyParams {
  double max_latency_s = 0.05;   ///< search range [0, this] (s)
  double grid_step_s = 0.005;    ///< the grid before the golden section (s)
  double tolerance_s = 1e-4;     ///< golden section's end (s)
  int blocks = 8;                ///< blocks for the uncertainty
  double block_span_s = 0.004;   ///< each block's grid about L (s)
  double block_step_s = 0.0005;
};

struct MagLatency {
  Figure latency_s;                  ///< L
  double residual_at_zero_uT = 0.0;  ///< the iron fit's residual (RMS of |r| over its kept readings) at L = 0
  double residual_uT = 0.0;          ///< and at L
  std::size_t readings = 0;          ///< fresh readings with a reference
};

/// L of the magnetometer (see above). Throws std::invalid_argument with too few readings for the
/// iron fit (fewer than 50).
MagLatency identifyMagLatency(std::span<const ImuSample> imu, const sim::RecordedPoses& reference,
                              const ReferenceAlignment& alignment, const AlignmentParams& alignment_params = {},
                              const MagFitParams& fit_params = {}, const MagLatencyParams& params = {});

}  // namespace imubench::twin

#pragma once
// The recorded motion held still where the device rests. Over each of the IMU's rest segments
// (rest_segments.hpp) the reference pose is replaced by its mean over the segment's rows with a
// reference: the chordal mean of the orientations (reference_noise.hpp), the mean position.
// Why: the optical reference's own noise at rest (0.02-0.09 deg RMS on BROAD), differentiated by
// the recorded motion's spline (25 ms knots), is a rate of the order of 1 deg/s, five times
// paper's stillness threshold (0.2 deg/s) and ten times the real gyro's noise over 0.01 s: a twin
// that followed it would never rest where the real module did. Rows without a reference stay
// without one (a gap is bridged by the recorded motion's own rule).

#include <vector>

#include "imubench/sim/motion/recorded.hpp"
#include "imubench/twin/rest_segments.hpp"

namespace imubench::twin {

sim::RecordedPoses stillAtRest(sim::RecordedPoses poses, const std::vector<RowRange>& rests);

}  // namespace imubench::twin

#include "imubench/sim/stream_shape.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "imubench/core/format.hpp"

namespace imubench::sim {

void requireTwoSamples(std::size_t samples) {
  if (samples < 2) {
    throw std::invalid_argument("sensor model: the truth stream needs at least 2 samples, got " +
                                std::to_string(samples));
  }
}

StreamShape shapeOf(const TruthStream& truth) {
  requireTwoSamples(truth.size());
  for (std::size_t k = 0; k < truth.size(); ++k) {
    const bool finite = std::isfinite(truth[k].t_s);
    if (!finite || (k > 0 && !(truth[k].t_s > truth[k - 1].t_s))) {
      throw std::invalid_argument(
          "sensor model: truth times must be finite and strictly increasing, but t[" +
          std::to_string(k) + "] = " + formatExact(truth[k].t_s) +
          (finite ? " s follows t[" + std::to_string(k - 1) + "] = " + formatExact(truth[k - 1].t_s) + " s"
                  : " s"));
    }
  }
  StreamShape shape{truth.size(), truth.front().t_s, truth.back().t_s, std::numeric_limits<double>::infinity()};
  for (std::size_t k = 1; k < truth.size(); ++k) {
    shape.min_spacing_s = std::min(shape.min_spacing_s, truth[k].t_s - truth[k - 1].t_s);
  }
  return shape;
}

}  // namespace imubench::sim

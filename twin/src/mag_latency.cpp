#include "imubench/twin/mag_latency.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <vector>

namespace imubench::twin {
namespace {

/// RMS of |r| over the fit's kept readings (its per-axis figures).
double residualOf(const MagReferenceFit& fit) {
  double sq = 0.0;
  for (const auto& axis : fit.residual_rms_uT) sq += axis.value * axis.value;
  return std::sqrt(sq);
}

/// The minimiser of a parabola through (x[i-1..i+1], y[...]) (equally spaced), x[i] if flat.
double parabolaMin(const std::vector<double>& x, const std::vector<double>& y, std::size_t i) {
  if (i == 0 || i + 1 >= x.size()) return x[i];
  const double curvature = y[i - 1] - 2.0 * y[i] + y[i + 1];
  if (!(curvature > 0.0)) return x[i];
  return x[i] + 0.5 * (x[i] - x[i - 1]) * (y[i - 1] - y[i + 1]) / curvature;
}

}  // namespace

MagLatency identifyMagLatency(std::span<const ImuSample> imu, const sim::RecordedPoses& reference,
                              const ReferenceAlignment& alignment, const AlignmentParams& alignment_params,
                              const MagFitParams& fit_params, const MagLatencyParams& params) {
  MagFitParams search = fit_params;
  search.blocks = 0;  // no jackknife while searching
  const auto residualAt = [&](double delay_s) {
    const AlignedReference aligned = alignedReference(reference, alignment, alignment_params, delay_s);
    return residualOf(fitMagAgainstReference(imu, aligned.q_WS, {}, search));
  };
  MagLatency out;
  // the grid, then golden section between the best point's neighbours
  const int steps = std::max(1, static_cast<int>(std::round(params.max_latency_s / params.grid_step_s)));
  double best_delay = 0.0, best = residualAt(0.0);
  out.residual_at_zero_uT = best;
  for (int i = 1; i <= steps; ++i) {
    const double d = params.max_latency_s * i / steps, r = residualAt(d);
    if (r < best) {
      best = r;
      best_delay = d;
    }
  }
  const double step = params.max_latency_s / steps;
  double a = std::max(0.0, best_delay - step), b = std::min(params.max_latency_s, best_delay + step);
  const double g = (std::sqrt(5.0) - 1.0) / 2.0;
  double c = b - g * (b - a), d = a + g * (b - a), rc = residualAt(c), rd = residualAt(d);
  while (b - a > params.tolerance_s) {
    if (rc < rd) {  // the minimum is in [a, d]
      b = d;
      d = c;
      rd = rc;
      c = b - g * (b - a);
      rc = residualAt(c);
    } else {  // in [c, b]
      a = c;
      c = d;
      rc = rd;
      d = a + g * (b - a);
      rd = residualAt(d);
    }
  }
  if (std::min(rc, rd) < best) {
    best = std::min(rc, rd);
    best_delay = rc < rd ? c : d;
  }

  // uncertainty: per block, the delay that minimises its residual with the fit at L held
  const AlignedReference at_l = alignedReference(reference, alignment, alignment_params, best_delay);
  const MagReferenceFit fit = fitMagAgainstReference(imu, at_l.q_WS, {}, search);
  out.readings = fit.readings;
  std::vector<std::size_t> rows;
  std::vector<double> norms;
  for (std::size_t k = 0; k < imu.size(); ++k) {
    if ((imu[k].fresh & kMagFresh) == 0 || !imu[k].mag_B.allFinite() || !at_l.q_WS[k].coeffs().allFinite()) continue;
    rows.push_back(k);
    norms.push_back((imu[k].mag_B - fit.soft_iron * (at_l.q_WS[k].conjugate() * fit.field_W_uT) - fit.hard_iron_uT).norm());
  }
  std::vector<double> sorted = norms;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
  const double limit = fit_params.trim_factor * sorted[sorted.size() / 2];
  const auto blocks = static_cast<std::size_t>(std::max(params.blocks, 1));
  const int half = static_cast<int>(std::round(params.block_span_s / params.block_step_s));
  std::vector<double> delays;
  std::vector<std::vector<double>> sq(blocks);
  for (int i = -half; i <= half; ++i) {
    const double delay = best_delay + i * params.block_step_s;
    delays.push_back(delay);
    const AlignedReference aligned = alignedReference(reference, alignment, alignment_params, delay);
    for (auto& s : sq) s.push_back(0.0);
    for (std::size_t j = 0; j < rows.size(); ++j) {
      if (norms[j] > limit) continue;  // the readings the fit leaves out
      const std::size_t k = rows[j];
      const Eigen::Vector3d r =
          imu[k].mag_B - fit.soft_iron * (aligned.q_WS[k].conjugate() * fit.field_W_uT) - fit.hard_iron_uT;
      sq[j * blocks / rows.size()].back() += r.squaredNorm();
    }
  }
  double mean = 0.0, var = 0.0;
  std::vector<double> per_block;
  for (const auto& s : sq) {
    const auto i = static_cast<std::size_t>(std::min_element(s.begin(), s.end()) - s.begin());
    per_block.push_back(parabolaMin(delays, s, i));
    mean += per_block.back();
  }
  mean /= static_cast<double>(blocks);
  for (const double x : per_block) var += (x - mean) * (x - mean);
  const double spread = blocks > 1 ? std::sqrt(var / static_cast<double>(blocks - 1)) : 0.0;
  out.latency_s = {best_delay, spread / std::sqrt(static_cast<double>(blocks)), fit.kept};
  out.residual_uT = best;
  return out;
}

}  // namespace imubench::twin

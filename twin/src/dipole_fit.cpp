#include "imubench/twin/dipole_fit.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>

namespace imubench::twin {
namespace {

constexpr double kMu0Over4Pi_uT = 0.1;  // mu0 / (4 pi) in uT m^3 / (A m^2)
constexpr std::size_t kSearchRows = 2000;

/// d(p) = G(p - x) mu
Eigen::Matrix3d dipoleMatrix(const Eigen::Vector3d& r) {
  const double d = r.norm();
  const Eigen::Vector3d u = r / d;
  return kMu0Over4Pi_uT * (3.0 * u * u.transpose() - Eigen::Matrix3d::Identity()) / (d * d * d);
}

struct Rows {
  std::vector<Eigen::Vector3d> r, p;
};

struct Linear {
  Eigen::Vector3d moment = Eigen::Vector3d::Zero(), offset = Eigen::Vector3d::Zero();
  double cost = std::numeric_limits<double>::infinity();
};

Linear solveAt(const Rows& rows, const Eigen::Vector3d& x) {
  Eigen::Matrix<double, 6, 6> N = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> b = Eigen::Matrix<double, 6, 1>::Zero();
  double rr = 0.0;
  for (std::size_t k = 0; k < rows.r.size(); ++k) {
    const Eigen::Vector3d d = rows.p[k] - x;
    if (d.norm() < 1e-3) return {};  // inside the sensor: no dipole there
    Eigen::Matrix<double, 3, 6> J;
    J << dipoleMatrix(d), Eigen::Matrix3d::Identity();
    N += J.transpose() * J;
    b += J.transpose() * rows.r[k];
    rr += rows.r[k].squaredNorm();
  }
  Linear out;
  const Eigen::Matrix<double, 6, 1> theta = N.ldlt().solve(b);
  out.moment = theta.head<3>();
  out.offset = theta.tail<3>();
  out.cost = rr - b.dot(theta);  // the least-squares residual sum
  return out;
}

/// Nelder-Mead on f from x0 with an initial simplex of size step.
Eigen::Vector3d nelderMead(const std::function<double(const Eigen::Vector3d&)>& f, const Eigen::Vector3d& x0,
                           double step, int iterations) {
  std::array<Eigen::Vector3d, 4> x{x0, x0, x0, x0};
  for (int i = 0; i < 3; ++i) x[i + 1][i] += step;
  std::array<double, 4> fx{};
  for (int i = 0; i < 4; ++i) fx[i] = f(x[i]);
  for (int it = 0; it < iterations; ++it) {
    std::array<int, 4> order{0, 1, 2, 3};
    std::sort(order.begin(), order.end(), [&](int a, int b) { return fx[a] < fx[b]; });
    const int best = order[0], worst = order[3], second = order[2];
    if (std::abs(fx[worst] - fx[best]) <= 1e-12 * std::abs(fx[best]) && (x[worst] - x[best]).norm() < 1e-6) break;
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (int i = 0; i < 3; ++i) centroid += x[order[i]] / 3.0;
    const Eigen::Vector3d reflected = centroid + (centroid - x[worst]);
    const double fr = f(reflected);
    if (fr < fx[best]) {
      const Eigen::Vector3d expanded = centroid + 2.0 * (centroid - x[worst]);
      const double fe = f(expanded);
      x[worst] = fe < fr ? expanded : reflected;
      fx[worst] = std::min(fe, fr);
    } else if (fr < fx[second]) {
      x[worst] = reflected;
      fx[worst] = fr;
    } else {
      const Eigen::Vector3d contracted = centroid + 0.5 * (x[worst] - centroid);
      const double fc = f(contracted);
      if (fc < fx[worst]) {
        x[worst] = contracted;
        fx[worst] = fc;
      } else {  // shrink towards the best
        for (int i = 0; i < 4; ++i) {
          if (i == best) continue;
          x[i] = x[best] + 0.5 * (x[i] - x[best]);
          fx[i] = f(x[i]);
        }
      }
    }
  }
  return x[static_cast<std::size_t>(std::min_element(fx.begin(), fx.end()) - fx.begin())];
}

Eigen::Vector3d bestPosition(const Rows& rows, const std::vector<Eigen::Vector3d>& starts) {
  const auto cost = [&rows](const Eigen::Vector3d& x) { return solveAt(rows, x).cost; };
  Eigen::Vector3d best = starts.front();
  double best_cost = std::numeric_limits<double>::infinity();
  for (const auto& start : starts) {
    const Eigen::Vector3d x = nelderMead(cost, start, 0.02, 400);
    const double c = cost(x);
    if (c < best_cost) {
      best_cost = c;
      best = x;
    }
  }
  return best;
}

}  // namespace

bool explainsTheResidual(const DipoleFit& fit) {
  const double before = fit.residual_rms_before_uT.value, after = fit.residual_rms_after_uT.value;
  return std::isfinite(after) && after * after <= 0.5 * before * before;
}

Eigen::Vector3d dipoleField(const Eigen::Vector3d& position_W, const Eigen::Vector3d& moment_W, const Eigen::Vector3d& p_W) {
  return dipoleMatrix(p_W - position_W) * moment_W;
}

DipoleFit fitDipole(std::span<const Eigen::Vector3d> residual_W, std::span<const Eigen::Vector3d> p_W, int blocks) {
  Rows rows;
  for (std::size_t k = 0; k < residual_W.size(); ++k) {
    if (residual_W[k].allFinite() && p_W[k].allFinite()) {
      rows.r.push_back(residual_W[k]);
      rows.p.push_back(p_W[k]);
    }
  }
  if (rows.r.size() < 50) {
    throw std::invalid_argument("only " + std::to_string(rows.r.size()) + " rows with a residual field and a position");
  }
  // the search on at most kSearchRows rows evenly spread in time (the field changes with the
  // motion, far slower than the readings come): the cost of the fit independent of the log's length
  const Rows all = rows;
  if (rows.r.size() > kSearchRows) {
    const std::size_t stride = (rows.r.size() + kSearchRows - 1) / kSearchRows;
    Rows thinned;
    for (std::size_t k = 0; k < rows.r.size(); k += stride) {
      thinned.r.push_back(rows.r[k]);
      thinned.p.push_back(rows.p[k]);
    }
    rows = std::move(thinned);
  }
  // starts: around the sensor position where the residual is largest, on all sides
  std::size_t peak = 0;
  for (std::size_t k = 0; k < rows.r.size(); ++k) {
    if (rows.r[k].norm() > rows.r[peak].norm()) peak = k;
  }
  std::vector<Eigen::Vector3d> starts;
  for (double distance : {0.05, 0.15}) {
    for (int axis = 0; axis < 3; ++axis) {
      for (double sign : {-1.0, 1.0}) starts.push_back(rows.p[peak] + sign * distance * Eigen::Vector3d::Unit(axis));
    }
  }
  DipoleFit out;
  out.rows = all.r.size();
  out.position_W_m = bestPosition(rows, starts);
  const Linear linear = solveAt(all, out.position_W_m);
  out.moment_W_Am2 = linear.moment;
  out.offset_W_uT = linear.offset;
  double before = 0.0, after = 0.0, closest = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < all.r.size(); ++k) {
    before += all.r[k].squaredNorm();
    after += (all.r[k] - dipoleField(out.position_W_m, out.moment_W_Am2, all.p[k]) - out.offset_W_uT).squaredNorm();
    closest = std::min(closest, (all.p[k] - out.position_W_m).norm());
  }
  const double n = static_cast<double>(all.r.size());
  out.residual_rms_before_uT = {std::sqrt(before / n), 0.0, all.r.size()};
  out.residual_rms_after_uT = {std::sqrt(after / n), 0.0, all.r.size()};
  out.closest_distance_m = {closest, 0.0, all.r.size()};

  // jackknife: refit without each block, started from the full fit
  std::vector<Eigen::Vector3d> positions, moments;
  const auto nb = static_cast<std::size_t>(blocks);
  for (std::size_t b = 0; b < nb; ++b) {
    Rows rest;
    for (std::size_t k = 0; k < rows.r.size(); ++k) {
      if (k * nb / rows.r.size() == b) continue;
      rest.r.push_back(rows.r[k]);
      rest.p.push_back(rows.p[k]);
    }
    positions.push_back(bestPosition(rest, {out.position_W_m}));
    moments.push_back(solveAt(rest, positions.back()).moment);
  }
  const double factor = static_cast<double>(nb - 1) / static_cast<double>(nb);
  for (int i = 0; i < 3; ++i) {
    double mp = 0.0, mm = 0.0, vp = 0.0, vm = 0.0;
    for (std::size_t b = 0; b < nb; ++b) {
      mp += positions[b][i] / static_cast<double>(nb);
      mm += moments[b][i] / static_cast<double>(nb);
    }
    for (std::size_t b = 0; b < nb; ++b) {
      vp += std::pow(positions[b][i] - mp, 2);
      vm += std::pow(moments[b][i] - mm, 2);
    }
    out.position_m[i] = {out.position_W_m[i], std::sqrt(factor * vp), all.r.size()};
    out.moment_Am2[i] = {out.moment_W_Am2[i], std::sqrt(factor * vm), all.r.size()};
  }
  return out;
}

}  // namespace imubench::twin

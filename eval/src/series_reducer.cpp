#include "imubench/eval/series_reducer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "imubench/core/params.hpp"
#include "imubench/eval/attitude_error.hpp"

namespace imubench::eval {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

MinMaxPieces::MinMaxPieces(double x_min, double x_max, int columns, bool hold_whole_pieces)
    : x_min_(x_min), scale_(columns / (x_max - x_min)), hold_whole_pieces_(hold_whole_pieces) {
  // an empty range has no columns (and its scale no finite column): only whole pieces are held then
  const bool ranged = x_max > x_min;
  lowest_column_ = ranged ? column(x_min) : 0;
  highest_column_ = ranged ? column(x_max) : 0;
  hold_whole_pieces_ = hold_whole_pieces || !ranged;
}

long long MinMaxPieces::column(double v) const { return static_cast<long long>(std::floor((v - x_min_) * scale_)); }

bool MinMaxPieces::couldStayWhole() const {
  if (hold_whole_pieces_) return true;
  // the piece's last column lies in the range or in the columns it reached so far
  const long long lo = std::min(lowest_column_, min_column_), hi = std::max(highest_column_, max_column_);
  const auto reach = static_cast<std::size_t>(std::max(hi - first_column_, first_column_ - lo));
  return count_ <= 4 * (reach + 1);
}

void MinMaxPieces::add(double x, double y) {
  if (!std::isfinite(x) || !std::isfinite(y)) {
    if (count_ > 0) endPiece();
    return;
  }
  const long long c = column(x);
  const Point p{x, y, count_};
  if (count_ == 0) {
    first_column_ = min_column_ = max_column_ = bucket_column_ = c;
    holding_raw_ = true;
    first_ = lo_ = hi_ = p;
  } else if (c != bucket_column_) {
    min_column_ = std::min(min_column_, c);
    max_column_ = std::max(max_column_, c);
    appendBucket(reduced_x_, reduced_y_);
    bucket_column_ = c;
    first_ = lo_ = hi_ = p;
  } else {
    // strict: the first of equal extremes is kept
    if (y < lo_.y) lo_ = p;
    if (y > hi_.y) hi_ = p;
  }
  last_ = p;
  ++count_;
  if (!holding_raw_) return;
  raw_x_.push_back(x);
  raw_y_.push_back(y);
  if (!couldStayWhole()) {
    holding_raw_ = false;
    raw_x_.clear();
    raw_y_.clear();
  }
}

void MinMaxPieces::appendBucket(std::vector<double>& x, std::vector<double>& y) const {
  const bool lo_first = lo_.index <= hi_.index;
  const std::array<const Point*, 4> keep{&first_, lo_first ? &lo_ : &hi_, lo_first ? &hi_ : &lo_, &last_};
  for (std::size_t k = 0; k < keep.size(); ++k) {
    if (k > 0 && keep[k]->index == keep[k - 1]->index) continue;
    x.push_back(keep[k]->x);
    y.push_back(keep[k]->y);
  }
}

PolylineRun MinMaxPieces::openPiece() const {
  PolylineRun run;
  // few samples per column of the piece's own span (a wrapped angle breaks into many short but
  // dense pieces): every sample is drawn
  const auto spanned = static_cast<std::size_t>(std::llabs(bucket_column_ - first_column_)) + 1;
  if (holding_raw_ && count_ <= 4 * spanned) {
    run.x = raw_x_;
    run.y = raw_y_;
    return run;
  }
  run.reduced = true;
  run.x = reduced_x_;
  run.y = reduced_y_;
  appendBucket(run.x, run.y);
  return run;
}

void MinMaxPieces::endPiece() {
  done_.push_back(openPiece());
  count_ = 0;
  raw_x_.clear();
  raw_y_.clear();
  reduced_x_.clear();
  reduced_y_.clear();
}

std::vector<PolylineRun> MinMaxPieces::runs() const {
  std::vector<PolylineRun> out = done_;
  if (count_ > 0) out.push_back(openPiece());
  return out;
}

std::size_t MinMaxPieces::pointsHeld() const {
  std::size_t n = raw_x_.size() + reduced_x_.size() + (count_ > 0 ? 4 : 0);
  for (const PolylineRun& run : done_) n += run.x.size();
  return n;
}

SeriesReducer::SeriesReducer(double x_min, double x_max, int columns)
    : columns_(columns), ranged_(x_max > x_min), pieces_(x_min, x_max, columns, false) {}

bool SeriesReducer::reduces() const { return ranged_ && count_ > 4 * static_cast<std::size_t>(columns_); }

void SeriesReducer::add(double x, double y) {
  ++count_;
  if (!reduces()) {
    raw_x_.push_back(x);
    raw_y_.push_back(y);
    return;
  }
  // the pieces start when the series grows too long to be left as it is, so a short one costs a copy
  if (!raw_x_.empty()) {
    for (std::size_t i = 0; i < raw_x_.size(); ++i) pieces_.add(raw_x_[i], raw_y_[i]);
    raw_x_ = {};
    raw_y_ = {};
  }
  pieces_.add(x, y);
}

std::size_t SeriesReducer::count() const { return count_; }

std::size_t SeriesReducer::pointsHeld() const { return raw_x_.size() + pieces_.pointsHeld(); }

Series SeriesReducer::result() const {
  Series s;
  if (!reduces()) {
    s.x = raw_x_;
    s.y = raw_y_;
    return s;
  }
  for (const PolylineRun& run : pieces_.runs()) {
    if (!s.x.empty()) {
      s.x.push_back(0.5 * (s.x.back() + run.x.front()));
      s.y.push_back(kNaN);
    }
    s.x.insert(s.x.end(), run.x.begin(), run.x.end());
    s.y.insert(s.y.end(), run.y.begin(), run.y.end());
  }
  return s;
}

EulerReducer::EulerReducer(double x_min, double x_max)
    : axes_{SeriesReducer(x_min, x_max), SeriesReducer(x_min, x_max), SeriesReducer(x_min, x_max)} {}

void EulerReducer::add(double t_s, const Eigen::Quaterniond& q_WB) {
  const Eigen::Vector3d deg = eulerZyxRad(q_WB) * kRadToDeg;
  for (Eigen::Index k = 0; k < 3; ++k) {
    SeriesReducer& axis = axes_[static_cast<std::size_t>(k)];
    // a NaN between neighbours more than half a turn apart, so a wrapped angle is not joined across
    if (any_ && std::abs(deg[k] - last_deg_[k]) > 180.0) axis.add(0.5 * (t_s + last_t_s_), kNaN);
    axis.add(t_s, deg[k]);
  }
  last_t_s_ = t_s;
  last_deg_ = deg;
  any_ = true;
}

std::array<Series, 3> EulerReducer::result() const {
  return {axes_[0].result(), axes_[1].result(), axes_[2].result()};
}

std::size_t EulerReducer::pointsHeld() const {
  return axes_[0].pointsHeld() + axes_[1].pointsHeld() + axes_[2].pointsHeld();
}

}  // namespace imubench::eval

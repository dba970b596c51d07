#pragma once
// Line series reduced for plotting as they arrive, sample by sample: a day-long run's figures
// without the run's samples in memory. The same code reduces a whole series (decimateMinMax,
// decimateForPlot, eulerSeries), so the online and the whole-series reductions cannot differ.

#include <Eigen/Geometry>
#include <array>
#include <cstddef>
#include <vector>

#include "imubench/eval/plot.hpp"

namespace imubench::eval {

/// The pieces decimateMinMax() cuts a series into and reduces, built sample by sample. A piece's
/// per-column buckets are kept as it goes; its raw samples only while it could still be kept whole.
class MinMaxPieces {
 public:
  /// hold_whole_pieces: hold a piece's raw samples to its end, exact for any x in any order;
  /// otherwise only while the piece could still be sparse with its further x in [x_min, x_max]
  /// (or in the columns its x reached so far), which bounds what is held to about 4 * (columns + 1).
  MinMaxPieces(double x_min, double x_max, int columns, bool hold_whole_pieces);
  void add(double x, double y);
  /// The pieces so far, the open one ended here.
  std::vector<PolylineRun> runs() const;
  /// Points stored: finished pieces, the open piece's buckets and its raw samples.
  std::size_t pointsHeld() const;

 private:
  struct Point {
    double x = 0.0, y = 0.0;
    std::size_t index = 0;  // within the piece
  };
  long long column(double v) const;
  bool couldStayWhole() const;
  void appendBucket(std::vector<double>& x, std::vector<double>& y) const;  // the open bucket's kept samples
  void endPiece();
  PolylineRun openPiece() const;

  double x_min_, scale_;
  long long lowest_column_, highest_column_;  // of x_min and x_max
  bool hold_whole_pieces_;
  std::vector<PolylineRun> done_;
  // the open piece
  std::size_t count_ = 0;
  long long first_column_ = 0, min_column_ = 0, max_column_ = 0;
  bool holding_raw_ = false;
  std::vector<double> raw_x_, raw_y_;
  std::vector<double> reduced_x_, reduced_y_;  // its closed buckets
  // the open bucket: consecutive samples in one column
  long long bucket_column_ = 0;
  Point first_, lo_, hi_, last_;
};

/// A line series reduced as it arrives: bit-identical to decimateForPlot() of the whole series when the
/// given [x_min, x_max] is the extent of the series' finite (x, y) points; bounded memory (at most
/// 12 * (columns + 1) points when its x lie in the range). Other ranges: decimateMinMax() over them,
/// joined, exact for x below x_min but not for a piece that x beyond x_max would make sparse again
/// (its raw samples are gone by then). With !(x_max > x_min) the series is kept whole.
class SeriesReducer {
 public:
  SeriesReducer(double x_min, double x_max, int columns = kKeptColumns);
  void add(double x, double y);  // in order; x ascending
  std::size_t count() const;     // samples added
  /// Points stored now (the memory the reducer holds, in (x, y) pairs).
  std::size_t pointsHeld() const;
  /// x, y as decimateForPlot would leave them (name and style left default); may be called once at the end.
  Series result() const;

 private:
  bool reduces() const;

  int columns_;
  bool ranged_;  // x_max > x_min
  std::size_t count_ = 0;
  std::vector<double> raw_x_, raw_y_;  // the whole series, while it is to be left as it is
  MinMaxPieces pieces_;
};

/// Euler angles of a quaternion stream, reduced online: result() bit-identical to eulerSeries() of the
/// whole stream when [x_min, x_max] is the extent of its finite points.
class EulerReducer {
 public:
  EulerReducer(double x_min, double x_max);
  void add(double t_s, const Eigen::Quaterniond& q_WB);
  /// Roll, pitch and yaw (deg) as eulerSeries() gives them.
  std::array<Series, 3> result() const;
  std::size_t pointsHeld() const;

 private:
  std::array<SeriesReducer, 3> axes_;
  double last_t_s_ = 0.0;
  Eigen::Vector3d last_deg_ = Eigen::Vector3d::Zero();
  bool any_ = false;
};

}  // namespace imubench::eval

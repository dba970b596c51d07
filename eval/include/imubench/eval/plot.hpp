#pragma once
// A small plot unit for the PNG report (line plots, and grouped bar charts for tables of
// figures). Line plots: panels stacked vertically over a shared x axis,
// each with ticks, numbers, axis labels, grid and a legend to its right. OpenCV draws it
// (Hershey fonts, anti-aliased lines) but stays out of this header. Text must be ASCII
// ("deg", "uT"). Long series are reduced to min/max per pixel column so spikes stay visible;
// a non-finite sample breaks the line. Either axis may be logarithmic: it plots log10 of the
// data, labelled with the data values at decades, and a non-positive value breaks the line.

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace imubench::eval {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
  bool operator==(const Rgb&) const = default;
};

/// Colour of the i-th series of a panel: ten distinct colours, cycled.
Rgb seriesColor(std::size_t index);

enum class SeriesStyle { kLine, kMarkers, kLineAndMarkers };

struct Series {
  std::string name;           ///< legend entry; empty: not listed
  std::vector<double> x, y;   ///< equal length (the shorter one rules); non-finite values break the line
  SeriesStyle style = SeriesStyle::kLine;
  std::optional<Rgb> color;   ///< default: seriesColor(index of the series in its panel)
  int line_width_px = 2;      ///< line thickness (px)
  int marker_radius_px = 4;   ///< marker radius (px): 4 draws 8 px wide markers, 1 a point-cloud dot
};

/// A vertical line across the panels at x (e.g. an event), with an optional label at its top.
struct VerticalLine {
  double x = 0.0;
  std::string label;
  Rgb color{90, 90, 90};
};

struct Panel {
  std::string title;          ///< drawn above the plot area; may be empty
  std::string y_label;        ///< quantity and unit, e.g. "yaw (deg)"
  std::vector<Series> series;
  std::optional<double> y_min, y_max;  ///< fixed y range; default: the data range plus 5 %
  double min_y_span = 0.0;    ///< the automatic y range spans at least this (y units; decades if y_log), so noise is not blown up
  bool y_log = false;         ///< logarithmic y axis
};

struct Figure {
  std::string title;
  std::string x_label;        ///< shared x axis, quantity and unit, e.g. "time (s)"
  std::vector<Panel> panels;  ///< stacked top to bottom
  std::optional<double> x_min, x_max;  ///< fixed x range; default: the data range
  bool x_log = false;         ///< logarithmic x axis
  std::vector<VerticalLine> v_lines;  ///< across every panel, under the series; outside the x range: not drawn
  int width_px = 1200;        ///< image width (px)
  int panel_height_px = 340;  ///< height of each panel including its tick labels (px)
};

/// Draws the figure and writes it as PNG. The file is written beside path and renamed into place,
/// so a failure leaves no partial file. Returns false and, if error is given, why; never throws.
bool writePlotPng(const Figure& figure, const std::string& path, std::string* error = nullptr);

/// Figures side by side: cells[i] drawn as by writePlotPng (each with its own axes, its own size)
/// at row i / columns, column i % columns, under one title. Cells of a row should share a height.
/// Same failure behaviour as writePlotPng.
bool writeFigureGridPng(std::span<const Figure> cells, int columns, const std::string& title,
                        const std::string& path, std::string* error = nullptr);

/// One panel of a grouped bar chart: values[s][g] is the bar of series s in group g (NaN: no bar).
struct BarPanel {
  std::string y_label;                     ///< quantity and unit, e.g. "total RMSE (deg)"
  std::vector<std::vector<double>> values;  ///< [series][group]
  /// The top of the y axis; a taller bar is drawn to the top with its value written above it.
  /// Default: the tallest bar plus 5 %.
  std::optional<double> y_max;
};

/// A grouped bar chart (e.g. an RMSE per trial, one bar per estimator), panels stacked over shared
/// groups; the group names are written upright under the last panel, the series in the legend.
struct BarChart {
  std::string title;
  std::vector<std::string> groups;  ///< x categories, left to right
  std::vector<std::string> series;  ///< legend entries, one colour each (seriesColor)
  std::vector<BarPanel> panels;
  int width_px = 1400;
  int panel_height_px = 320;
};

/// Draws the chart and writes it as PNG, with writePlotPng's failure behaviour.
bool writeBarChartPng(const BarChart& chart, const std::string& path, std::string* error = nullptr);

/// One unbroken piece of a series, ready to draw.
struct PolylineRun {
  std::vector<double> x, y;
  bool reduced = false;  ///< dense: reduced to first, min, max and last per column
};

/// Splits (x, y) at non-finite samples; within each piece, consecutive samples that fall in the same
/// of `columns` equal columns of [x_min, x_max] are reduced to the first, the minimum, the maximum
/// and the last of them, in sample order (marked reduced). A piece with at most 4 samples per
/// column of its own x span is kept whole.
std::vector<PolylineRun> decimateMinMax(std::span<const double> x, std::span<const double> y, double x_min,
                                        double x_max, int columns);

/// Columns a long line series keeps (decimateForPlot): about four per pixel of a 1200 px figure's
/// plot area, so its drawing changes by at most one of these columns' worth of x.
inline constexpr int kKeptColumns = 4096;

/// Reduces a line series (not markers) to decimateMinMax over kKeptColumns columns of its own x
/// range, the pieces joined again by NaN breaks: a figure built from it holds a few thousand
/// points whatever the run's length. x must be ascending; a short series is left as it is.
/// SeriesReducer (series_reducer.hpp) does the same sample by sample.
/// decimateForPlot() of a line series through (x, y_scale * y) (the shorter rules), read in place:
/// a long series is never copied whole, nor scaled into a copy.
Series reducedLine(std::span<const double> x, std::span<const double> y, double y_scale = 1.0);
void decimateForPlot(Series& series);

}  // namespace imubench::eval

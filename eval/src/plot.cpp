#include "imubench/eval/plot.hpp"
#include "imubench/eval/series_reducer.hpp"

#include "png_file.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <functional>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace imubench::eval {
namespace {

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kTickScale = 0.45, kLabelScale = 0.55, kTitleScale = 0.75;
constexpr int kTitleHeight = 44, kXLabelHeight = 40, kMinLeftMargin = 96, kYLabelBand = 34;
constexpr int kPanelTitleHeight = 28, kPanelTopPad = 12, kPanelBottomPad = 30;
constexpr int kLegendGap = 16, kLegendSwatch = 26, kLegendRow = 22;
constexpr int kShift = 3;  // sub-pixel bits for anti-aliased lines
const cv::Scalar kWhite(255, 255, 255), kBlack(0, 0, 0), kGrid(226, 226, 226), kText(30, 30, 30);

cv::Scalar bgr(const Rgb& c) { return cv::Scalar(c.b, c.g, c.r); }

struct Interval {
  double lo = 0.0, hi = 1.0;
};

/// Grows r to the finite values of v; `any` tells whether r holds data yet.
void extend(Interval& r, bool& any, std::span<const double> v) {
  for (double x : v) {
    if (!std::isfinite(x)) continue;
    if (!any) r = {x, x};
    r.lo = std::min(r.lo, x);
    r.hi = std::max(r.hi, x);
    any = true;
  }
}

/// A non-empty interval at least min_span wide: a flat range is widened, so a constant series
/// sits mid-panel, and a span at rounding level counts as flat.
Interval widened(Interval r, double pad_fraction, double min_span = 0.0) {
  const double magnitude = std::max({1.0, std::abs(r.lo), std::abs(r.hi)});
  if (!(r.hi - r.lo > 1e-9 * magnitude)) {
    const double mid = 0.5 * (r.lo + r.hi);
    const double half = mid == 0.0 ? 1.0 : 0.1 * std::abs(mid);
    r = {mid - half, mid + half};
  }
  const double pad = pad_fraction * (r.hi - r.lo);
  r = {r.lo - pad, r.hi + pad};
  if (r.hi - r.lo < min_span) {
    const double mid = 0.5 * (r.lo + r.hi);
    r = {mid - 0.5 * min_span, mid + 0.5 * min_span};
  }
  return r;
}

/// Tick step 1, 2 or 5 times a power of ten, giving about `target` ticks over the span.
double niceStep(double span, int target) {
  const double raw = span / target;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / mag;
  return (f < 1.5 ? 1.0 : f < 3.5 ? 2.0 : f < 7.5 ? 5.0 : 10.0) * mag;
}

std::vector<double> ticks(const Interval& r, double step) {
  std::vector<double> out;
  const double first = std::ceil(r.lo / step - 1e-9);
  for (double k = first; k * step <= r.hi + 1e-9 * step && k < first + 100.0; k += 1.0) out.push_back(k * step);
  return out;
}

std::string tickLabel(double v, double step) {
  const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  if (std::abs(v) < 0.5 * step * 1e-6) v = 0.0;  // no "-0"
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

/// One tick of an axis: its position in plotted units and its label.
struct Tick {
  double at = 0.0;
  std::string label;
};

/// The value of a log axis position, e.g. "0.01" or "1e+06".
std::string logTickLabel(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", std::pow(10.0, v));
  return buf;
}

/// About `target` ticks over r. A log axis (r in decades) is ticked at whole decades, or at
/// 1, 2 and 5 times them when fewer than two decades are in range.
std::vector<Tick> axisTicks(const Interval& r, int target, bool log) {
  std::vector<Tick> out;
  if (!log) {
    const double step = niceStep(r.hi - r.lo, target);
    for (double v : ticks(r, step)) out.push_back({v, tickLabel(v, step)});
    return out;
  }
  for (double v : ticks(r, std::max(1.0, std::round(niceStep(r.hi - r.lo, target))))) out.push_back({v, logTickLabel(v)});
  if (out.size() >= 2) return out;
  out.clear();
  for (double decade = std::floor(r.lo); decade <= r.hi; decade += 1.0)
    for (double mantissa : {1.0, 2.0, 5.0}) {
      const double v = decade + std::log10(mantissa);
      if (v >= r.lo - 1e-9 && v <= r.hi + 1e-9) out.push_back({v, logTickLabel(v)});
    }
  return out;
}

/// The figure in plotted units: log10 of the data (and of fixed ranges) on log axes.
Figure plottedUnits(Figure f) {
  auto toLog = [](std::vector<double>& v) {
    for (double& x : v) x = std::log10(x);  // x <= 0 gives -inf or NaN: a break in the line
  };
  auto toLogOptional = [](std::optional<double>& v) {
    if (v) v = std::log10(*v);
  };
  if (f.x_log) {
    toLogOptional(f.x_min);
    toLogOptional(f.x_max);
  }
  for (Panel& p : f.panels) {
    if (p.y_log) {
      toLogOptional(p.y_min);
      toLogOptional(p.y_max);
    }
    for (Series& s : p.series) {
      if (f.x_log) toLog(s.x);
      if (p.y_log) toLog(s.y);
    }
  }
  return f;
}

cv::Size textSize(const std::string& s, double scale, int thickness = 1) {
  int baseline = 0;
  return cv::getTextSize(s, kFont, scale, thickness, &baseline);
}

void text(cv::Mat& img, const std::string& s, cv::Point bottom_left, double scale, int thickness = 1,
          const cv::Scalar& color = kText) {
  cv::putText(img, s, bottom_left, kFont, scale, color, thickness, cv::LINE_AA);
}

/// Text rotated 90 deg counter-clockwise (reads bottom to top), centred on `center`.
void verticalText(cv::Mat& img, const std::string& s, cv::Point center, double scale) {
  int baseline = 0;
  const cv::Size sz = cv::getTextSize(s, kFont, scale, 1, &baseline);
  cv::Mat mask(sz.height + baseline + 4, sz.width + 4, CV_8UC1, cv::Scalar(0));
  cv::putText(mask, s, cv::Point(2, sz.height + 2), kFont, scale, cv::Scalar(255), 1, cv::LINE_AA);
  cv::rotate(mask, mask, cv::ROTATE_90_COUNTERCLOCKWISE);
  const cv::Rect dst(center.x - mask.cols / 2, center.y - mask.rows / 2, mask.cols, mask.rows);
  const cv::Rect clipped = dst & cv::Rect(0, 0, img.cols, img.rows);
  for (int r = clipped.y; r < clipped.y + clipped.height; ++r)
    for (int c = clipped.x; c < clipped.x + clipped.width; ++c) {
      const double a = mask.at<std::uint8_t>(r - dst.y, c - dst.x) / 255.0;
      cv::Vec3b& px = img.at<cv::Vec3b>(r, c);
      for (int k = 0; k < 3; ++k)
        px[k] = cv::saturate_cast<std::uint8_t>((1.0 - a) * px[k] + a * kText[k]);
    }
}

/// Pixel position within the plot area, clamped far outside so int conversion cannot overflow.
struct Mapping {
  Interval x, y;
  cv::Rect area;
  cv::Point2d toPixel(double vx, double vy) const {
    const double px = (vx - x.lo) / (x.hi - x.lo) * (area.width - 1);
    const double py = (area.height - 1) - (vy - y.lo) / (y.hi - y.lo) * (area.height - 1);
    return {std::clamp(px, -1e5, 1e5), std::clamp(py, -1e5, 1e5)};
  }
  cv::Point fixed(double vx, double vy) const {
    const cv::Point2d p = toPixel(vx, vy) * static_cast<double>(1 << kShift);
    return {cvRound(p.x), cvRound(p.y)};
  }
};

/// Fills the pixels [x0, x1] x [y0, y1] of img (corners included, clipped to it) with colour: the
/// pixels cv::rectangle(FILLED, LINE_8) covers, without its set-up of a polygon fill per call,
/// which was 0.36 G instructions for the bars of the default run (callgrind).
void fillBox(cv::Mat& img, int x0, int y0, int x1, int y1, const cv::Scalar& color) {
  const cv::Vec3b bgr_u8(cv::saturate_cast<std::uint8_t>(color[0]), cv::saturate_cast<std::uint8_t>(color[1]),
                         cv::saturate_cast<std::uint8_t>(color[2]));
  x0 = std::max(x0, 0);
  y0 = std::max(y0, 0);
  x1 = std::min(x1, img.cols - 1);
  y1 = std::min(y1, img.rows - 1);
  for (int r = y0; r <= y1; ++r) {
    cv::Vec3b* row = img.ptr<cv::Vec3b>(r);
    std::fill(row + x0, row + std::max(x0, x1 + 1), bgr_u8);
  }
}

/// [decision] A dense piece (many samples per pixel column) as one filled bar per pixel column,
/// from its lowest to its highest sample and reaching back to the previous column's last one so
/// that the bars join: the pixels its polyline would cover, without anti-aliasing (a thick line one
/// pixel wider, as it looks anti-aliased). A thick
/// anti-aliased polyline fills a polygon and round joins per segment, three segments a column:
/// 2.7 G instructions of the default run's 24 G, nearly all of it on dense pieces (callgrind).
void drawColumnBars(cv::Mat& area_img, const Mapping& map, const PolylineRun& run, const cv::Scalar& color,
                    int line_width_px) {
  const int width_px = line_width_px > 1 ? line_width_px + 1 : 1;
  double last_py = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t i = 0; i < run.x.size();) {
    const int column = cvRound(map.toPixel(run.x[i], run.y[i]).x);
    double lo = last_py, hi = last_py;  // NaN for the first column: min/max below skip it
    for (; i < run.x.size(); ++i) {
      const cv::Point2d p = map.toPixel(run.x[i], run.y[i]);
      if (cvRound(p.x) != column) break;
      lo = std::fmin(lo, p.y);
      hi = std::fmax(hi, p.y);
      last_py = p.y;
    }
    fillBox(area_img, column - (width_px - 1) / 2, cvRound(lo) - (width_px - 1) / 2, column + width_px / 2,
            cvRound(hi) + width_px / 2, color);
  }
}

void drawSeries(cv::Mat& area_img, const Mapping& map, const Series& s, const cv::Scalar& color) {
  const std::size_t n = std::min(s.x.size(), s.y.size());
  const std::span<const double> x(s.x.data(), n), y(s.y.data(), n);
  if (s.style != SeriesStyle::kMarkers) {
    for (const PolylineRun& run : decimateMinMax(x, y, map.x.lo, map.x.hi, map.area.width)) {
      if (run.reduced) {
        drawColumnBars(area_img, map, run, color, std::max(1, s.line_width_px));
        continue;
      }
      std::vector<cv::Point> pts;
      pts.reserve(run.x.size());
      for (std::size_t i = 0; i < run.x.size(); ++i) pts.push_back(map.fixed(run.x[i], run.y[i]));
      if (pts.size() == 1) pts.push_back(pts.front());
      cv::polylines(area_img, pts, false, color, std::max(1, s.line_width_px), cv::LINE_AA, kShift);
    }
  }
  if (s.style != SeriesStyle::kLine) {
    for (std::size_t i = 0; i < n; ++i)
      if (std::isfinite(x[i]) && std::isfinite(y[i]))
        cv::circle(area_img, map.fixed(x[i], y[i]), std::max(1, s.marker_radius_px) << kShift, color, cv::FILLED,
                   cv::LINE_AA, kShift);
  }
}

cv::Scalar colorOf(const Series& s, std::size_t index) { return bgr(s.color ? *s.color : seriesColor(index)); }

int legendWidth(const Figure& f) {
  int w = 0;
  for (const Panel& p : f.panels)
    for (const Series& s : p.series)
      if (!s.name.empty()) w = std::max(w, kLegendSwatch + 8 + textSize(s.name, kTickScale).width);
  return w;
}

void drawLegend(cv::Mat& img, const Panel& p, cv::Point top_left) {
  int row = 0;
  for (std::size_t i = 0; i < p.series.size(); ++i) {
    const Series& s = p.series[i];
    if (s.name.empty()) continue;
    const cv::Scalar color = colorOf(s, i);
    const int y = top_left.y + row * kLegendRow + kLegendRow / 2;
    // a solid, non-blended swatch: the exact series colour (tests look for it)
    if (s.style != SeriesStyle::kMarkers)
      cv::rectangle(img, cv::Rect(top_left.x, y - 2, kLegendSwatch, 5), color, cv::FILLED, cv::LINE_8);
    if (s.style != SeriesStyle::kLine)
      cv::circle(img, cv::Point(top_left.x + kLegendSwatch / 2, y), 5, color, cv::FILLED, cv::LINE_8);
    text(img, s.name, cv::Point(top_left.x + kLegendSwatch + 8, y + 5), kTickScale);
    ++row;
  }
}

/// The y range of a panel and its ticks.
struct YAxis {
  Interval range;
  std::vector<Tick> ticks;
};

YAxis yAxis(const Panel& p) {
  Interval yr;
  bool any = false;
  for (const Series& s : p.series) extend(yr, any, s.y);
  yr = widened(any ? yr : Interval{0.0, 1.0}, 0.05, p.min_y_span);
  if (p.y_min) yr.lo = *p.y_min;
  if (p.y_max) yr.hi = *p.y_max;
  if (!(yr.hi > yr.lo)) yr = widened({yr.lo, yr.lo}, 0.0);
  return {yr, axisTicks(yr, 6, p.y_log)};
}

/// Left margin: the widest y tick label plus room for the vertical axis label.
int leftMargin(const std::vector<YAxis>& axes) {
  int widest = 0;
  for (const YAxis& a : axes)
    for (const Tick& t : a.ticks) widest = std::max(widest, textSize(t.label, kTickScale).width);
  return std::max(kMinLeftMargin, widest + 9 + kYLabelBand);
}

/// Horizontal grid lines, tick marks and numbers of a y axis, left of map.area.
void drawYTicks(cv::Mat& img, const Mapping& map, const std::vector<Tick>& ticks) {
  const cv::Rect& area = map.area;
  for (const Tick& t : ticks) {
    const int py = area.y + cvRound(map.toPixel(0.0, t.at).y);
    cv::line(img, {area.x, py}, {area.x + area.width - 1, py}, kGrid, 1, cv::LINE_8);
    cv::line(img, {area.x - 5, py}, {area.x - 1, py}, kBlack, 1, cv::LINE_8);
    const cv::Size sz = textSize(t.label, kTickScale);
    text(img, t.label, {area.x - 9 - sz.width, py + sz.height / 2}, kTickScale);
  }
}

void drawPanel(cv::Mat& img, const Figure& f, const Panel& p, const Interval& xr, const YAxis& y_axis, int top,
               int left_margin, int right_margin, bool last) {
  const int area_top = top + (p.title.empty() ? kPanelTopPad : kPanelTitleHeight);
  const int area_bottom = top + f.panel_height_px - kPanelBottomPad;
  const cv::Rect area(left_margin, area_top, img.cols - left_margin - right_margin, area_bottom - area_top);
  const Interval& yr = y_axis.range;
  const Mapping map{xr, yr, area};

  // grid, ticks and numbers
  for (const Tick& t : axisTicks(xr, 10, f.x_log)) {
    const int px = area.x + cvRound(map.toPixel(t.at, 0.0).x);
    cv::line(img, {px, area.y}, {px, area.y + area.height - 1}, kGrid, 1, cv::LINE_8);
    cv::line(img, {px, area.y + area.height}, {px, area.y + area.height + 5}, kBlack, 1, cv::LINE_8);
    const cv::Size sz = textSize(t.label, kTickScale);
    text(img, t.label, {px - sz.width / 2, area.y + area.height + 9 + sz.height}, kTickScale);
  }
  drawYTicks(img, map, y_axis.ticks);

  cv::Mat area_img = img(area);
  for (const VerticalLine& v : f.v_lines) {
    if (!(v.x >= xr.lo && v.x <= xr.hi)) continue;
    const int px = cvRound(map.toPixel(v.x, 0.0).x);
    cv::line(area_img, {px, 0}, {px, area.height - 1}, bgr(v.color), 1, cv::LINE_8);
    if (!v.label.empty()) text(area_img, v.label, {px + 4, 16}, kTickScale, 1, bgr(v.color));
  }
  for (std::size_t i = 0; i < p.series.size(); ++i) drawSeries(area_img, map, p.series[i], colorOf(p.series[i], i));
  cv::rectangle(img, area, kBlack, 1, cv::LINE_8);

  if (!p.title.empty()) {
    const cv::Size sz = textSize(p.title, kLabelScale);
    text(img, p.title, {area.x + (area.width - sz.width) / 2, area.y - 8}, kLabelScale);
  }
  if (!p.y_label.empty()) verticalText(img, p.y_label, {kYLabelBand / 2, area.y + area.height / 2}, kLabelScale);
  drawLegend(img, p, {area.x + area.width + kLegendGap, area.y});
  if (last && !f.x_label.empty()) {
    const cv::Size sz = textSize(f.x_label, kLabelScale);
    text(img, f.x_label, {area.x + (area.width - sz.width) / 2, area_bottom + kPanelBottomPad + 24}, kLabelScale);
  }
}

cv::Mat render(const Figure& f) {
  const int panels = static_cast<int>(f.panels.size());
  cv::Mat img(kTitleHeight + panels * f.panel_height_px + kXLabelHeight, f.width_px, CV_8UC3, kWhite);

  Interval xr;
  bool any = false, markers = false;
  for (const Panel& p : f.panels)
    for (const Series& s : p.series) {
      extend(xr, any, s.x);
      markers = markers || s.style != SeriesStyle::kLine;
    }
  // markers at the ends would be cut in half by a tight range
  xr = widened(any ? xr : Interval{0.0, 1.0}, markers ? 0.02 : 0.0);
  if (f.x_min) xr.lo = *f.x_min;
  if (f.x_max) xr.hi = *f.x_max;
  if (!(xr.hi > xr.lo)) xr = widened({xr.lo, xr.lo}, 0.0);

  std::vector<YAxis> y_axes;
  for (const Panel& p : f.panels) y_axes.push_back(yAxis(p));
  const int left_margin = leftMargin(y_axes);
  const int legend = legendWidth(f);
  // very long legend names are clipped at the image edge rather than squeezing the plot away
  const int right_margin = legend > 0 ? std::min(legend + 2 * kLegendGap, f.width_px / 2) : 24;
  for (std::size_t i = 0; i < f.panels.size(); ++i)
    drawPanel(img, f, f.panels[i], xr, y_axes[i], kTitleHeight + static_cast<int>(i) * f.panel_height_px,
              left_margin, right_margin, i + 1 == f.panels.size());
  const cv::Size sz = textSize(f.title, kTitleScale, 2);
  text(img, f.title, {(img.cols - sz.width) / 2, 12 + sz.height}, kTitleScale, 2);
  return img;
}

bool fail(std::string* error, std::string message) {
  if (error) *error = std::move(message);
  return false;
}

}  // namespace

Rgb seriesColor(std::size_t index) {
  static constexpr std::array<Rgb, 10> kPalette{{{31, 119, 180},
                                                 {230, 110, 0},
                                                 {44, 160, 44},
                                                 {214, 39, 40},
                                                 {148, 103, 189},
                                                 {140, 86, 75},
                                                 {227, 119, 194},
                                                 {110, 110, 110},
                                                 {170, 170, 20},
                                                 {23, 170, 190}}};
  return kPalette[index % kPalette.size()];
}

std::vector<PolylineRun> decimateMinMax(std::span<const double> x, std::span<const double> y, double x_min,
                                        double x_max, int columns) {
  // each piece held whole to its end: any x, in any order (the renderer's x range may cut the data)
  MinMaxPieces pieces(x_min, x_max, columns, true);
  for (std::size_t i = 0; i < std::min(x.size(), y.size()); ++i) pieces.add(x[i], y[i]);
  return pieces.runs();
}

Series reducedLine(std::span<const double> x, std::span<const double> y, double y_scale) {
  const std::size_t n = std::min(x.size(), y.size());
  double x_min = std::numeric_limits<double>::infinity(), x_max = -x_min;
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i] * y_scale)) continue;
    x_min = std::min(x_min, x[i]);
    x_max = std::max(x_max, x[i]);
  }
  SeriesReducer reducer(x_min, x_max);
  for (std::size_t i = 0; i < n; ++i) reducer.add(x[i], y[i] * y_scale);
  return reducer.result();
}

void decimateForPlot(Series& series) {
  if (series.style == SeriesStyle::kMarkers) return;
  Series reduced = reducedLine(series.x, series.y);
  series.x = std::move(reduced.x);
  series.y = std::move(reduced.y);
}

namespace {

using detail::writePng;

std::string figureProblem(const Figure& figure) {
  if (figure.panels.empty()) return "the figure has no panel";
  if (figure.width_px < 300 || figure.panel_height_px < 120)
    return "the figure is too small (width >= 300 px, panel height >= 120 px)";
  return "";
}

}  // namespace

bool writePlotPng(const Figure& figure, const std::string& path, std::string* error) {
  if (const std::string problem = figureProblem(figure); !problem.empty())
    return fail(error, "plot '" + path + "': " + problem);
  return writePng([&] { return render(plottedUnits(figure)); }, path, error);
}

namespace {

/// Where a bar chart's panels go and how wide its margins are.
struct BarLayout {
  int left = 0, right = 0, labels_height = 0;
};

BarLayout barLayout(const BarChart& chart, const std::vector<YAxis>& axes) {
  BarLayout l;
  l.left = leftMargin(axes);
  int legend = 0;
  for (const std::string& name : chart.series) legend = std::max(legend, kLegendSwatch + 8 + textSize(name, kTickScale).width);
  l.right = legend > 0 ? std::min(legend + 2 * kLegendGap, chart.width_px / 3) : 24;
  for (const std::string& g : chart.groups) l.labels_height = std::max(l.labels_height, textSize(g, kTickScale).width);
  l.labels_height += 16;
  return l;
}

YAxis barAxis(const BarPanel& p) {
  double top = 0.0;
  for (const auto& series : p.values)
    for (double v : series)
      if (std::isfinite(v)) top = std::max(top, v);
  Interval r{0.0, p.y_max ? *p.y_max : (top > 0.0 ? 1.05 * top : 1.0)};
  if (!(r.hi > 0.0)) r.hi = 1.0;
  return {r, axisTicks(r, 6, false)};
}

void drawBarPanel(cv::Mat& img, const BarChart& chart, const BarPanel& p, const YAxis& axis, int top,
                  const BarLayout& layout, bool first) {
  const cv::Rect area(layout.left, top + kPanelTopPad, img.cols - layout.left - layout.right,
                      chart.panel_height_px - kPanelTopPad - kPanelBottomPad / 2);
  const Mapping map{{0.0, static_cast<double>(std::max<std::size_t>(chart.groups.size(), 1))}, axis.range, area};
  drawYTicks(img, map, axis.ticks);
  const std::size_t n_series = std::max<std::size_t>(p.values.size(), 1);
  for (std::size_t g = 0; g < chart.groups.size(); ++g) {
    if (g > 0) {  // a faint divider between groups
      const int px = area.x + cvRound(map.toPixel(static_cast<double>(g), 0.0).x);
      cv::line(img, {px, area.y}, {px, area.y + area.height - 1}, kGrid, 1, cv::LINE_8);
    }
    const double group_left = static_cast<double>(g) + 0.1, bar_width = 0.8 / static_cast<double>(n_series);
    for (std::size_t s = 0; s < p.values.size(); ++s) {
      if (g >= p.values[s].size() || !std::isfinite(p.values[s][g])) continue;
      const double v = p.values[s][g];
      const bool clipped = v > axis.range.hi;
      const double x0 = group_left + bar_width * static_cast<double>(s);
      const cv::Point2d a = map.toPixel(x0, std::min(v, axis.range.hi)), b = map.toPixel(x0 + bar_width, 0.0);
      const cv::Rect bar(area.x + cvRound(a.x), area.y + cvRound(a.y), std::max(1, cvRound(b.x - a.x) - 1),
                         std::max(1, cvRound(b.y - a.y)));
      cv::rectangle(img, bar, bgr(seriesColor(s)), cv::FILLED, cv::LINE_8);
      if (clipped) {
        const std::string label = tickLabel(v, v >= 10.0 ? 1.0 : 0.1);
        const cv::Size sz = textSize(label, kTickScale * 0.8);
        text(img, label, {bar.x + bar.width / 2 - sz.width / 2, area.y + sz.height + 3}, kTickScale * 0.8, 1, kWhite);
      }
    }
  }
  cv::rectangle(img, area, kBlack, 1, cv::LINE_8);
  if (!p.y_label.empty()) verticalText(img, p.y_label, {kYLabelBand / 2, area.y + area.height / 2}, kLabelScale);
  if (first) {
    Panel legend;
    for (const std::string& name : chart.series) {
      Series entry;
      entry.name = name;
      legend.series.push_back(std::move(entry));
    }
    drawLegend(img, legend, {area.x + area.width + kLegendGap, area.y});
  }
}

cv::Mat renderBars(const BarChart& chart) {
  std::vector<YAxis> axes;
  for (const BarPanel& p : chart.panels) axes.push_back(barAxis(p));
  const BarLayout layout = barLayout(chart, axes);
  const int panels = static_cast<int>(chart.panels.size());
  cv::Mat img(kTitleHeight + panels * chart.panel_height_px + layout.labels_height, chart.width_px, CV_8UC3, kWhite);
  for (int i = 0; i < panels; ++i) {
    drawBarPanel(img, chart, chart.panels[static_cast<std::size_t>(i)], axes[static_cast<std::size_t>(i)],
                 kTitleHeight + i * chart.panel_height_px, layout, i == 0);
  }
  // group names upright under the last panel, reading bottom to top, their tops at the axis
  const int area_width = img.cols - layout.left - layout.right;
  const int bottom = kTitleHeight + panels * chart.panel_height_px - kPanelBottomPad / 2;
  for (std::size_t g = 0; g < chart.groups.size(); ++g) {
    const int width = textSize(chart.groups[g], kTickScale).width;
    const int x = layout.left + static_cast<int>((static_cast<double>(g) + 0.5) * area_width /
                                                 static_cast<double>(chart.groups.size()));
    verticalText(img, chart.groups[g], {x, bottom + 8 + width / 2}, kTickScale);
  }
  const cv::Size sz = textSize(chart.title, kTitleScale, 2);
  text(img, chart.title, {(img.cols - sz.width) / 2, 12 + sz.height}, kTitleScale, 2);
  return img;
}

}  // namespace

bool writeBarChartPng(const BarChart& chart, const std::string& path, std::string* error) {
  if (chart.panels.empty() || chart.groups.empty()) return fail(error, "plot '" + path + "': the chart has no bars");
  if (chart.width_px < 300 || chart.panel_height_px < 120)
    return fail(error, "plot '" + path + "': the chart is too small (width >= 300 px, panel height >= 120 px)");
  return writePng([&] { return renderBars(chart); }, path, error);
}

bool writeFigureGridPng(std::span<const Figure> cells, int columns, const std::string& title, const std::string& path,
                        std::string* error) {
  if (cells.empty() || columns < 1) return fail(error, "plot '" + path + "': the grid has no cell");
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (const std::string problem = figureProblem(cells[i]); !problem.empty())
      return fail(error, "plot '" + path + "': cell " + std::to_string(i) + ": " + problem);
  }
  return writePng(
      [&] {
        std::vector<cv::Mat> images;
        for (const Figure& f : cells) images.push_back(render(plottedUnits(f)));
        const std::size_t cols = static_cast<std::size_t>(columns);
        const std::size_t rows = (images.size() + cols - 1) / cols;
        std::vector<int> col_width(cols, 0), row_height(rows, 0);
        for (std::size_t i = 0; i < images.size(); ++i) {
          col_width[i % cols] = std::max(col_width[i % cols], images[i].cols);
          row_height[i / cols] = std::max(row_height[i / cols], images[i].rows);
        }
        int width = 0, height = kTitleHeight;
        for (int w : col_width) width += w;
        for (int h : row_height) height += h;
        cv::Mat img(height, width, CV_8UC3, kWhite);
        int y = kTitleHeight;
        for (std::size_t r = 0; r < rows; ++r) {
          int x = 0;
          for (std::size_t c = 0; c < cols && r * cols + c < images.size(); ++c) {
            images[r * cols + c].copyTo(img(cv::Rect(x, y, images[r * cols + c].cols, images[r * cols + c].rows)));
            x += col_width[c];
          }
          y += row_height[r];
        }
        const cv::Size sz = textSize(title, kTitleScale, 2);
        text(img, title, {(img.cols - sz.width) / 2, 12 + sz.height}, kTitleScale, 2);
        return img;
      },
      path, error);
}

}  // namespace imubench::eval

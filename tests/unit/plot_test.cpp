// The PNG plot unit: files are written and readable, series and legend colours are drawn, long
// series keep their spikes after decimation, and failures come back as errors.

#include <gtest/gtest.h>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "imubench/core/params.hpp"
#include "imubench/eval/figures.hpp"
#include "imubench/eval/plot.hpp"

namespace imubench::eval {
namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();

std::filesystem::path tempDir() {
  const auto dir = std::filesystem::path(::testing::TempDir()) / "imubench_plot_test";
  std::filesystem::create_directories(dir);
  return dir;
}

/// 67,000 samples at 100 Hz, a 20-unit spike at sample 30,000 and a NaN gap.
Series longSeries(const std::string& name, double phase) {
  Series s;
  s.name = name;
  for (int i = 0; i < 67000; ++i) {
    const double t = i * 0.01;
    s.x.push_back(t);
    s.y.push_back(std::sin(0.05 * t + phase));
  }
  s.y[30000] = 20.0;
  for (int i = 50000; i < 50500; ++i) s.y[static_cast<std::size_t>(i)] = kNaN;
  return s;
}

int countColor(const cv::Mat& img, const Rgb& c, const cv::Rect& region) {
  int n = 0;
  for (int r = region.y; r < region.y + region.height; ++r)
    for (int col = region.x; col < region.x + region.width; ++col) {
      const cv::Vec3b px = img.at<cv::Vec3b>(r, col);
      if (px[0] == c.b && px[1] == c.g && px[2] == c.r) ++n;
    }
  return n;
}

int countSaturated(const cv::Mat& img, const cv::Rect& region) {
  int n = 0;
  for (int r = region.y; r < region.y + region.height; ++r)
    for (int col = region.x; col < region.x + region.width; ++col) {
      const cv::Vec3b px = img.at<cv::Vec3b>(r, col);
      const int hi = std::max({px[0], px[1], px[2]}), lo = std::min({px[0], px[1], px[2]});
      if (hi - lo > 60) ++n;
    }
  return n;
}

TEST(Plot, WritesReadablePngWithSeriesAndLegendColours) {
  Figure f;
  f.title = "test figure";
  f.x_label = "time (s)";
  Panel p;
  p.y_label = "value (uT)";
  p.series = {longSeries("first", 0.0), longSeries("second", 1.5)};
  f.panels = {p, p};
  const std::string path = (tempDir() / "two_panels.png").string();
  std::string error;
  ASSERT_TRUE(writePlotPng(f, path, &error)) << error;
  EXPECT_FALSE(std::filesystem::exists(path + ".part"));

  const cv::Mat img = cv::imread(path, cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.cols, f.width_px);
  EXPECT_EQ(img.rows, 44 + 2 * f.panel_height_px + 40);  // title band, panels, x label band

  // the legend swatches (right of the plot area) carry the exact series colours
  const cv::Rect right(img.cols * 3 / 4, 0, img.cols / 4, img.rows);
  EXPECT_GE(countColor(img, seriesColor(0), right), 2 * 26 * 5);
  EXPECT_GE(countColor(img, seriesColor(1), right), 2 * 26 * 5);
  EXPECT_NE(seriesColor(0), seriesColor(1));
  // the curves are drawn inside each panel's plot area
  for (int panel = 0; panel < 2; ++panel) {
    const cv::Rect inner(150, 44 + panel * f.panel_height_px + 20, 600, f.panel_height_px - 60);
    EXPECT_GT(countSaturated(img, inner), 500) << "panel " << panel;
  }
  // the title band is not empty
  EXPECT_LT(cv::mean(img(cv::Rect(0, 0, img.cols, 44)))[0], 254.0);
}

TEST(Plot, UnwritablePathIsAnError) {
  Figure f;
  f.panels.resize(1);
  std::string error;
  EXPECT_FALSE(writePlotPng(f, "/nonexistent_imubench_dir/x.png", &error));
  EXPECT_NE(error.find("does not exist"), std::string::npos) << error;
  error.clear();
  EXPECT_FALSE(writePlotPng(f, "/proc/imubench_plot_test.png", &error));  // even root cannot create files here
  EXPECT_FALSE(error.empty());
  EXPECT_FALSE(writePlotPng(Figure{}, (tempDir() / "empty.png").string(), &error));  // no panel
  EXPECT_FALSE(std::filesystem::exists(tempDir() / "empty.png"));
}

TEST(Decimate, KeepsSpikesAndBreaksAtNaN) {
  const Series s = longSeries("s", 0.0);
  const int columns = 1000;
  const auto runs = decimateMinMax(s.x, s.y, 0.0, 670.0, columns);
  ASSERT_EQ(runs.size(), 2u);  // split at the NaN gap
  std::size_t points = 0;
  double peak = -1.0;
  for (const PolylineRun& r : runs) {
    points += r.x.size();
    for (double v : r.y) peak = std::max(peak, v);
    for (std::size_t i = 1; i < r.x.size(); ++i) EXPECT_LE(r.x[i - 1], r.x[i]);  // sample order kept
  }
  EXPECT_LE(points, 4u * (columns + 2));
  EXPECT_EQ(peak, 20.0);
  EXPECT_EQ(runs[0].x.front(), 0.0);
  EXPECT_EQ(runs[1].x.back(), 669.99);
  // short runs are kept whole
  const std::vector<double> x{0, 1, 2}, y{1, kNaN, 3};
  const auto small = decimateMinMax(x, y, 0.0, 2.0, columns);
  ASSERT_EQ(small.size(), 2u);
  EXPECT_EQ(small[1].y, (std::vector<double>{3.0}));
}

TEST(Decimate, ShortButDensePiecesAreReducedToo) {
  // a wrapped angle at 100 Hz: 351 pieces of 1.9 s, each far shorter than 4 samples x 1000 columns
  // but 190 samples across its 2.8 columns
  std::vector<double> x, y;
  for (int k = 0; k < 67000; ++k) {
    const double t = 0.01 * k;
    x.push_back(t);
    y.push_back(std::fmod(t, 1.9) < 0.95 ? std::fmod(t, 1.9) : kNaN);  // 95 samples on, 95 off
  }
  const int columns = 1000;
  const auto runs = decimateMinMax(x, y, 0.0, 670.0, columns);
  ASSERT_EQ(runs.size(), 353u);
  std::size_t points = 0;
  for (const PolylineRun& r : runs) {
    points += r.x.size();
    EXPECT_LE(r.x.size(), 4u * 3u);  // at most 3 columns a piece
  }
  EXPECT_LT(points, 4u * (columns + runs.size()));
}

TEST(Decimate, ForPlotBoundsTheSeriesAndKeepsExtremesEndsAndBreaks) {
  Series s;
  for (int k = 0; k < 720001; ++k) {  // two hours at 100 Hz with one spike and one gap
    s.x.push_back(0.01 * k);
    s.y.push_back(k == 333333 ? 50.0 : (k >= 500000 && k < 500100 ? kNaN : std::sin(0.001 * k)));
  }
  decimateForPlot(s);
  ASSERT_EQ(s.x.size(), s.y.size());
  EXPECT_LE(s.x.size(), 4u * (kKeptColumns + 2) + 1);
  EXPECT_EQ(s.x.front(), 0.0);
  EXPECT_EQ(s.x.back(), 0.01 * 720000);
  double peak = 0.0;
  for (double v : s.y) peak = v > peak ? v : peak;
  EXPECT_EQ(peak, 50.0);
  EXPECT_EQ(std::count_if(s.y.begin(), s.y.end(), [](double v) { return std::isnan(v); }), 1);  // the gap
  for (std::size_t i = 1; i < s.x.size(); ++i) EXPECT_LE(s.x[i - 1], s.x[i]);
  Series dots = s;
  dots.style = SeriesStyle::kMarkers;
  const std::size_t kept = dots.x.size();
  decimateForPlot(dots);  // markers and short series are left alone
  EXPECT_EQ(dots.x.size(), kept);
}

TEST(Figures, HeadingDeviationEulerAndSeries) {
  const auto dir = tempDir();
  StopDeviation paper, mahony;
  for (int k = 0; k < 39; ++k) {
    const double t0 = 20.0 + 17.0 * k;
    paper.stops.push_back({t0, t0 + 5.0, 0.0, -0.01 * k});
    mahony.stops.push_back({t0, t0 + 5.0, 0.0, -0.4 * k});
  }
  paper.valid = mahony.valid = true;
  paper.final_deviation_deg = -0.38;
  mahony.final_deviation_deg = -15.2;
  const std::vector<std::string> names{"paper", "mahony6"};
  const std::vector<StopDeviation> devs{paper, mahony};
  std::string error;
  ASSERT_TRUE(plotHeadingDeviation((dir / "heading_deviation.png").string(), names, devs, &error)) << error;
  const cv::Mat img = cv::imread((dir / "heading_deviation.png").string());
  ASSERT_FALSE(img.empty());
  EXPECT_GT(countColor(img, seriesColor(0), cv::Rect(0, 0, img.cols, img.rows)), 100);
  EXPECT_GT(countColor(img, seriesColor(1), cv::Rect(0, 0, img.cols, img.rows)), 100);
  EXPECT_FALSE(plotHeadingDeviation((dir / "bad.png").string(), std::vector<std::string>{"one"}, devs, &error));

  // truth turning about z at 30 deg/s with a slow tilt, estimate 3 deg off in yaw
  std::vector<double> t;
  std::vector<Eigen::Quaterniond> q_true, q_est;
  for (int i = 0; i < 6000; ++i) {
    t.push_back(i * 0.01);
    const Eigen::Quaterniond q =
        Eigen::AngleAxisd(30.0 * kDegToRad * t.back(), Eigen::Vector3d::UnitZ()) *
        Eigen::AngleAxisd(10.0 * kDegToRad * std::sin(0.3 * t.back()), Eigen::Vector3d::UnitX());
    q_true.push_back(q);
    q_est.push_back(Eigen::AngleAxisd(3.0 * kDegToRad, Eigen::Vector3d::UnitZ()) * q);
  }
  ASSERT_TRUE(plotEuler((dir / "euler.png").string(), t, q_true, q_est, "paper", &error)) << error;
  const cv::Mat euler = cv::imread((dir / "euler.png").string());
  ASSERT_FALSE(euler.empty());
  EXPECT_EQ(euler.rows, 44 + 3 * 300 + 40);

  Series norm;
  norm.name = "|h| EKF";
  norm.x = t;
  for (double ti : t) norm.y.push_back(54.5 + 3.0 * std::exp(-ti));
  ASSERT_TRUE(plotSeries((dir / "h_norm.png").string(), "Calibrated field magnitude", "time (s)", "|h| (uT)",
                         std::vector<Series>{norm}, &error))
      << error;
  EXPECT_FALSE(cv::imread((dir / "h_norm.png").string()).empty());
}


TEST(Plot, GridTilesTheCellsAndVerticalLinesAreDrawnInTheirColour) {
  // two cells of 400 x (44 + 300 + 40) px side by side under a 44 px title: 800 x 428
  Figure cell;
  cell.width_px = 400;
  cell.panel_height_px = 300;
  Series s;
  s.x = {0, 10};
  s.y = {0, 1};
  Panel panel;
  panel.series = {s};
  cell.panels.push_back(panel);
  const Rgb line_color{200, 0, 200};
  cell.v_lines.push_back({5.0, "", line_color});
  std::vector<Figure> cells = {cell, cell};
  cells[1].v_lines.clear();
  const auto path = tempDir() / "grid.png";
  std::string error;
  ASSERT_TRUE(writeFigureGridPng(cells, 2, "grid", path.string(), &error)) << error;
  const cv::Mat img = cv::imread(path.string());
  ASSERT_EQ(img.cols, 800);
  ASSERT_EQ(img.rows, 44 + 44 + 300 + 40);
  EXPECT_GT(countColor(img, line_color, cv::Rect(0, 0, 400, img.rows)), 100);  // a full-height line in the left cell
  EXPECT_EQ(countColor(img, line_color, cv::Rect(400, 0, 400, img.rows)), 0);
  EXPECT_FALSE(writeFigureGridPng({}, 2, "grid", path.string(), &error));
  EXPECT_NE(error.find("no cell"), std::string::npos);
}

TEST(Plot, BarChartDrawsEverySeriesColourAndClipsTallBars) {
  BarChart chart;
  chart.title = "bars";
  chart.groups = {"trial_one", "trial_two", "mean"};
  chart.series = {"a", "b"};
  BarPanel panel;
  panel.y_label = "RMSE (deg)";
  panel.values = {{1.0, 2.0, 1.5}, {50.0, kNaN, 3.0}};  // a tall bar and a missing one
  panel.y_max = 4.0;
  chart.panels = {panel, panel};
  const auto path = tempDir() / "bars.png";
  std::string error;
  ASSERT_TRUE(writeBarChartPng(chart, path.string(), &error)) << error;
  const cv::Mat img = cv::imread(path.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.cols, 1400);
  for (std::size_t s = 0; s < 2; ++s) EXPECT_GT(countColor(img, seriesColor(s), cv::Rect(0, 0, img.cols, img.rows)), 500) << s;
  EXPECT_FALSE(writeBarChartPng(BarChart{}, path.string(), &error));
  EXPECT_NE(error.find("no bars"), std::string::npos);
}

TEST(Figures, PointCloudProjectionsNineCellsForThreeClouds) {
  std::vector<PointCloud> clouds(3);
  for (int k = 0; k < 5000; ++k) {
    const double a = 0.01 * k, b = 0.003 * k;
    const Eigen::Vector3d p(50 * std::cos(a) * std::cos(b), 50 * std::sin(a) * std::cos(b), 50 * std::sin(b));
    clouds[0].points_uT.push_back(p + Eigen::Vector3d(30, -40, 10));
    clouds[1].points_uT.push_back(p);
    clouds[2].points_uT.push_back(1.02 * p);
  }
  clouds[0].name = "raw";
  const auto path = tempDir() / "clouds.png";
  std::string error;
  ASSERT_TRUE(plotPointCloudProjections(path.string(), "clouds", clouds, 50.0, 500, &error)) << error;
  const cv::Mat img = cv::imread(path.string());
  EXPECT_EQ(img.cols, 3 * 420);
  EXPECT_EQ(img.rows, 44 + 3 * (44 + 358 + 40));
}

}  // namespace
}  // namespace imubench::eval

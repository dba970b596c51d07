// The PNG encoder of the figures: OpenCV's decoder reads back every pixel of what it wrote.

#include <gtest/gtest.h>

#include <cstdint>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <vector>

#include "png_encoder.hpp"

namespace imubench::eval::detail {
namespace {

void expectReadsBack(const cv::Mat& bgr) {
  const std::vector<std::uint8_t> png = encodePng(bgr);
  const cv::Mat back = cv::imdecode(png, cv::IMREAD_UNCHANGED);
  ASSERT_EQ(back.type(), CV_8UC3);
  ASSERT_EQ(back.size(), bgr.size());
  EXPECT_EQ(cv::norm(back, bgr, cv::NORM_INF), 0.0);
}

TEST(PngEncoder, RandomPixelsReadBackExactly) {
  cv::Mat noise(37, 53, CV_8UC3);
  cv::randu(noise, cv::Scalar::all(0), cv::Scalar::all(256));
  expectReadsBack(noise);
}

TEST(PngEncoder, ADrawingReadsBackExactly) {
  cv::Mat img(300, 400, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::line(img, {10, 20}, {390, 280}, cv::Scalar(180, 119, 31), 2, cv::LINE_AA);
  cv::circle(img, {200, 150}, 40, cv::Scalar(40, 39, 214), cv::FILLED, cv::LINE_AA);
  cv::putText(img, "1e-3 deg", {20, 290}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(30, 30, 30), 1, cv::LINE_AA);
  expectReadsBack(img);
  expectReadsBack(img(cv::Rect(7, 3, 101, 211)));  // a view: rows with a stride wider than the image
  expectReadsBack(cv::Mat(1, 1, CV_8UC3, cv::Scalar(1, 2, 3)));
}

TEST(PngEncoder, RefusesAnotherImageType) {
  EXPECT_THROW(encodePng(cv::Mat(4, 4, CV_8UC1, cv::Scalar(0))), std::invalid_argument);
  EXPECT_THROW(encodePng(cv::Mat()), std::invalid_argument);
}

}  // namespace
}  // namespace imubench::eval::detail

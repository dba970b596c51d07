#pragma once
// Inside imubench::report only: a drawn 8-bit BGR image as the bytes of a PNG file (8-bit RGB,
// non-interlaced), written with zlib alone, so that the binary does not load OpenCV's image
// codecs and the hundred libraries they pull in (GDAL, HDF5, codecs) just to write PNGs.

#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

namespace imubench::eval::detail {

/// The PNG file of an 8-bit, 3-channel BGR image (CV_8UC3, any row stride). Throws
/// std::invalid_argument for another type or an empty image, std::runtime_error if zlib fails.
std::vector<std::uint8_t> encodePng(const cv::Mat& bgr);

}  // namespace imubench::eval::detail

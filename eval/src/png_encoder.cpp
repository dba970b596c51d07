#include "png_encoder.hpp"

#include <zlib.h>

#include <array>
#include <stdexcept>

namespace imubench::eval::detail {
namespace {

/// [decision] Every row with PNG's "up" filter (each byte minus the one above) at zlib level 2,
/// default strategy. Measured with callgrind on the 18 figures of the default run (encoding only;
/// 64 MB of pixels): "up" at level 2 1.57 G instructions for 1.43 MB of files; level 1 the same
/// instructions for 1.47 MB, level 3 1 % more for 1.40 MB; from level 4 zlib's lazy matching
/// doubles the cost (level 4 3.02 G for 1.24 MB, level 6 3.28 G for 1.19 MB). Rows of a plot
/// repeat the row above (white, grid, axes), so "up" leaves mostly zeros: at level 1 the "sub"
/// filter OpenCV writes gives 2.23 MB and no filter 2.11 MB. OpenCV's encoder (libpng, "sub",
/// level 1) took 1.92 G for 2.23 MB.
constexpr int kUpFilter = 2;
constexpr int kZlibLevel = 2;

void appendBigEndian(std::vector<std::uint8_t>& out, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<std::uint8_t>(v >> shift));
}

/// Appends one chunk: length, type, data, and the CRC-32 of type and data.
void appendChunk(std::vector<std::uint8_t>& out, const char (&type)[5], const std::uint8_t* data, std::size_t size) {
  appendBigEndian(out, static_cast<std::uint32_t>(size));
  const std::size_t type_at = out.size();
  out.insert(out.end(), type, type + 4);
  out.insert(out.end(), data, data + size);
  const auto crc = crc32(0L, out.data() + type_at, static_cast<uInt>(4 + size));
  appendBigEndian(out, static_cast<std::uint32_t>(crc));
}

/// The deflate stream of the filtered rows, fed one row at a time.
class Deflater {
 public:
  Deflater() {
    if (deflateInit2(&z_, kZlibLevel, Z_DEFLATED, 15, 8, Z_DEFAULT_STRATEGY) != Z_OK)
      throw std::runtime_error("zlib: deflateInit2 failed");
  }
  ~Deflater() { deflateEnd(&z_); }
  Deflater(const Deflater&) = delete;
  Deflater& operator=(const Deflater&) = delete;

  void add(const std::uint8_t* data, std::size_t size, bool last) {
    z_.next_in = const_cast<Bytef*>(data);
    z_.avail_in = static_cast<uInt>(size);
    const int flush = last ? Z_FINISH : Z_NO_FLUSH;
    for (;;) {
      std::array<std::uint8_t, 1 << 16> chunk;
      z_.next_out = chunk.data();
      z_.avail_out = static_cast<uInt>(chunk.size());
      const int rc = deflate(&z_, flush);
      if (rc == Z_STREAM_ERROR) throw std::runtime_error("zlib: deflate failed");
      out_.insert(out_.end(), chunk.data(), chunk.data() + (chunk.size() - z_.avail_out));
      if (last ? rc == Z_STREAM_END : z_.avail_in == 0 && z_.avail_out != 0) return;
    }
  }
  const std::vector<std::uint8_t>& bytes() const { return out_; }

 private:
  z_stream z_{};
  std::vector<std::uint8_t> out_;
};

}  // namespace

std::vector<std::uint8_t> encodePng(const cv::Mat& bgr) {
  if (bgr.type() != CV_8UC3 || bgr.empty()) throw std::invalid_argument("encodePng: wants a non-empty 8-bit BGR image");
  const std::size_t row_bytes = 3 * static_cast<std::size_t>(bgr.cols);
  Deflater deflater;
  const std::vector<std::uint8_t> zeros(row_bytes, 0);  // the row above the first
  std::vector<std::uint8_t> filtered(1 + row_bytes);
  filtered[0] = kUpFilter;
  for (int r = 0; r < bgr.rows; ++r) {
    const std::uint8_t* row = bgr.ptr<std::uint8_t>(r);
    const std::uint8_t* above = r > 0 ? bgr.ptr<std::uint8_t>(r - 1) : zeros.data();
    std::uint8_t* out = filtered.data() + 1;
    for (std::size_t i = 0; i < row_bytes; i += 3) {  // RGB order, each byte minus the one above
      out[i] = static_cast<std::uint8_t>(row[i + 2] - above[i + 2]);
      out[i + 1] = static_cast<std::uint8_t>(row[i + 1] - above[i + 1]);
      out[i + 2] = static_cast<std::uint8_t>(row[i] - above[i]);
    }
    deflater.add(filtered.data(), filtered.size(), r + 1 == bgr.rows);
  }

  static constexpr std::array<std::uint8_t, 8> kSignature{0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  std::vector<std::uint8_t> png(kSignature.begin(), kSignature.end());
  std::vector<std::uint8_t> header;
  appendBigEndian(header, static_cast<std::uint32_t>(bgr.cols));
  appendBigEndian(header, static_cast<std::uint32_t>(bgr.rows));
  header.insert(header.end(), {8, 2, 0, 0, 0});  // 8 bits, truecolour, deflate, adaptive filtering, no interlace
  appendChunk(png, "IHDR", header.data(), header.size());
  appendChunk(png, "IDAT", deflater.bytes().data(), deflater.bytes().size());
  appendChunk(png, "IEND", nullptr, 0);
  return png;
}

}  // namespace imubench::eval::detail

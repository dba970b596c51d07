#include "png_file.hpp"

#include <cerrno>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>

#include "png_encoder.hpp"

namespace imubench::eval::detail {
namespace {

bool fail(std::string* error, std::string message) {
  if (error) *error = std::move(message);
  return false;
}

}  // namespace

bool writePng(const std::function<cv::Mat()>& draw, const std::string& path, std::string* error) {
  const std::filesystem::path target(path);
  std::error_code ec;
  if (target.has_parent_path() && !std::filesystem::is_directory(target.parent_path(), ec))
    return fail(error, "plot '" + path + "': directory '" + target.parent_path().string() + "' does not exist");

  std::vector<std::uint8_t> png;
  try {
    png = encodePng(draw());
  } catch (const std::exception& e) {
    return fail(error, "plot '" + path + "': drawing failed: " + e.what());
  }

  const std::string partial = path + ".part";
  {
    std::ofstream out(partial, std::ios::binary | std::ios::trunc);
    if (!out) return fail(error, "plot '" + path + "': cannot open '" + partial + "' for writing: " + std::strerror(errno));
    out.write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
    out.close();
    if (!out) {
      std::filesystem::remove(partial, ec);
      return fail(error, "plot '" + path + "': writing '" + partial + "' failed");
    }
  }
  std::filesystem::rename(partial, target, ec);
  if (ec) {
    const std::string why = ec.message();
    std::filesystem::remove(partial, ec);
    return fail(error, "plot '" + path + "': cannot move the finished file into place: " + why);
  }
  return true;
}

}  // namespace imubench::eval::detail

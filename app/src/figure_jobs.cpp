#include "imubench/app/figure_jobs.hpp"

#include <stdexcept>
#include <utility>

namespace imubench::app {

void FigureJobs::add(const std::string& file, Draw draw) {
  plots_.push_back(file);
  jobs_.emplace_back([path = (dir_ / file).string(), file, draw = std::move(draw)] {
    std::string error;
    if (!draw(path, &error)) throw std::runtime_error("cannot draw " + file + ": " + error);
  });
}

void FigureJobs::add(const std::string& file, eval::Figure figure) {
  add(file, [figure = std::move(figure)](const std::string& path, std::string* error) {
    return eval::writePlotPng(figure, path, error);
  });
}

eval::Series lineSeries(std::string name, std::span<const double> x, std::span<const double> y, double y_scale) {
  // a figure waits for its job: it keeps a few thousand points, not the run
  eval::Series s = eval::reducedLine(x, y, y_scale);
  s.name = std::move(name);
  return s;
}

std::vector<eval::Series> channelSeries(const std::vector<EstimatorResult>& results, const std::vector<double>& t,
                                        const std::string& channel, const std::string& label) {
  std::vector<eval::Series> series;
  for (const auto& r : results) {
    std::vector<double> y = r.channel(channel);
    if (y.empty()) continue;
    series.push_back(lineSeries(r.spec.name + " " + label, t, y));
  }
  return series;
}

const std::vector<std::string>& figureChannels() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n = calibrationChannels();  // the final calibration's point clouds
    for (const char* axis : {"x", "y", "z"}) n.push_back(std::string("gyro_bias_") + axis + "_radps");
    n.insert(n.end(), {"xi_a", "xi_m", "field_norm_uT", "observability_rad"});
    return n;
  }();
  return names;
}

}  // namespace imubench::app

#include "imubench/eval/allan_figure.hpp"

#include <utility>

#include "imubench/eval/plot.hpp"

namespace imubench::eval {

bool plotAllanDeviation(const std::string& path, const std::string& title, std::span<const AllanPanel> panels,
                        std::string* error) {
  Figure figure;
  figure.title = title;
  figure.x_label = "cluster time tau (s)";
  figure.x_log = true;
  figure.panel_height_px = 420;
  for (const AllanPanel& in : panels) {
    Panel panel;
    panel.y_label = in.y_label;
    panel.y_log = true;
    for (std::size_t i = 0; i < in.curves.size() && i < in.names.size(); ++i) {
      Series s;
      s.name = in.names[i];
      s.style = SeriesStyle::kLineAndMarkers;
      for (const AllanPoint& p : in.curves[i]) {
        s.x.push_back(p.tau_s);
        s.y.push_back(p.adev);
      }
      panel.series.push_back(std::move(s));
    }
    figure.panels.push_back(std::move(panel));
  }
  return writePlotPng(figure, path, error);
}

}  // namespace imubench::eval

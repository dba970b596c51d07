#include "imubench/app/summary.hpp"

#include <cmath>
#include <cstdio>

#include "imubench/app/json.hpp"

namespace imubench::app {
namespace {

/// The paper's published rows (algorithm.md section 6).
struct PaperRow {
  const char* table;
  double length_s;
  int turns;
  const char* method;
  double final_deg;
  double drift_deg_per_min;
};

constexpr PaperRow kPaperRows[] = {
    {"table 2", 615, 105, "this paper, 9-axis", -0.08, -0.008},
    {"table 2", 615, 105, "LPMS-B2 built-in 6-axis Kalman", -18.01, -1.8},
    {"table 3", 670, 117, "this paper, 9-axis", -0.42, -0.038},
    {"table 3", 670, 117, "LPMS-B2 built-in 9-axis Kalman", -15.32, -1.39},
};

std::string fixed(double x, int decimals) {
  if (!std::isfinite(x)) return "n/a";
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, x);
  // "-0.00" reads as a sign that is not there
  std::string s = buf;
  if (s.find_first_not_of("-0.") == std::string::npos && s.front() == '-') s.erase(0, 1);
  return s;
}

// which segment the deviations are relative to, in words
std::string referenceText(const eval::EvalParams& evaluation) {
  if (evaluation.reference == eval::EvalParams::ReferenceMode::kTimeRange) {
    return "t = " + fixed(evaluation.reference_start_s, 1) + " to " + fixed(evaluation.reference_end_s, 1) + " s";
  }
  return "the first stop after the calibration shake";
}

}  // namespace

std::string metricsJson(const RunRecord& run) {
  JsonWriter json;
  json.beginObject();
  json.key("scenario").string(run.scenario.name);
  json.key("seed").integer(static_cast<std::int64_t>(run.scenario.seed));
  json.key("software_version").string(softwareVersion());
  json.key("duration_s").number(run.duration_s);
  json.key("turns").integer(run.turns);
  json.key("estimators").beginObject();
  for (const auto& e : run.estimators) {
    json.key(e.spec.name).beginObject();
    json.key("type").string(estimatorTypeName(e.spec.type));
    json.key("heading_rmse_deg").number(e.attitude.heading_rmse_deg);
    json.key("inclination_rmse_deg").number(e.attitude.inclination_rmse_deg);
    json.key("total_rmse_deg").number(e.attitude.total_rmse_deg);
    json.key("heading_max_deg").number(e.attitude.heading_max_deg);
    json.key("inclination_max_deg").number(e.attitude.inclination_max_deg);
    json.key("samples_scored").integer(static_cast<std::int64_t>(e.attitude.samples_scored));
    json.key("start_heading_deviation_deg").number(e.stops.start_deviation_deg);
    json.key("final_heading_deviation_deg").number(e.stops.final_deviation_deg);
    json.key("max_abs_heading_deviation_deg").number(e.stops.max_abs_deviation_deg);
    json.key("drift_rate_deg_per_min").number(e.stops.drift_rate_deg_per_min);
    json.key("stops").integer(static_cast<std::int64_t>(e.stops.stops.size()));
    json.key("stop_deviation_valid").boolean(e.stops.valid);
    if (!e.stops.note.empty()) json.key("stop_deviation_note").string(e.stops.note);
    if (std::isfinite(e.hard_iron_error_uT)) json.key("hard_iron_error_uT").number(e.hard_iron_error_uT);
    if (std::isfinite(e.soft_iron_error)) json.key("soft_iron_error_scale_free").number(e.soft_iron_error);
    if (!e.channel("mag_calibrated").empty()) json.key("mag_calibrated_time_s").number(e.mag_calibrated_time_s);
    json.endObject();
  }
  json.endObject();
  json.endObject();
  return json.text();
}

std::string summaryMarkdown(const RunRecord& run) {
  const Scenario& s = run.scenario;
  std::string md = "# " + s.name + " (seed " + std::to_string(s.seed) + ")\n\n";
  if (!s.description.empty()) md += s.description + "\n\n";
  md += "Software " + std::string(softwareVersion()) + ". Configuration: `resolved.yaml`; figures: `metrics.json`.\n\n";

  md += "## Heading deviation at stops (like the paper's tables 2 and 3)\n\n";
  md += "Deviation of each stop's mean heading error from the reference segment (" + referenceText(s.evaluation) +
        "); drift rate = least-squares slope over the stops.\n\n";
  md += "| run | length | turns | method | start dev. | final dev. | max abs dev. | drift rate |\n";
  md += "|---|---|---|---|---|---|---|---|\n";
  const std::string length = fixed(run.duration_s, 0) + " s";
  for (const auto& e : run.estimators) {
    md += "| this run | " + length + " | " + std::to_string(run.turns) + " | `" + e.spec.name + "` (" +
          estimatorTypeName(e.spec.type) + ") | " + fixed(e.stops.start_deviation_deg, 2) + "° | " +
          fixed(e.stops.final_deviation_deg, 2) + "° | " + fixed(e.stops.max_abs_deviation_deg, 2) + "° | " +
          fixed(e.stops.drift_rate_deg_per_min, 3) + " °/min |\n";
  }
  // the paper's rows of the table this run reproduces (both tables if the turns match neither)
  bool matched = false;
  for (const auto& row : kPaperRows) matched = matched || row.turns == run.turns;
  for (const auto& row : kPaperRows) {
    if (matched && row.turns != run.turns) continue;
    md += std::string("| paper ") + row.table + " | " + fixed(row.length_s, 0) + " s | " + std::to_string(row.turns) +
          " | " + row.method + " | 0° | " + fixed(row.final_deg, 2) + "° | | " + fixed(row.drift_deg_per_min, 3) +
          " °/min |\n";
  }
  for (const auto& e : run.estimators) {
    if (!e.stops.valid) md += "\n`" + e.spec.name + "`: no stop deviation: " + e.stops.note + "\n";
  }

  md += "\n## Attitude error against truth (t >= " + fixed(s.evaluation.warmup_s, 1) + " s)\n\n";
  md += "| estimator | heading RMSE | inclination RMSE | total RMSE | heading max |\n|---|---|---|---|---|\n";
  for (const auto& e : run.estimators) {
    md += "| `" + e.spec.name + "` | " + fixed(e.attitude.heading_rmse_deg, 3) + "° | " +
          fixed(e.attitude.inclination_rmse_deg, 3) + "° | " + fixed(e.attitude.total_rmse_deg, 3) + "° | " +
          fixed(e.attitude.heading_max_deg, 2) + "° |\n";
  }

  bool any_calibration = false;
  for (const auto& e : run.estimators) any_calibration = any_calibration || std::isfinite(e.hard_iron_error_uT);
  if (any_calibration) {
    md += "\n## Magnetometer calibration at the end of the run\n\n";
    md += "| estimator | hard-iron error | soft-iron error (scale-free) | calibrated at |\n|---|---|---|---|\n";
    for (const auto& e : run.estimators) {
      if (!std::isfinite(e.hard_iron_error_uT)) continue;
      md += "| `" + e.spec.name + "` | " + fixed(e.hard_iron_error_uT, 2) + " uT | " + fixed(e.soft_iron_error, 4) +
            " | " + fixed(e.mag_calibrated_time_s, 2) + " s |\n";
    }
  }

  if (!run.plots.empty()) {
    md += "\n## Figures\n\n";
    for (const auto& png : run.plots) md += "- [" + png + "](" + png + ")\n";
  }
  return md;
}

}  // namespace imubench::app

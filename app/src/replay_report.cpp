#include "imubench/app/replay_report.hpp"

#include <cmath>

#include "imubench/app/estimator_list.hpp"
#include "imubench/app/json.hpp"
#include "imubench/app/run.hpp"
#include "imubench/core/format.hpp"

namespace imubench::app {
namespace {

void writeAttitude(JsonWriter& json, const eval::AttitudeMetrics& a) {
  json.key("total_rmse_deg").number(a.total_rmse_deg);
  json.key("heading_rmse_deg").number(a.heading_rmse_deg);
  json.key("inclination_rmse_deg").number(a.inclination_rmse_deg);
  json.key("total_max_deg").number(a.total_max_deg);
  json.key("heading_max_deg").number(a.heading_max_deg);
  json.key("inclination_max_deg").number(a.inclination_max_deg);
  json.key("samples_scored").integer(static_cast<std::int64_t>(a.samples_scored));
  json.key("samples_skipped_nan").integer(static_cast<std::int64_t>(a.samples_skipped_nan));
}

void writeScore(JsonWriter& json, const ReplayScore& s) {
  writeAttitude(json, s.attitude);
  // a broken estimate is flagged, as in a run's metrics.json
  json.key("estimates_valid").boolean(s.invalid.samples == 0);
  json.key("invalid_estimate_samples").integer(static_cast<std::int64_t>(s.invalid.samples));
  json.key("first_invalid_estimate_s").number(s.first_invalid_t_s);
  json.key("heading_offset_removed").beginObject();
  json.key("heading_offset_deg").number(s.offset_removed.heading_offset_deg);
  json.key("total_rmse_deg").number(s.offset_removed.attitude.total_rmse_deg);
  json.key("heading_rmse_deg").number(s.offset_removed.attitude.heading_rmse_deg);
  json.key("inclination_rmse_deg").number(s.offset_removed.attitude.inclination_rmse_deg);
  json.endObject();
  if (!s.phases.empty()) {
    json.key("phases").beginObject();
    for (const auto& p : s.phases) {
      json.key(p.label).beginObject();
      writeAttitude(json, p.attitude);
      json.endObject();
    }
    json.endObject();
  }
  if (!std::isnan(s.mag_calibrated_fraction)) {
    json.key("mag_calibrated_time_s").number(s.mag_calibrated_time_s);
    json.key("mag_calibrated_fraction").number(s.mag_calibrated_fraction);
  }
}

void writeChecks(JsonWriter& json, const RecordedLog& log) {
  const LogChecks& c = log.checks;
  json.key("rows").integer(static_cast<std::int64_t>(c.rows));
  json.key("blank_lines").integer(static_cast<std::int64_t>(c.blank_lines));
  json.key("duration_s").number(c.duration_s);
  json.key("nominal_rate_hz").number(1.0 / c.nominal_dt_s);
  json.key("time_invalid_rows").integer(static_cast<std::int64_t>(c.time_invalid_rows));
  json.key("time_duplicate_rows").integer(static_cast<std::int64_t>(c.time_duplicate_rows));
  json.key("time_backwards_rows").integer(static_cast<std::int64_t>(c.time_backwards_rows));
  json.key("gaps").integer(static_cast<std::int64_t>(c.gaps));
  json.key("longest_step_s").number(c.longest_step_s);
  json.key("gyr_nonfinite_rows").integer(static_cast<std::int64_t>(c.gyr_nonfinite_rows));
  json.key("acc_nonfinite_rows").integer(static_cast<std::int64_t>(c.acc_nonfinite_rows));
  json.key("mag_nonfinite_rows").integer(static_cast<std::int64_t>(c.mag_nonfinite_rows));
  json.key("gyr_saturated_rows").integer(static_cast<std::int64_t>(c.gyr_saturated_rows));
  json.key("acc_saturated_rows").integer(static_cast<std::int64_t>(c.acc_saturated_rows));
  json.key("mag_saturated_rows").integer(static_cast<std::int64_t>(c.mag_saturated_rows));
  json.key("mag_held_rows").integer(static_cast<std::int64_t>(c.mag_held_rows));
  json.key("mag_effective_rate_hz").number(c.mag_effective_rate_hz);
  json.key("reference_rows").integer(static_cast<std::int64_t>(c.reference_rows));
  json.key("movement_rows").integer(static_cast<std::int64_t>(c.movement_rows));
  json.key("field_norm_median_uT").number(c.field_norm_median_uT);
  json.key("acc_norm_rest_median_mps2").number(c.acc_norm_rest_median_mps2);
  json.key("rest_rows").integer(static_cast<std::int64_t>(c.rest_rows));
  json.key("gyro_rest_radps").number(c.gyro_rest_radps);
  json.key("gyro_reference_ratio").number(c.gyro_reference_ratio);
  json.key("warnings").integer(static_cast<std::int64_t>(c.count(Severity::kWarning)));
  json.key("notes").integer(static_cast<std::int64_t>(c.count(Severity::kNote)));
  json.key("findings").beginArray();
  for (const LogFinding& f : c.findings) {
    json.beginObject();
    json.key("check").string(f.check);
    json.key("severity").string(severityName(f.severity));
    json.key("message").string(withoutFolder(log, f.message));
    json.endObject();
  }
  json.endArray();
}

std::string deg(double x) { return std::isfinite(x) ? formatNumber("%.2f", x) + "°" : "n/a"; }

}  // namespace

const char* severityName(Severity severity) {
  switch (severity) {
    case Severity::kNote: return "note";
    case Severity::kWarning: return "warning";
    case Severity::kError: return "error";
  }
  return "?";
}

std::string withoutFolder(const RecordedLog& log, const std::string& message) {
  const std::string full = log.path.string();
  if (message.rfind(full, 0) != 0) return message;
  return log.path.filename().string() + message.substr(full.size());
}

std::string replayMetricsJson(const ReplayConfig& config, const RecordedLog& log,
                              const std::vector<ReplayEstimate>& estimates, const std::optional<ReplayScore>& device) {
  JsonWriter json;
  json.beginObject();
  json.key("kind").string("replay");
  json.key("config").string(config.name);
  json.key("log_file").string(log.path.filename().string());
  json.key("software_version").string(softwareVersion());
  json.key("log").beginObject();
  writeChecks(json, log);
  json.endObject();
  std::size_t scored = 0;
  for (std::uint8_t m : replayMask(log, config.evaluation)) scored += m;
  json.key("scoring").beginObject();
  json.key("protocol").string("BROAD: q_e = q_est * inv(q_ref) in the world frame; RMSE over the scored rows with a reference");
  json.key("warmup_s").number(config.evaluation.warmup_s);
  json.key("movement_only").boolean(config.evaluation.movement_only);
  json.key("rows_in_mask").integer(static_cast<std::int64_t>(scored));
  json.key("has_reference").boolean(log.hasReference());
  json.endObject();
  const double nan = std::nan("");
  json.key("environment").beginObject();  // what the estimators were given (configForLog)
  json.key("gravity_mps2").number(config.environment.gravity_mps2.value_or(nan));
  json.key("field_magnitude_uT").number(config.environment.field_magnitude_uT.value_or(nan));
  json.key("declination_deg").number(config.environment.declination_rad.value_or(nan) * kRadToDeg);
  json.endObject();
  json.key("estimators").beginObject();
  for (const ReplayEstimate& e : estimates) {
    json.key(e.result.spec.name).beginObject();
    json.key("type").string(e.result.spec.typeName());
    writeScore(json, e.score);
    json.endObject();
  }
  json.endObject();
  if (device) {
    json.key("device_estimate").beginObject();
    writeScore(json, *device);
    json.endObject();
  }
  json.endObject();
  return json.text() + "\n";
}

std::string replaySummaryMarkdown(const ReplayConfig& config, const RecordedLog& log,
                                  const std::vector<ReplayEstimate>& estimates,
                                  const std::optional<ReplayScore>& device, const std::vector<std::string>& plots) {
  const LogChecks& c = log.checks;
  std::string md = "# Replay of `" + log.path.filename().string() + "`\n\n";
  md += "Config `" + config.name + "`" + (config.description.empty() ? "" : ": " + config.description) + ". ";
  md += std::to_string(c.rows) + " rows, " + formatNumber("%.1f", c.duration_s) + " s at " +
        formatNumber("%.4g", 1.0 / c.nominal_dt_s) + " Hz; magnetometer " +
        formatNumber("%.4g", c.mag_effective_rate_hz) + " Hz effective.\n\n";
  const ReplayEnvironment& given = config.environment;
  if (given.gravity_mps2 && given.field_magnitude_uT && given.declination_rad) {
    const KnownEnvironment env{*given.gravity_mps2, *given.field_magnitude_uT, *given.declination_rad};
    md += "Environment given to the estimators (`environment`; unset values from the log's checks): gravity " +
          formatNumber("%.4g", env.gravity_mps2) + " m/s^2, field magnitude " +
          formatNumber("%.4g", env.field_magnitude_uT) + " uT, declination " +
          formatNumber("%.3g", env.declination_rad * kRadToDeg) + " deg.\n\n";
    md += environmentDifferencesMarkdown(config.estimators, env);
  }
  const auto flag = [&](const std::string& name, const ReplayScore& s) {
    if (s.invalid.samples > 0) {
      md += "**" + name + " gave " + s.invalidText() + "**: its figures are not scores and read \"invalid\" below.\n\n";
    }
  };
  for (const ReplayEstimate& e : estimates) flag("`" + e.result.spec.name + "`", e.score);
  if (device) flag("the logger's own estimate", *device);
  if (!log.hasReference()) {
    md += "The log has no reference orientation: nothing is scored.\n\n";
  } else {
    md += "Scored with BROAD's protocol (error quaternion in the world frame; total, heading, inclination RMSE) "
          "over the rows " +
          std::string(config.evaluation.movement_only && !log.movement.empty() ? "labelled movement " : "") +
          "that have a reference" +
          (config.evaluation.warmup_s > 0.0 ? ", after " + formatNumber("%g", config.evaluation.warmup_s) + " s" : "") +
          ". The offset columns remove one constant heading offset (a six-axis filter's heading is arbitrary).\n\n";
    md += "| estimator | total RMSE | heading RMSE | inclination RMSE | heading offset | total, offset removed | "
          "heading, offset removed | rows scored |\n|---|---|---|---|---|---|---|---|\n";
    auto row = [&](const std::string& name, const ReplayScore& s) {
      if (s.invalid.samples > 0) {
        md += "| " + name + " | invalid | invalid | invalid | invalid | invalid | invalid | " +
              std::to_string(s.attitude.samples_scored) + " |\n";
        return;
      }
      md += "| " + name + " | " + deg(s.attitude.total_rmse_deg) + " | " + deg(s.attitude.heading_rmse_deg) + " | " +
            deg(s.attitude.inclination_rmse_deg) + " | " + deg(s.offset_removed.heading_offset_deg) + " | " +
            deg(s.offset_removed.attitude.total_rmse_deg) + " | " + deg(s.offset_removed.attitude.heading_rmse_deg) +
            " | " + std::to_string(s.attitude.samples_scored) + " |\n";
    };
    for (const ReplayEstimate& e : estimates) row("`" + e.result.spec.name + "`", e.score);
    if (device) row("the logger's own estimate", *device);
    for (const ReplayEstimate& e : estimates) {
      const std::string warning =
          sixAxisWarning(e.result.spec.name, e.score.mag_calibrated_fraction, e.score.mag_calibrated_time_s);
      if (!warning.empty()) md += "\n" + warning + "\n";
    }
    if (!estimates.empty() && !estimates.front().score.phases.empty()) {
      md += "\nPer phase, every row with a reference (total / heading / inclination RMSE):\n\n| estimator |";
      for (const auto& p : estimates.front().score.phases) md += ' ' + p.label + " |";
      md += "\n|---|";
      for (std::size_t i = 0; i < estimates.front().score.phases.size(); ++i) md += "---|";
      md += "\n";
      for (const ReplayEstimate& e : estimates) {
        md += "| `" + e.result.spec.name + "` |";
        for (const auto& p : e.score.phases) {
          md += ' ';
          md += deg(p.attitude.total_rmse_deg) + " / " + deg(p.attitude.heading_rmse_deg) + " / " +
                deg(p.attitude.inclination_rmse_deg) + " |";
        }
        md += "\n";
      }
    }
  }
  md += "\n## Checks\n\n";
  if (c.findings.empty()) md += "Nothing found.\n";
  for (const LogFinding& f : c.findings) md += "- " + std::string(severityName(f.severity)) + ": " + withoutFolder(log, f.message) + "\n";
  if (!plots.empty()) {
    md += "\n## Figures\n\n";
    for (const auto& p : plots) md += "- [" + p + "](" + p + ")\n";
  }
  return md;
}

}  // namespace imubench::app

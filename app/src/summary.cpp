#include "imubench/app/summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "imubench/app/estimator_list.hpp"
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

/// The calibration figures of evaluation.md; JsonWriter writes NaN ("never", "no value") as null.
void writeCalibration(JsonWriter& json, const eval::CalibrationScore& c) {
  json.key("field_direction_error_rmse_deg").number(c.direction_error_rmse_deg);
  json.key("hard_iron_error_uT").number(c.hard_iron_error_uT);
  json.key("soft_iron_error_scale_free").number(c.soft_iron_error_scale_free);
  json.key("soft_iron_shape_error").number(c.soft_iron_shape_error);
  json.key("sphericity_std_rel").beginObject();
  json.key("raw").number(c.raw.std_rel);
  json.key("calibrated").number(c.calibrated.std_rel);
  json.endObject();
  json.key("sphericity_max_rel").beginObject();
  json.key("raw").number(c.raw.max_rel);
  json.key("calibrated").number(c.calibrated.max_rel);
  json.endObject();
  json.key("convergence_samples_paper").number(c.paper_convergence.samples);
  json.key("convergence_level_paper_uT").number(c.paper_convergence.level_uT);
  json.key("convergence_time_1deg_s").number(c.below_1deg.time_s);
  json.key("convergence_time_2deg_s").number(c.below_2deg.time_s);
  json.key("convergence_time_5deg_s").number(c.below_5deg.time_s);
  json.key("convergence_samples_1deg").number(c.below_1deg.samples);
  json.key("convergence_samples_2deg").number(c.below_2deg.samples);
  json.key("convergence_samples_5deg").number(c.below_5deg.samples);
  json.key("convergence_start_sample_paper").integer(static_cast<std::int64_t>(c.paper_convergence.start));
  if (std::isfinite(c.hard_iron_step.time_s)) {
    const eval::HardIronStep& step = c.hard_iron_step;
    json.key("hard_iron_step").beginObject();
    json.key("time_s").number(step.time_s);
    json.key("step_uT").number(step.step_uT);
    json.key("reconvergence_time_2deg_s").number(step.below_2deg.time_s);
    json.key("reconvergence_time_5deg_s").number(step.below_5deg.time_s);
    json.key("heading_deviation_max_deg").number(step.heading_deviation_max_deg);
    json.endObject();
  }
}

void writeVector(JsonWriter& json, const Eigen::Vector3d& v) {
  json.beginArray();
  for (int i = 0; i < 3; ++i) json.number(v(i));
  json.endArray();
}

void writeEllipsoid(JsonWriter& json, const EllipsoidBaseline& e, const eval::CalibrationWindowParams& window) {
  json.key("ellipsoid_fit").beginObject();
  json.key("window").string(eval::calibrationWindowText(window));
  json.key("points").integer(static_cast<std::int64_t>(e.points));
  json.key("ok").boolean(e.fit.ok);
  if (!e.fit.ok) json.key("refusal").string(e.fit.refusal);
  json.key("hard_iron_uT");
  writeVector(json, e.fit.hard_iron_uT);
  json.key("correction_A").beginArray();
  for (int i = 0; i < 3; ++i) writeVector(json, e.fit.correction.row(i).transpose());
  json.endArray();
  json.key("radius_uT").number(e.fit.radius_uT);
  json.key("residual_rms_uT").number(e.fit.residual_rms_uT);
  json.key("coverage").number(e.fit.coverage);
  json.key("solution_usable").boolean(e.fit.solution_usable);
  json.key("iterations").integer(e.fit.iterations);
  json.key("solver_report").string(e.fit.solver_report);
  if (e.calibration) writeCalibration(json, *e.calibration);
  json.endObject();
}

/// Per labelled window (eval/disturbance_metrics.hpp); the xi_m figures only for estimators with xi_m.
void writeDisturbances(JsonWriter& json, const eval::DisturbanceScore& score,
                       const std::vector<sim::MagDisturbance>& list) {
  json.key("disturbances").beginArray();
  for (std::size_t i = 0; i < score.windows.size(); ++i) {
    const eval::DisturbanceWindowScore& w = score.windows[i];
    json.beginObject();
    json.key("label_bit").integer(static_cast<std::int64_t>(i));
    json.key("type").string(i < list.size() ? sim::typeName(list[i]) : "");
    json.key("start_s").number(w.window.start_s);
    json.key("end_s").number(w.window.end_s);
    json.key("samples").integer(static_cast<std::int64_t>(w.samples));
    json.key("heading_rmse_deg").number(w.heading_rmse_deg);
    json.key("heading_max_deg").number(w.heading_max_deg);
    json.key("heading_rmse_before_deg").number(w.heading_rmse_before_deg);
    json.key("recovery_span_s").number(w.recovery_span_s);
    json.key("recovery_heading_rmse_deg").number(w.recovery_heading_rmse_deg);
    json.key("recovery_heading_max_deg").number(w.recovery_heading_max_deg);
    json.key("recovery_time_s").number(w.recovery_time_s);
    if (score.has_xi_m) {
      json.key("xi_m_detected_fraction").number(w.xi_m_detected_fraction);
      json.key("xi_m_detection_delay_s").number(w.xi_m_detection_delay_s);
    }
    json.endObject();
  }
  json.endArray();
  if (score.has_xi_m) {
    json.key("xi_m_false_alarm_fraction").number(score.xi_m_false_alarm_fraction);
    json.key("samples_undisturbed").integer(static_cast<std::int64_t>(score.samples_undisturbed));
  }
}

/// x with its unit, or "n/a" without one.
std::string withUnit(double x, int decimals, const std::string& unit) {
  return std::isfinite(x) ? fixed(x, decimals) + unit : "n/a";
}

/// One row of the calibration table.
std::string calibrationRow(const std::string& name, const eval::CalibrationScore& c, double calibrated_at_s) {
  return "| " + name + " | " + withUnit(c.direction_error_rmse_deg, 3, "°") + " | " +
         withUnit(c.hard_iron_error_uT, 2, " uT") + " | " + fixed(c.soft_iron_error_scale_free, 4) + " | " +
         fixed(c.soft_iron_shape_error, 4) + " | " + fixed(c.paper_convergence.samples, 0) + " | " +
         withUnit(c.below_1deg.time_s, 2, " s") + " | " + withUnit(c.below_2deg.time_s, 2, " s") + " | " +
         withUnit(c.below_5deg.time_s, 2, " s") + " | " + withUnit(calibrated_at_s, 2, " s") + " |\n";
}

std::string sphericityRow(const std::string& name, const eval::Sphericity& s) {
  return "| " + name + " | " + withUnit(s.mean_norm_uT, 2, " uT") + " | " + withUnit(100.0 * s.std_rel, 2, " %") +
         " | " + withUnit(100.0 * s.max_rel, 2, " %") + " |\n";
}

}  // namespace

RunRecord runRecord(const Scenario& scenario, const RunSize& size, const Estimates& e, std::vector<std::string> plots) {
  return {scenario,
          size.duration_s,
          sim::totalTurns(scenario.motion, scenario.handlingSeed()),
          size.samples_simulated,
          size.samples_dropped,
          e.estimators,
          e.disabled,
          std::move(plots),
          e.ellipsoid};
}

RunRecord runRecord(const Scenario& scenario, const Measurement& m, const Estimates& e, std::vector<std::string> plots) {
  return runRecord(scenario, RunSize{m.truth.back().t_s - m.truth.front().t_s, m.samples_simulated, m.samplesDropped()},
                   e, std::move(plots));
}

std::string metricsJson(const RunRecord& run, JsonWriter::Numbers* numbers) {
  JsonWriter json;
  json.captureNumbers(numbers);
  json.beginObject();
  json.key("scenario").string(run.scenario.name);
  json.key("seed").integer(static_cast<std::int64_t>(run.scenario.seed));
  if (run.scenario.handling_seed) json.key("handling_seed").integer(static_cast<std::int64_t>(*run.scenario.handling_seed));
  if (run.scenario.sensor_seed) json.key("sensor_seed").integer(static_cast<std::int64_t>(*run.scenario.sensor_seed));
  json.key("software_version").string(softwareVersion());
  json.key("duration_s").number(run.duration_s);
  json.key("turns").integer(run.turns);
  json.key("samples_simulated").integer(static_cast<std::int64_t>(run.samples_simulated));
  json.key("samples_dropped").integer(static_cast<std::int64_t>(run.samples_dropped));
  json.key("estimators").beginObject();
  for (const auto& e : run.estimators) {
    json.key(e.spec.name).beginObject();
    json.key("type").string(e.spec.typeName());
    json.key("heading_rmse_deg").number(e.attitude.heading_rmse_deg);
    json.key("inclination_rmse_deg").number(e.attitude.inclination_rmse_deg);
    json.key("total_rmse_deg").number(e.attitude.total_rmse_deg);
    json.key("heading_max_deg").number(e.attitude.heading_max_deg);
    json.key("inclination_max_deg").number(e.attitude.inclination_max_deg);
    json.key("samples_scored").integer(static_cast<std::int64_t>(e.attitude.samples_scored));
    // a broken filter is flagged, never scored as accurate (its figures above are null)
    json.key("estimates_valid").boolean(e.invalid.samples == 0);
    json.key("invalid_estimate_samples").integer(static_cast<std::int64_t>(e.invalid.samples));
    json.key("first_invalid_estimate_s").number(e.first_invalid_t_s);
    json.key("start_heading_deviation_deg").number(e.stops.start_deviation_deg);
    json.key("final_heading_deviation_deg").number(e.stops.final_deviation_deg);
    json.key("max_abs_heading_deviation_deg").number(e.stops.max_abs_deviation_deg);
    json.key("drift_rate_deg_per_min").number(e.stops.drift_rate_deg_per_min);
    json.key("stops").integer(static_cast<std::int64_t>(e.stops.stops.size()));
    json.key("stop_deviation_valid").boolean(e.stops.valid);
    if (!e.stops.note.empty()) json.key("stop_deviation_note").string(e.stops.note);
    if (e.calibration) writeCalibration(json, *e.calibration);
    if (!e.channel("mag_calibrated").empty()) json.key("mag_calibrated_time_s").number(e.mag_calibrated_time_s);
    if (e.free_accel.inside.samples_scored > 0) {
      json.key("inclination_rmse_free_accel_deg").number(e.free_accel.inside.inclination_rmse_deg);
      json.key("inclination_max_free_accel_deg").number(e.free_accel.inside.inclination_max_deg);
      json.key("inclination_rmse_outside_free_accel_deg").number(e.free_accel.outside.inclination_rmse_deg);
      json.key("inclination_max_outside_free_accel_deg").number(e.free_accel.outside.inclination_max_deg);
      json.key("samples_free_accel").integer(static_cast<std::int64_t>(e.free_accel.inside.samples_scored));
    }
    if (e.disturbances) writeDisturbances(json, *e.disturbances, run.scenario.disturbances);
    json.endObject();
  }
  for (const auto& d : run.disabled) {
    json.key(d.spec.name).beginObject();
    json.key("type").string(d.spec.typeName());
    json.key("disabled").string(d.reason);
    json.endObject();
  }
  json.endObject();
  writeEllipsoid(json, run.ellipsoid, run.scenario.calibration_window);
  json.endObject();
  return json.text();
}

std::string summaryMarkdown(const RunRecord& run) {
  const Scenario& s = run.scenario;
  std::string seeds = "seed " + std::to_string(s.seed);
  if (s.handling_seed || s.sensor_seed) {
    seeds = "handling seed " + std::to_string(s.handlingSeed()) + ", sensor seed " + std::to_string(s.sensorSeed());
  }
  std::string md = "# " + s.name + " (" + seeds + ")\n\n";
  if (!s.description.empty()) md += s.description + "\n\n";
  md += "Software " + std::string(softwareVersion()) + ". Configuration: `resolved.yaml`; figures: `metrics.json`.\n\n";
  md += environmentDifferencesMarkdown(s.estimators, s.environment.known());
  if (run.samples_dropped > 0) {
    md += std::to_string(run.samples_dropped) + " of " + std::to_string(run.samples_simulated) +
          " samples were dropped (sensor.timing.drop_probability); every figure is over the kept ones.\n\n";
  }

  for (const auto& d : run.disabled) {
    md += "**`" + d.spec.name + "` (" + d.spec.typeName() + ") did not run**: it " + d.reason + ".\n\n";
  }
  for (const auto& e : run.estimators) {
    if (e.invalid.samples > 0) {
      md += "**`" + e.spec.name + "` gave " + e.invalidText() + "**: its attitude figures are not scores and "
            "read \"invalid\" below.\n\n";
    }
  }

  md += "## Heading deviation at stops (like the paper's tables 2 and 3)\n\n";
  md += "Deviation of each stop's mean heading error from the reference segment (" + referenceText(s.evaluation) +
        "); drift rate = least-squares slope over the stops.\n\n";
  md += "| run | length | turns | method | start dev. | final dev. | max abs dev. | drift rate |\n";
  md += "|---|---|---|---|---|---|---|---|\n";
  const std::string length = fixed(run.duration_s, 0) + " s";
  for (const auto& e : run.estimators) {
    md += "| this run | " + length + " | " + std::to_string(run.turns) + " | `" + e.spec.name + "` (" +
          e.spec.typeName() + ") | " + fixed(e.stops.start_deviation_deg, 2) + "° | " +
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
  for (const auto& e : run.estimators) {
    const std::vector<double> calibrated = e.channel("mag_calibrated");
    if (calibrated.empty()) continue;
    const double on = static_cast<double>(std::count_if(calibrated.begin(), calibrated.end(),
                                                        [](double f) { return f > 0.5; }));
    const std::string warning =
        sixAxisWarning(e.spec.name, on / static_cast<double>(calibrated.size()), e.mag_calibrated_time_s);
    if (!warning.empty()) md += "\n" + warning + "\n";
  }

  md += "\n## Attitude error against truth (t >= " + fixed(s.evaluation.warmup_s, 1) + " s)\n\n";
  md += "| estimator | heading RMSE | inclination RMSE | total RMSE | heading max |\n|---|---|---|---|---|\n";
  for (const auto& e : run.estimators) {
    if (e.invalid.samples > 0) {
      md += "| `" + e.spec.name + "` | invalid | invalid | invalid | invalid |\n";
      continue;
    }
    md += "| `" + e.spec.name + "` | " + fixed(e.attitude.heading_rmse_deg, 3) + "° | " +
          fixed(e.attitude.inclination_rmse_deg, 3) + "° | " + fixed(e.attitude.total_rmse_deg, 3) + "° | " +
          fixed(e.attitude.heading_max_deg, 2) + "° |\n";
  }

  bool any_free_accel = false;
  for (const auto& e : run.estimators) any_free_accel = any_free_accel || e.free_accel.inside.samples_scored > 0;
  if (any_free_accel) {
    md += "\n## Inclination error under free acceleration (t >= " + fixed(s.evaluation.warmup_s, 1) + " s)\n\n";
    md += "| estimator | RMSE inside | max inside | RMSE outside | max outside | samples inside |\n"
          "|---|---|---|---|---|---|\n";
    for (const auto& e : run.estimators) {
      const eval::FreeAccelerationSplit& f = e.free_accel;
      md += "| `" + e.spec.name + "` | " + fixed(f.inside.inclination_rmse_deg, 3) + "° | " +
            fixed(f.inside.inclination_max_deg, 2) + "° | " + fixed(f.outside.inclination_rmse_deg, 3) + "° | " +
            fixed(f.outside.inclination_max_deg, 2) + "° | " + std::to_string(f.inside.samples_scored) + " |\n";
    }
  }

  if (!s.disturbances.empty()) {
    md += "\n## Heading under magnetic disturbance\n\n";
    md += "Absolute heading error inside each labelled window, over the " + fixed(eval::kBeforeSpan_s, 0) +
          " s before it, and over the " + fixed(eval::kRecoverySpan_s, 0) +
          " s after it (cut at the next window); recovery: time after the window's end from which the error stays "
          "below " + fixed(eval::kRecoveryTolerance_deg, 0) +
          "° for the rest of that span. Detection: fraction of the window's samples with xi_m < 0.5, and the delay "
          "of the first one (where the estimator fuses the field).\n\n";
    md += "| estimator | window | RMSE inside | max inside | RMSE before | RMSE after | max after | recovery | "
          "xi_m < 0.5 | delay |\n|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& e : run.estimators) {
      if (!e.disturbances) continue;
      for (std::size_t i = 0; i < e.disturbances->windows.size(); ++i) {
        const eval::DisturbanceWindowScore& w = e.disturbances->windows[i];
        const bool xi = e.disturbances->has_xi_m;
        md += "| `" + e.spec.name + "` | " + std::to_string(i + 1) + ": " + sim::typeName(s.disturbances[i]) +
              ", " + fixed(w.window.start_s, 0) + "-" + fixed(w.window.end_s, 0) + " s | " +
              fixed(w.heading_rmse_deg, 2) + "° | " + fixed(w.heading_max_deg, 2) + "° | " +
              fixed(w.heading_rmse_before_deg, 2) + "° | " + fixed(w.recovery_heading_rmse_deg, 2) + "° | " +
              fixed(w.recovery_heading_max_deg, 2) + "° | " + withUnit(w.recovery_time_s, 1, " s") + " | " +
              (xi ? withUnit(100.0 * w.xi_m_detected_fraction, 1, " %") : "-") + " | " +
              (xi ? withUnit(w.xi_m_detection_delay_s, 2, " s") : "-") + " |\n";
      }
    }
    md += "\nFalse alarms (undisturbed samples with xi_m < 0.5, t >= " + fixed(s.evaluation.warmup_s, 1) +
          " s, field fused):";
    for (const auto& e : run.estimators) {
      if (e.disturbances && e.disturbances->has_xi_m) {
        md += " `" + e.spec.name + "` " + withUnit(100.0 * e.disturbances->xi_m_false_alarm_fraction, 2, " %") + ";";
      }
    }
    md += "\n";
  }

  const EllipsoidBaseline& ellipsoid = run.ellipsoid;
  bool any_calibration = ellipsoid.calibration.has_value();
  for (const auto& e : run.estimators) any_calibration = any_calibration || e.calibration.has_value();
  if (any_calibration) {
    md += "\n## Magnetometer calibration against truth\n\n";
    md += "Reference: the effective soft iron W R_mis (magnetometer misalignment included) and V. Direction error: "
          "angle between W^^-1 (W h + V - V^) and h, RMS over t >= " +
          fixed(s.evaluation.warmup_s, 1) +
          " s; iron errors of the final estimate (ellipsoid fit: W^ = A^-1, V^ = b); convergence: the paper's fig. 8 "
          "count (samples from the start of the calibration window until |h^| reaches mean + 1 std of |h_wv| and its "
          "mean over the next " +
          fixed(s.calibration_window.paper_count_hold_s, 2) +
          " s holds it) and the time from which the direction error stays below 1°, 2°, 5°.\n\n";
    md += "| calibration | direction error RMS | hard-iron error | soft-iron error (scale-free) | shape error | "
          "paper count | < 1° from | < 2° from | < 5° from | calibrated at |\n|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& e : run.estimators) {
      if (e.calibration) md += calibrationRow("`" + e.spec.name + "`", *e.calibration, e.mag_calibrated_time_s);
    }
    if (ellipsoid.calibration) {
      md += calibrationRow("ellipsoid fit (" + eval::calibrationWindowText(s.calibration_window) + ")",
                           *ellipsoid.calibration, std::nan(""));
    }
    const eval::HardIronStep* step = nullptr;
    for (const auto& e : run.estimators) {
      if (!step && e.calibration && std::isfinite(e.calibration->hard_iron_step.time_s)) step = &e.calibration->hard_iron_step;
    }
    if (step) {
      md += "\nHard-iron step of " + fixed(step->step_uT, 2) + " uT at t = " + fixed(step->time_s, 2) +
            " s: time after it until the direction error stays below 2° and 5°, and the largest heading deviation "
            "from the mean heading error of the second before the step until the 2° re-convergence.\n\n"
            "| calibration | < 2° after | < 5° after | heading deviation max |\n|---|---|---|---|\n";
      const auto stepRow = [&](const std::string& name, const eval::HardIronStep& h) {
        md += "| " + name + " | " + withUnit(h.below_2deg.time_s, 2, " s") + " | " + withUnit(h.below_5deg.time_s, 2, " s") +
              " | " + withUnit(h.heading_deviation_max_deg, 2, "°") + " |\n";
      };
      for (const auto& e : run.estimators) {
        if (e.calibration) stepRow("`" + e.spec.name + "`", e.calibration->hard_iron_step);
      }
      if (ellipsoid.calibration) stepRow("ellipsoid fit", ellipsoid.calibration->hard_iron_step);
    }
    md += "\nSphericity over t >= " + fixed(s.evaluation.warmup_s, 1) +
          " s (the paper's figs. 6 and 7): std and max of |h| - mean |h| relative to the mean; calibrated data are "
          "the readings corrected by the final estimate.\n\n| data | mean abs h | std | max |\n|---|---|---|---|\n";
    const eval::CalibrationScore* any = ellipsoid.calibration ? &*ellipsoid.calibration : nullptr;
    for (const auto& e : run.estimators) {
      if (!any && e.calibration) any = &*e.calibration;
    }
    md += sphericityRow("raw", any->raw);
    if (ellipsoid.calibration) md += sphericityRow("ellipsoid fit", ellipsoid.calibration->calibrated);
    for (const auto& e : run.estimators) {
      if (e.calibration) md += sphericityRow("`" + e.spec.name + "`", e.calibration->calibrated);
    }
  }
  md += "\nEllipsoid fit on the " + std::to_string(ellipsoid.points) + " samples of the calibration window (" +
        eval::calibrationWindowText(s.calibration_window) + "): " +
        (ellipsoid.fit.ok ? "residual RMS " + fixed(ellipsoid.fit.residual_rms_uT, 3) + " uT, coverage " +
                                fixed(ellipsoid.fit.coverage, 3) + ", " + std::to_string(ellipsoid.fit.iterations) +
                                " iterations."
                          : "refused: " + ellipsoid.fit.refusal + ".") +
        "\n";

  if (!run.plots.empty()) {
    md += "\n## Figures\n\n";
    for (const auto& png : run.plots) md += "- [" + png + "](" + png + ")\n";
  }
  return md;
}

}  // namespace imubench::app

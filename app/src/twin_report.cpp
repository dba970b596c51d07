#include "imubench/app/twin_report.hpp"

#include <cmath>
#include <memory>

#include "imubench/app/csv.hpp"
#include "imubench/app/figure_jobs.hpp"
#include "imubench/app/parallel.hpp"
#include "imubench/app/run.hpp"
#include "imubench/app/run_folder.hpp"
#include "imubench/core/format.hpp"
#include "imubench/eval/attitude_error.hpp"

namespace imubench::app {
namespace {

using Metric = double eval::AttitudeMetrics::*;
struct NamedMetric {
  const char* name;
  Metric metric;
};
constexpr NamedMetric kMetrics[] = {{"total", &eval::AttitudeMetrics::total_rmse_deg},
                                    {"heading", &eval::AttitudeMetrics::heading_rmse_deg},
                                    {"inclination", &eval::AttitudeMetrics::inclination_rmse_deg}};

std::string f2(double x) { return formatNumber("%.2f", x); }

std::string residualLines(const TwinTrial& t) {
  const twin::TruthResiduals& r = t.residuals;
  return "| gyroscope (rad/s) | " + formatNumber("%.3f", r.gyro_norm_rms_radps.value) + " | " +
         formatNumber("%.3f", r.gyro_signal_rms_radps.value) + " | " +
         formatNumber("%.3f", r.gyro_rms_radps[0].value) + " / " + formatNumber("%.3f", r.gyro_rms_radps[1].value) +
         " / " + formatNumber("%.3f", r.gyro_rms_radps[2].value) + " |\n" + "| accelerometer (m/s^2) | " +
         formatNumber("%.3f", r.accel_norm_rms_mps2.value) + " | " + formatNumber("%.3f", r.accel_signal_rms_mps2.value) +
         " | " + formatNumber("%.3f", r.accel_rms_mps2[0].value) + " / " + formatNumber("%.3f", r.accel_rms_mps2[1].value) +
         " / " + formatNumber("%.3f", r.accel_rms_mps2[2].value) + " |\n";
}

}  // namespace

SeedSpread seedSpread(const std::vector<ReplayScore>& scores, double eval::AttitudeMetrics::*figure) {
  SeedSpread s;
  if (scores.empty()) return s;
  for (const auto& score : scores) s.mean += score.attitude.*figure;
  s.mean /= static_cast<double>(scores.size());
  if (scores.size() < 2) return s;
  double var = 0.0;
  for (const auto& score : scores) var += std::pow(score.attitude.*figure - s.mean, 2);
  s.std = std::sqrt(var / static_cast<double>(scores.size() - 1));
  return s;
}

std::string twinCsv(const std::vector<const TwinTrial*>& trials) {
  std::string out = "trial,estimator,seeds";
  for (const auto& m : kMetrics) {
    const std::string name = m.name;
    out += ",real_" + name + "_deg,sim_" + name + "_mean_deg,sim_" + name + "_std_deg,ratio_" + name;
  }
  out += ",gyro_residual_radps,accel_residual_mps2\n";
  const auto cell = [&out](double x) {
    out += ',';
    out += formatNumber("%.6g", x);
  };
  for (const TwinTrial* t : trials) {
    for (const TwinEstimate& e : t->estimates) {
      out += t->name;
      out += ',';
      out += e.real.result.spec.name;
      out += ',';
      out += std::to_string(t->seeds);
      for (const auto& m : kMetrics) {
        const double real = e.real.score.attitude.*m.metric;
        const SeedSpread sim = seedSpread(e.simulated, m.metric);
        cell(real);
        cell(sim.mean);
        cell(sim.std);
        cell(sim.mean / real);
      }
      cell(t->residuals.gyro_norm_rms_radps.value);
      cell(t->residuals.accel_norm_rms_mps2.value);
      out += '\n';
    }
  }
  return out;
}

std::string twinTrialMarkdown(const TwinTrial& t) {
  std::string out = "# Twin of " + t.name + "\n\n";
  out += "The recorded motion driven through MuJoCo, measured by the profile (profile.yaml) with " +
         std::to_string(t.seeds) + " sensor seeds; every estimator on the real log and on each twin, scored with "
         "the same protocol (real: against the optical reference; twin: against its truth on the same rows).\n\n";
  out += "## The twin's truth against the recording (" + std::to_string(t.residuals.rows) + " movement rows)\n\n";
  out += "| sensor | RMS residual (norm) | RMS of the real signal | per axis x / y / z |\n|---|---|---|---|\n";
  out += residualLines(t);
  out += "\n## Real against simulated error (deg RMSE; simulated: mean +- std over seeds)\n\n";
  out += "| estimator | real total | twin total | ratio | real heading | twin heading | ratio | real inclination | twin inclination | ratio |\n";
  out += "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const TwinEstimate& e : t.estimates) {
    out += "| " + e.real.result.spec.name;
    for (const auto& m : kMetrics) {
      const double real = e.real.score.attitude.*m.metric;
      const SeedSpread sim = seedSpread(e.simulated, m.metric);
      out += " | " + f2(real) + " | " + f2(sim.mean) + " +- " + f2(sim.std) + " | " + f2(sim.mean / real);
    }
    out += " |\n";
  }
  return out;
}

std::string twinFolderMarkdown(const std::vector<const TwinTrial*>& trials, const std::filesystem::path& folder) {
  std::string out = "# Twins of " + folder.string() + "\n\n";
  out += "Per trial and estimator: real and simulated (mean over seeds) total / heading RMSE (deg), their ratio "
         "(simulated / real), and the twin's truth residuals (gyro rad/s, accelerometer m/s^2 RMS).\n\n";
  out += "| trial | estimator | real total | twin total | ratio | real heading | twin heading | ratio | gyro res | acc res |\n";
  out += "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const TwinTrial* t : trials) {
    for (const TwinEstimate& e : t->estimates) {
      out += "| " + t->name + " | " + e.real.result.spec.name;
      for (const NamedMetric& m : {kMetrics[0], kMetrics[1]}) {
        const double real = e.real.score.attitude.*m.metric;
        const SeedSpread sim = seedSpread(e.simulated, m.metric);
        out += " | " + f2(real) + " | " + f2(sim.mean) + " | " + f2(sim.mean / real);
      }
      out += " | " + formatNumber("%.3f", t->residuals.gyro_norm_rms_radps.value) + " | " +
             formatNumber("%.3f", t->residuals.accel_norm_rms_mps2.value) + " |\n";
    }
  }
  return out;
}

std::vector<std::string> writeTwinTrial(const std::filesystem::path& dir, const TwinTrial& trial,
                                        const std::string& given_profile_text, bool plots, unsigned threads) {
  writeText(dir / "profile.yaml", trial.profile_yaml.empty() ? given_profile_text : trial.profile_yaml);
  writeText(dir / "twin.csv", twinCsv({&trial}));
  writeText(dir / "summary.md", twinTrialMarkdown(trial));
  std::vector<std::string> names;
  if (!plots) return names;
  std::vector<std::function<void()>> jobs;
  FigureJobs figures(dir, names, jobs);
  const RecordedLog& real = *trial.real;
  std::vector<double> t(real.rows());
  for (std::size_t k = 0; k < t.size(); ++k) t[k] = real.imu[k].t_s;

  eval::Figure heading;
  heading.title = "Heading error, real against its twin (" + trial.name + ", twin: seed 1)";
  heading.x_label = "time (s)";
  for (const TwinEstimate& e : trial.estimates) {
    eval::Panel panel;
    panel.y_label = e.real.result.spec.name + " heading error (deg)";
    panel.y_min = 0.01;
    panel.y_max = 200.0;
    panel.y_log = true;
    for (const auto* source : {&e.real, &e.first_twin}) {
      const bool is_real = source == &e.real;
      std::vector<double> y(t.size(), std::nan(""));
      for (std::size_t k = 0; k < y.size() && k < source->result.q_WB.size(); ++k) {
        const Eigen::Quaterniond& ref = is_real ? real.q_ref_WB[k] : trial.twin_log.q_ref_WB[k];
        y[k] = eval::attitudeError(source->result.q_WB[k], ref).heading_rad * kRadToDeg;
      }
      panel.series.push_back(lineSeries(is_real ? "real" : "twin", t, std::move(y)));
    }
    heading.panels.push_back(std::move(panel));
  }
  figures.add("heading_error.png", std::move(heading));

  eval::Figure signals;
  signals.title = "Real against simulated sensor readings (" + trial.name + ", twin: seed 1)";
  signals.x_label = "time (s)";
  const char* axes = "xyz";
  for (int channel = 0; channel < 2; ++channel) {
    for (int i = 0; i < 3; ++i) {
      eval::Panel panel;
      panel.y_label = std::string(channel == 0 ? "gyro " : "mag ") + axes[i] + (channel == 0 ? " (rad/s)" : " (uT)");
      for (const bool is_real : {true, false}) {
        const ImuStream& imu = is_real ? real.imu : trial.twin_log.imu;
        std::vector<double> y(t.size());
        for (std::size_t k = 0; k < y.size(); ++k) y[k] = (channel == 0 ? imu[k].gyr_B : imu[k].mag_B)[i];
        panel.series.push_back(lineSeries(is_real ? "real" : "twin", t, std::move(y)));
      }
      signals.panels.push_back(std::move(panel));
    }
  }
  figures.add("signals.png", std::move(signals));
  parallelFor(jobs.size(), threads, [&](std::size_t i) { jobs[i](); });
  return names;
}

void writeTwinDiagnostics(const std::filesystem::path& dir, const TwinTrial& trial) {
  for (const TwinEstimate& e : trial.estimates) {
    const std::string& name = e.real.result.spec.name;
    if (e.later_twins.size() + 1 != static_cast<std::size_t>(trial.seeds)) {
      throw std::logic_error("writeTwinDiagnostics: " + name + "'s later twins were not kept");
    }
    writeEstimateCsv(dir / ("est_" + name + "_real.csv"), trial.real->imu, e.real.result);
    writeEstimateCsv(dir / ("est_" + name + "_twin1.csv"), trial.twin_log.imu, e.first_twin.result);
    for (std::size_t i = 0; i < e.later_twins.size(); ++i) {
      writeEstimateCsv(dir / ("est_" + name + "_twin" + std::to_string(i + 2) + ".csv"), trial.twin_log.imu,
                       e.later_twins[i]);
    }
  }
  const std::vector<std::string> columns = {"t", "q_w", "q_x", "q_y", "q_z"};
  CsvWriter csv(dir / "twin_reference.csv", columns, std::vector<int>(columns.size(), 10));
  for (std::size_t k = 0; k < trial.twin_log.q_ref_WB.size(); ++k) {
    const Eigen::Quaterniond& q = trial.twin_log.q_ref_WB[k];
    csv << trial.twin_log.imu[k].t_s << q.w() << q.x() << q.y() << q.z();
    csv.endRow();
  }
  csv.close();
}

}  // namespace imubench::app

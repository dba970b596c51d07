#include "imubench/app/device_profile_yaml.hpp"

#include <yaml-cpp/yaml.h>

#include <functional>
#include <map>

#include "imubench/app/errors.hpp"
#include "imubench/app/scenario.hpp"
#include "imubench/app/yaml_reader.hpp"
#include "imubench/app/yaml_writer.hpp"
#include "imubench/core/format.hpp"

namespace imubench::app {
namespace {

/// "v +- u" of a figure in YAML units.
std::string withUncertainty(const twin::Figure& f, double to_yaml) {
  std::string s = formatNumber("%.4g", f.value * to_yaml);
  if (std::isfinite(f.uncertainty)) s += " +- " + formatNumber("%.2g", f.uncertainty * to_yaml);
  return s;
}

std::string axes(const twin::AxisFigures& f, double to_yaml) {
  return "x " + withUncertainty(f[0], to_yaml) + ", y " + withUncertainty(f[1], to_yaml) + ", z " +
         withUncertainty(f[2], to_yaml);
}

std::string samples(std::size_t n) { return std::to_string(n) + " samples"; }

/// Writes only the keys that have a comment in `notes` (their identification), groups only when
/// something under them is written: a visitor over the scenario's own parameter structs.
class ProfileWriter {
 public:
  ProfileWriter(std::string& out, int indent, std::string path, const std::map<std::string, std::string>& notes)
      : out_(out), indent_(indent), path_(std::move(path)), notes_(notes), writer_(out, indent) {}

  template <class T>
  void value(const Field& field, const T& member) {
    const auto note = notes_.find(joinKey(path_, field.key));
    if (note == notes_.end()) return;
    writer_.line(field.key, yamlText(field, member), note->second);
  }
  template <class E>
  void choice(const Choice<E>&, const E&) {}
  template <class P>
  void group(const char* key, P& sub) {
    const std::string path = joinKey(path_, key);
    const bool any = std::any_of(notes_.begin(), notes_.end(),
                                 [&](const auto& n) { return n.first.rfind(path + ".", 0) == 0; });
    if (!any) return;
    writer_.line(key, "", "");
    ProfileWriter nested(out_, indent_ + 2, path, notes_);
    sub.visit(nested);
  }

 private:
  std::string& out_;
  int indent_;
  std::string path_;
  const std::map<std::string, std::string>& notes_;
  YamlWriter writer_;
};

/// The magnetometer's latency against the gyro and what it does to the iron fit's residual.
std::string magLatencyNote(const twin::MagLatency& l) {
  return "latency against the gyro: " + withUncertainty(l.latency_s, 1.0) + " s (" + samples(l.latency_s.samples) +
         "); the iron fit's residual " + formatNumber("%.3g", l.residual_at_zero_uT) + " uT RMS without it, " +
         formatNumber("%.3g", l.residual_uT) + " with it";
}

std::map<std::string, std::string> profileNotes(const twin::DeviceProfile& p) {
  const twin::NoiseProfile& n = p.noise;
  std::map<std::string, std::string> notes;
  const std::string rest = "rest " + formatNumber("%.1f", n.rest_duration_s) + " s";
  const auto allanN = [](const twin::ChannelNoise& c, double to_yaml) {
    return formatNumber("%.4g", c.allan[0].white_noise_density * to_yaml) + ", " +
           formatNumber("%.4g", c.allan[1].white_noise_density * to_yaml) + ", " +
           formatNumber("%.4g", c.allan[2].white_noise_density * to_yaml);
  };
  notes["sensor.gyro.noise_density_dps_per_rthz"] =
      "RMS of the axes " + axes(n.gyro.noise_density, kRadToDeg) + " (" + rest + ", " +
      samples(n.gyro.noise_density[0].samples) + "); Allan N at 1 s: " + allanN(n.gyro, kRadToDeg) + " (" +
      formatNumber("%.1f", n.gyro.allan_duration_s) + " s)";
  notes["sensor.gyro.turn_on_bias_dps"] =
      "first rest: " + axes(n.gyro.mean, kRadToDeg) + " (" + samples(n.gyro.mean[0].samples) + ")";
  notes["sensor.gyro.lsb_dps"] = "smallest step between readings over the log";
  notes["sensor.accel.noise_density_mps2_per_rthz"] =
      "RMS of the axes " + axes(n.accel.noise_density, 1.0) + " (" + rest + ", " +
      samples(n.accel.noise_density[0].samples) + "); Allan N at 1 s: " + allanN(n.accel, 1.0);
  notes["sensor.accel.lsb_mps2"] = "smallest step between readings over the log";
  notes["sensor.mag.noise_density_uT_per_rthz"] =
      "at the mag's own rate, RMS of the axes " + axes(n.mag.noise_density, 1.0) + " (" + rest + ", " +
      samples(n.mag.noise_density[0].samples) + " fresh readings)";
  notes["sensor.mag.lsb_uT"] = "smallest step between fresh readings over the log";
  if (p.sensor.timing.mag_rate_hz > 0.0) {
    notes["sensor.timing.mag_rate_hz"] = "fresh (not repeated) readings per second: " +
                                         withUncertainty(n.mag_rate_hz, 1.0) + " (" +
                                         samples(n.mag_rate_hz.samples) + ")";
  }
  if (p.sensor.timing.mag_latency_s > 0.0) notes["sensor.timing.mag_latency_s"] = magLatencyNote(*p.mag_latency);
  const auto hump = [](const twin::ChannelNoise& c) {
    std::string s = "the hump of the longest rest's Allan deviation (";
    s += formatNumber("%.1f", c.allan_duration_s);
    s += " s: a rough read-off)";
    return s;
  };
  if (p.sensor.gyro.bias_instability.norm() > 0.0) {
    notes["sensor.gyro.bias_instability_dps"] = hump(n.gyro);
    notes["sensor.gyro.bias_correlation_time_s"] = hump(n.gyro);
  }
  if (p.sensor.accel.bias_instability.norm() > 0.0) {
    notes["sensor.accel.bias_instability_mps2"] = hump(n.accel);
    notes["sensor.accel.bias_correlation_time_s"] = hump(n.accel);
  }
  notes["environment.gravity_mps2"] = "not identified; the accelerometer's norm at rest is " +
                                      withUncertainty(n.acc_norm_mps2, 1.0) + " m/s^2 (" +
                                      samples(n.acc_norm_mps2.samples) + ")";
  if (p.mag_fit) {
    const twin::MagReferenceFit& f = *p.mag_fit;
    const std::string fit = "batch fit against the reference (an upper bound), " + std::to_string(f.kept) + " of " +
                            std::to_string(f.readings) + " readings kept; residual " + axes(f.residual_rms_uT, 1.0) +
                            " uT RMS";
    notes["sensor.accel.bias_mps2"] = "lever-arm fit: " + axes(p.alignment->accel_bias_mps2, 1.0) + " (" +
                                      samples(p.alignment->rows) + ")";
    std::string w_sigma;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) w_sigma += (r + c > 0 ? " " : "") + formatNumber("%.1g", f.soft_iron_sigma(r, c));
    }
    notes["sensor.mag.soft_iron"] = "det 1; +- (row-major) " + w_sigma + "; " + fit;
    notes["sensor.mag.hard_iron_uT"] = axes(f.hard_iron, 1.0) + "; " + fit;
    notes["environment.field_magnitude_uT"] = withUncertainty(f.field_norm_uT, 1.0) + " (the iron fit, det W = 1)";
    notes["environment.inclination_deg"] = withUncertainty(f.inclination_rad, kRadToDeg) + " (the iron fit)";
    notes["environment.declination_deg"] = withUncertainty(f.declination_rad, kRadToDeg) + " (the iron fit, in the reference's frame)";
  } else {
    notes["environment.field_magnitude_uT"] = withUncertainty(n.field_norm_uT, 1.0) +
                                              " (first rest, uncalibrated: hard iron included)";
    notes["environment.inclination_deg"] = withUncertainty(n.inclination_rad, kRadToDeg) +
                                           " (first rest, field against gravity, uncalibrated)";
    notes["environment.declination_deg"] = "not identified without a reference";
  }
  if (p.hard_iron_window && twin::explainsTheResidual(*p.hard_iron_window)) {
    const twin::HardIronWindow& w = *p.hard_iron_window;
    const std::string why = "a magnet attached from " + formatNumber("%.2f", w.start_s) + " s to " +
                            (w.to_the_end ? std::string("the end") : formatNumber("%.2f", w.end_s) + " s") +
                            " (" + std::to_string(w.readings) + " fresh readings)";
    notes["sensor.mag.hard_iron_step_uT"] = axes(w.step_uT, 1.0) + ", " + formatNumber("%.0f", w.step_sigmas) +
                                            " sigma of one reading; " + why;
    notes["sensor.mag.hard_iron_step_time_s"] = why;
    if (!w.to_the_end) notes["sensor.mag.hard_iron_step_end_time_s"] = why;
  }
  if (p.alignment) {
    const twin::ReferenceAlignment& a = *p.alignment;
    notes["alignment.time_offset_s"] = withUncertainty(a.time_offset_s, 1.0) + " (" + samples(a.rows) + ")";
    notes["alignment.lever_arm_m"] = axes(a.lever_arm_m, 1.0) + " (" + samples(a.rows) + ")";
    notes["alignment.rotation_deg"] = "angle " + withUncertainty(a.rotation_angle_rad, kRadToDeg) + " deg (" +
                                      samples(a.rows) + ")";
  }
  return notes;
}

/// What the hard-iron window search found: kept in sensor.mag.hard_iron_step_* when it explains
/// the residual field (twin::explainsTheResidual), else the keys it would have set, commented out.
std::string hardIronWindowYaml(const twin::HardIronWindow& w) {
  const bool kept = twin::explainsTheResidual(w);
  std::string out = "# A hard-iron window: " + axes(w.step_uT, 1.0) + " uT (" + formatNumber("%.0f", w.step_sigmas) +
                    " sigma of one reading) from " + formatNumber("%.2f", w.start_s) + " s to " +
                    (w.to_the_end ? std::string("the end") : formatNumber("%.2f", w.end_s) + " s") +
                    "; the residual field " + formatNumber("%.3g", w.residual_rms_before_uT.value) + " -> " +
                    formatNumber("%.3g", w.residual_rms_after_uT.value) + " uT RMS (inside the window " +
                    formatNumber("%.3g", w.inside_rms_uT.value) + ", outside " +
                    formatNumber("%.3g", w.outside_rms_uT.value) + "): ";
  if (kept) return out + "a magnet attached to the module (in sensor.mag, the iron fitted outside it)\n";
  out += "not a magnet attached to the module (it removes less than half of the residual's power, or leaves\n"
         "# more than twice as much inside the window as outside), left out:\n";
  out += "#   hard_iron_step_uT: [" + formatNumber("%.4g", w.step_S_uT.x()) + ", " +
         formatNumber("%.4g", w.step_S_uT.y()) + ", " + formatNumber("%.4g", w.step_S_uT.z()) + "]\n";
  out += "#   hard_iron_step_time_s: " + formatNumber("%.4g", w.start_s) + "\n";
  if (!w.to_the_end) out += "#   hard_iron_step_end_time_s: " + formatNumber("%.4g", w.end_s) + "\n";
  return out;
}

/// The fitted dipole as a `disturbances:` item over the whole log, commented out where it does
/// not explain the residual field (twin::explainsTheResidual), so that it can be tried by hand.
std::string dipoleYaml(const twin::DeviceProfile& profile) {
  const twin::DipoleFit& d = *profile.dipole;
  const bool kept = !profile.disturbances.empty();
  std::string out = "# The iron fit's residual field: " + formatNumber("%.3g", d.residual_rms_before_uT.value) +
                    " uT RMS (" + samples(d.rows) + "); a world-fixed dipole at " + axes(d.position_m, 1.0) +
                    " m, moment " + axes(d.moment_Am2, 1.0) + " A m^2 (closest approach " +
                    formatNumber("%.3g", d.closest_distance_m.value) + " m) leaves " +
                    formatNumber("%.3g", d.residual_rms_after_uT.value) + " uT RMS: " +
                    (kept ? "the magnet (it removes at least half of the residual's power; the environment's field has\n"
                            "# the fit's constant added)\n"
                          : "not a magnet (it removes less than half of the residual's power), left out\n");
  sim::DipoleDisturbance magnet;
  magnet.end_s = profile.duration_s;
  magnet.position_W_m = d.position_W_m;
  magnet.moment_W_Am2 = d.moment_W_Am2;
  std::string item;
  YamlWriter writer(item, 2, true);
  writer.line("type", sim::DipoleDisturbance::kType, "");
  magnet.visit(writer);
  if (kept) return out + "disturbances:\n" + item;
  out += "# disturbances:\n";
  for (std::size_t from = 0; from < item.size();) {
    const std::size_t to = item.find('\n', from);
    out += "# " + item.substr(from, to - from + 1);
    from = to + 1;
  }
  return out;
}

}  // namespace

std::string deviceProfileYaml(const twin::DeviceProfile& profile, const std::string& source) {
  const auto notes = profileNotes(profile);
  std::string out = "# Device profile identified by `imubench identify` from " + source + "\n" +
                    "# Rest segments:";
  for (const auto& r : profile.noise.rests) out += " rows " + std::to_string(r.first + 1) + "-" + std::to_string(r.last + 1);
  out += "\n# Each value: identified figure, +- its 1-sigma uncertainty, and the samples it came from.\n";
  if (profile.reference_noise && profile.reference_noise->spread_rad.known()) {
    const twin::ReferenceNoise& r = *profile.reference_noise;
    out += "# The reference's orientation at rest: " + withUncertainty(r.spread_rad, kRadToDeg) +
           " deg RMS about its mean, " + formatNumber("%.3g", r.step_rad.value * kRadToDeg) +
           " deg white (row to row / sqrt 2) (" + samples(r.spread_rad.samples) + ", " + std::to_string(r.segments) +
           " rests): a floor under any total RMSE against it\n";
  }

  sim::SensorParams sensor = profile.sensor;
  sim::Environment environment = profile.environment;
  ProfileWriter top(out, 0, "", notes);
  top.group("sensor", sensor);
  top.group("environment", environment);
  if (profile.alignment) {
    sim::RecordedAlignment alignment;
    alignment.lever_arm = profile.alignment->lever_arm_S_m;
    alignment.rotation = profile.alignment->rotation_MS;
    alignment.time_offset_s = profile.alignment->time_offset_s.value;
    top.group("alignment", alignment);
  }
  if (profile.mag_latency && !(profile.sensor.timing.mag_latency_s > 0.0)) {
    out += "# The magnetometer's " + magLatencyNote(*profile.mag_latency) +
           ": not 2 sigma from 0, left out\n";
  }
  if (profile.hard_iron_window) out += hardIronWindowYaml(*profile.hard_iron_window);
  if (profile.dipole) out += dipoleYaml(profile);
  return out;
}

LoadedProfile loadDeviceProfile(const std::filesystem::path& path) {
  const std::string file = path.string();
  const YAML::Node root = loadYaml(readConfigText(path, "profile"), file);
  if (!root.IsMap()) throw InputError(file + ": a profile must be a YAML map (sensor:, environment:, alignment:)");
  std::vector<std::string> errors;
  LoadedProfile out;
  YamlReader top(root, "", file, errors);
  top.group("sensor", out.sensor);
  top.group("environment", out.environment);
  out.has_alignment = root["alignment"].IsDefined();
  top.group("alignment", out.alignment);
  readDisturbanceList(top, file, out.environment, out.disturbances, errors);
  top.reportUnknownKeys();
  if (!errors.empty()) throw InputError(errors);
  return out;
}

}  // namespace imubench::app

#pragma once
// A device profile as YAML (imubench identify writes it, imubench twin reads it):
//   sensor:       the scenario's `sensor:` schema, only the identified keys (paste it into a scenario)
//   environment:  the scenario's `environment:` schema
//   alignment:    the `alignment:` group of a `recorded` motion (with a reference)
//   disturbances: the scenario's list: a magnet fitted to the residual field (with a reference;
//                 written commented out where it does not explain it)
// Each identified value carries a comment with its uncertainty (1 sigma), the samples it came
// from and, for the per-sensor figures the schema holds once, the per-axis values.

#include <filesystem>
#include <string>
#include <vector>

#include "imubench/sim/environment.hpp"
#include "imubench/sim/motion/recorded.hpp"
#include "imubench/sim/sensor_model.hpp"
#include "imubench/twin/device_profile.hpp"

namespace imubench::app {

/// The profile's YAML text; source names the log in the header comment.
std::string deviceProfileYaml(const twin::DeviceProfile& profile, const std::string& source);

/// What a twin takes from a profile file.
struct LoadedProfile {
  sim::SensorParams sensor;
  sim::Environment environment;
  sim::RecordedAlignment alignment;
  bool has_alignment = false;
  std::vector<sim::MagDisturbance> disturbances;
};

/// Reads a profile file strictly (unknown keys, bad values: InputError naming file:line:col).
/// A missing group keeps its defaults.
LoadedProfile loadDeviceProfile(const std::filesystem::path& path);

}  // namespace imubench::app

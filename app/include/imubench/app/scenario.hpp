#pragma once
// A scenario: one YAML file describing a run (motion, environment, sensor, estimators, scoring),
// parsed strictly into typed structs. The schema is documented in scenarios/README.md, which
// `imubench params` regenerates from the same visit() lists the parser walks.
//
//   name: paper_desk_rotation_9axis     # required, [A-Za-z0-9_-]+ (also the results folder)
//   description: "..."                  # optional
//   seed: 1                             # default seed; --seed overrides
//   handling_seed: 7                    # optional: the shake and random handling's own seed
//   sensor_seed: 12                     # optional: the sensor noise's own seed
//   simulation: {...}                   # sim::SimParams
//   environment: {...}                  # sim::Environment
//   motion: [{type: rest, ...}, {type: repeat, until_s: 670, phases: [...]}, ...]
//   disturbances: [{type: dipole, start_s: 60, end_s: 90, ...}, ...]   # optional, at most 8
//   sensor: {gyro: {...}, accel: {...}, mag: {...}}
//   estimators: [{name: paper, type: paper, params: {...}}, ...]
//   evaluation: {...}                   # eval::EvalParams
//   calibration_window: {...}           # eval::CalibrationWindowParams (ellipsoid fit, paper count)

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "imubench/estimator/registry.hpp"
#include "imubench/eval/calibration_window.hpp"
#include "imubench/eval/stop_deviation.hpp"
#include "imubench/sim/environment.hpp"
#include "imubench/sim/mag_disturbance.hpp"
#include "imubench/sim/motion.hpp"
#include "imubench/sim/sensor_model.hpp"
#include "imubench/sim/simulate.hpp"

namespace YAML {
class Node;
}

namespace imubench::app {

struct Scenario {
  std::string source;               ///< the file it was read from, for messages (not a parameter)
  std::string name;                 ///< required; names the results folder
  std::string description;          ///< free text
  std::uint64_t seed = 1;           ///< seed of the shake and of the sensor noise (--seed overrides)
  /// The handling's and the sensor's own seeds, when set (a batch varies them apart, so that many
  /// devices and noises share one simulated handling); unset, both are seed.
  std::optional<std::uint64_t> handling_seed;
  std::optional<std::uint64_t> sensor_seed;
  sim::SimParams simulation;
  sim::Environment environment;
  sim::MotionScript motion;
  std::vector<sim::MagDisturbance> disturbances;  ///< labelled field disturbances, in list order (bit i = item i)
  sim::SensorParams sensor;
  std::vector<EstimatorSpec> estimators;  ///< at least one, unique names
  eval::EvalParams evaluation;
  eval::CalibrationWindowParams calibration_window;  ///< the ellipsoid fit's samples; where the paper's count starts

  std::uint64_t handlingSeed() const { return handling_seed.value_or(seed); }
  std::uint64_t sensorSeed() const { return sensor_seed.value_or(seed); }

  /// The plain members (not motion and estimators, which are lists of tagged items).
  template <class V>
  void visitHeader(V& v) {
    v.value({"name", "-", 1.0, Range::any(), "scenario name, [A-Za-z0-9_-]+; the results folder"}, name);
    v.value({"description", "-", 1.0, Range::any(), "free text"}, description);
    v.value({"seed", "-", 1.0, Range::atLeast(0), "seed of the shake and the sensor noise (--seed overrides)"},
            seed);
    v.value({"handling_seed", "-", 1.0, Range::atLeast(0),
             "seed of the shake and random handling only; unset: seed"},
            handling_seed);
    v.value({"sensor_seed", "-", 1.0, Range::atLeast(0),
             "seed of the sensor noise and random sensor terms only; unset: seed"},
            sensor_seed);
    v.group("simulation", simulation);
    v.group("environment", environment);
    v.group("sensor", sensor);
    v.group("evaluation", evaluation);
    v.group("calibration_window", calibration_window);
  }
};

/// Parses and validates a scenario from YAML text; file names the source in messages.
/// Throws InputError listing every problem ("file:line:col: key.path = value: reason").
Scenario parseScenario(const std::string& yaml_text, const std::string& file);

/// The same from a parsed YAML tree (a scenario inline in another file, or derived from one).
Scenario parseScenario(const YAML::Node& root, const std::string& file);

class YamlReader;
/// The optional `disturbances:` list of top's map (a scenario's, or a device profile's), read and
/// checked against environment as a scenario's; problems appended to errors (file:line:col).
void readDisturbanceList(YamlReader& top, const std::string& file, const sim::Environment& environment,
                         std::vector<sim::MagDisturbance>& disturbances, std::vector<std::string>& errors);

/// What the simulated handling depends on (simulation, gravity, motion, handling seed) as text:
/// scenarios with equal texts have the same MuJoCo truth before the field and the disturbances.
std::string handlingText(const Scenario& scenario);

/// handlingText() plus everything the sensor stream depends on (environment, disturbances,
/// sensor, sensor seed): scenarios with equal texts have the same measurement.
std::string deviceText(const Scenario& scenario);

/// Reads and parses a scenario file (InputError if it cannot be read).
Scenario loadScenario(const std::filesystem::path& path);

/// The fully resolved scenario as YAML (every parameter, in YAML units, with unit comments);
/// parseScenario() of it gives back the same configuration.
std::string resolvedYaml(const Scenario& scenario);

/// Markdown documentation of every scenario key: unit, default, valid range, meaning.
std::string parametersMarkdown();

}  // namespace imubench::app

#pragma once
// What sweep and Monte Carlo specs share: a name, a base scenario (a file named relative to the
// spec, or a map inline), the estimators to run, and the spec's identity for merging shards.
//
//   name: mc_paper_desk_rotation          # required, [A-Za-z0-9_-]+: results/<name>/
//   description: "..."                    # optional
//   scenario: paper_desk_rotation_9axis.yaml   # or an inline scenario map
//   estimators: [paper, mahony9_ellipsoid]     # optional: a subset of the scenario's, by name
//
// The readers are pure functions (text in, a validated spec or InputError out): a file a spec
// names is read through a ReadFile, which tests and fuzzers replace.

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "imubench/app/scenario.hpp"
#include "imubench/app/scenario_template.hpp"
#include "imubench/app/yaml_reader.hpp"

namespace imubench::app {

/// The text of a file a spec names, or nullopt if it cannot be read.
using ReadFile = std::function<std::optional<std::string>(const std::filesystem::path&)>;

/// ReadFile of the file system.
std::optional<std::string> readFileFromDisk(const std::filesystem::path& path);

struct BatchBase {
  std::string name;           ///< names the results folder
  std::string description;
  std::string scenario_file;  ///< the base scenario's file as read; empty when inline
  Scenario scenario;          ///< the base, with only the estimators the spec selects
  std::string digest;         ///< identifies the batch: a hash of the spec text and the resolved base
};

/// Reads name, description, scenario and estimators from a spec's top map (spec_file: the spec's
/// path, for messages and for a relative scenario path). Problems are appended to errors; the
/// base is left default if it cannot be read.
void readBatchBase(YamlReader& top, const std::string& spec_text, const std::string& spec_file,
                   const ReadFile& read, BatchBase& base, std::vector<std::string>& errors);

/// Parses spec text with loadYaml() (InputError "file:line:col: ..." if it is not one YAML document) and
/// checks that it is a map.
YAML::Node loadSpecYaml(const std::string& text, const std::string& file, const char* what);

/// A path key of a spec item resolved in the base: nullopt (error recorded at the node) if the
/// path is malformed or leads nowhere.
struct SpecPath {
  TreePath path;
  ResolvedPath resolved;
  std::string where;  ///< "file:line:col: " of the path's node
};
std::optional<SpecPath> readSpecPath(const YAML::Node& node, const std::string& key_path, const std::string& file,
                                     const ScenarioTemplate& base, std::vector<std::string>& errors);

/// A value as flow YAML that reads back to the same doubles: a number, [a, b, c] or [[...], ...].
std::string numbersYaml(const std::vector<double>& values, std::size_t rows, std::size_t cols);

/// The numbers of a numeric value (a number, a list of numbers, or a list of such lists), row-major,
/// with its shape: rows = 0 for a number, cols = 0 for a flat list. nullopt if not numeric.
struct NumericValue {
  std::vector<double> values;
  std::size_t rows = 0, cols = 0;
  /// "", "[i]" or "[i][j]": the suffix naming element k.
  std::string elementSuffix(std::size_t k) const;
};
std::optional<NumericValue> numericValue(const YAML::Node& node);

/// Up to three names from `candidates` nearest to `name` (edit distance), for "did you mean".
std::string nearestNames(const std::string& name, const std::vector<std::string>& candidates);

/// Checks a metric name of a gate or objective against those the runs can have (possibleMetrics).
/// Returns "" if it exists, else the reason.
std::string unknownMetricReason(const std::string& metric, const Scenario& base,
                                const std::vector<std::string>& possible);

/// 16 hex digits of the FNV-1a 64 hash of text.
std::string digestHex(std::string_view text);

}  // namespace imubench::app

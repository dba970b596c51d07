#pragma once
// Scenarios derived from a base by overrides, the way sweeps and Monte Carlo batches make their
// runs: values are set at tree paths (tree_path.hpp) in the base's resolved YAML, and the result
// goes through the one scenario validator (parseScenario) and the preflight check of a run
// (preflight.hpp), so a derived scenario is checked exactly like a file given to `imubench run`.
// Its problems are reported at the spec position of the override that caused them (the base
// itself has been validated), e.g.
//   mc.yaml:21:5: draw 17: sensor.mag.soft_iron = [[0, 0, 0], ...]: must be invertible (...)

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include "imubench/app/preflight.hpp"
#include "imubench/app/scenario.hpp"
#include "imubench/app/tree_path.hpp"

namespace imubench::app {

/// One value to set, and where the spec asks for it.
struct Override {
  std::string index_path;  ///< ResolvedPath::index_path of the key
  YAML::Node value;        ///< the new value
  std::string source;      ///< "spec.yaml:12:5: ", prefix of the messages this override causes
};

class ScenarioTemplate {
 public:
  /// base must be valid (parsed by parseScenario).
  explicit ScenarioTemplate(const Scenario& base);

  /// Resolves a spec's path in the base. handling_seed and sensor_seed resolve even where the
  /// base leaves them unset (to the seed they take from `seed`).
  std::optional<ResolvedPath> resolve(const TreePath& path, std::string* error) const;

  /// The base with the overrides applied, validated and passed by preflightProblems() under
  /// limits. Throws InputError, every message at the source of the override whose path is
  /// nearest the key the message names, after `context` (e.g. "draw 17: ").
  Scenario instantiate(std::span<const Override> overrides, const std::string& context,
                       const RunLimits& limits) const;

  const Scenario& base() const { return base_; }

 private:
  Scenario base_;
  YAML::Node tree_;  ///< the resolved YAML of base_
};

/// A YAML value node from text (a number formatted to round-trip, a flow list, ...).
YAML::Node yamlValue(const std::string& text);

}  // namespace imubench::app

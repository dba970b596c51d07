#include "imubench/app/replay_config.hpp"

#include <yaml-cpp/yaml.h>


#include "imubench/app/config_names.hpp"
#include "imubench/app/errors.hpp"
#include "imubench/app/estimator_list.hpp"
#include "imubench/app/log_layout_yaml.hpp"
#include "imubench/app/params_doc.hpp"
#include "imubench/app/yaml_reader.hpp"
#include "imubench/app/yaml_writer.hpp"

namespace imubench::app {

ReplayConfig defaultReplayConfig() {
  ReplayConfig config;
  for (const std::string_view type_name : estimatorTypeNames()) {
    EstimatorSpec spec;
    spec.name = type_name;
    spec.type = *estimatorTypeFromName(type_name);
    if (spec.fixedCalibration() == nullptr) config.estimators.push_back(std::move(spec));
  }
  return config;
}

ReplayConfig parseReplayConfig(const std::string& yaml_text, const std::string& file) {
  const YAML::Node root = loadYaml(yaml_text, file);
  std::vector<std::string> errors;
  if (!root.IsMap()) {
    throw InputError(locate(file, root.Mark()) + "a replay config must be a YAML map (estimators:, log:, ...)");
  }
  ReplayConfig config;
  YamlReader top(root, "", file, errors);
  config.visitHeader(top);
  if (!validName(config.name, true)) {
    const YAML::Node* name = top.take("name");
    errors.push_back((name != nullptr ? locate(file, name->Mark()) : top.where()) + "name = \"" + config.name +
                     "\": letters, digits, _ or -");
  }
  const YAML::Node* log = top.take("log");
  config.log = readLogLayout(log != nullptr ? *log : YAML::Node(), file, errors);
  config.estimators = readEstimatorList(top, file, errors);
  top.reportUnknownKeys();
  // a replay has no hand-held window to fit an ellipsoid on
  const YAML::Node* list = top.take("estimators");
  for (std::size_t i = 0; list != nullptr && list->IsSequence() && i < list->size(); ++i) {
    const YAML::Node item = (*list)[i];
    // an item without `type` (reported above) gives an invalid node, whose IsScalar() throws
    const YAML::Node type = item.IsMap() ? item["type"] : YAML::Node();
    if (!type.IsDefined() || !type.IsScalar()) continue;
    const auto parsed = estimatorTypeFromName(type.Scalar());
    if (!parsed || EstimatorSpec{"", *parsed}.fixedCalibration() == nullptr) continue;
    errors.push_back(locate(file, type.Mark()) + "estimators[" + std::to_string(i) + "].type = " + type.Scalar() +
                     ": needs the ellipsoid fit of a simulated run's hand-held window, which a replay does not have "
                     "(use the _raw type)");
  }
  if (!errors.empty()) throw InputError(errors);
  return config;
}

ReplayConfig loadReplayConfig(const std::filesystem::path& path) {
  return parseReplayConfig(readConfigText(path, "config"), path.string());
}

std::string resolvedReplayYaml(const ReplayConfig& config) {
  ReplayConfig c = config;  // visit() is non-const
  std::string out =
      "# Resolved replay config: every parameter with the value this replay used (YAML units).\n"
      "# `imubench replay LOG --config` of this file reproduces the replay.\n";
  YamlWriter top(out, 0);
  c.visitHeader(top);
  writeLogLayout(out, c.log);
  const ReplayEnvironment& e = c.environment;
  if (e.gravity_mps2 && e.field_magnitude_uT && e.declination_rad) {
    const KnownEnvironment env{*e.gravity_mps2, *e.field_magnitude_uT, *e.declination_rad};
    writeEstimatorList(out, c.estimators, &env);
  } else {
    writeEstimatorList(out, c.estimators);
  }
  return out;
}

std::string replayParametersMarkdown() {
  ReplayConfig defaults;
  std::vector<ParamDoc> rows;
  ParamsDocVisitor visitor("", rows);
  defaults.visitHeader(visitor);
  return "### Top level, `checks`, `evaluation`\n\n" + markdownTable(rows) +
         "\n`log:` is described above; `estimators:` is a scenario's list (scenarios/README.md), without the "
         "`*_ellipsoid` types.\n";
}

}  // namespace imubench::app

#include "imubench/app/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <type_traits>
#include <utility>
#include <variant>

#include "imubench/app/config_names.hpp"
#include "imubench/app/errors.hpp"
#include "imubench/app/estimator_list.hpp"
#include "imubench/app/params_doc.hpp"
#include "imubench/app/recorded_motion.hpp"
#include "imubench/app/yaml_reader.hpp"
#include "imubench/app/yaml_writer.hpp"
#include "imubench/sim/sensor_timing.hpp"

namespace imubench::app {
namespace {

class ScenarioParser {
 public:
  ScenarioParser(std::string file) : file_(std::move(file)) {}

  Scenario parse(const YAML::Node& root) {
    Scenario s;
    if (!root.IsMap()) {
      errors_.push_back(locate(file_, root.Mark()) + "a scenario must be a YAML map (name:, motion:, ...)");
      throw InputError(errors_);
    }
    YamlReader top(root, "", file_, errors_);
    s.visitHeader(top);
    if (!validName(s.name, true) || s.name.size() > kMaxNameChars) {
      const YAML::Node* name = top.take("name");
      const std::string where = name != nullptr ? locate(file_, name->Mark()) : top.where();
      errors_.push_back(where + "name = \"" + printable(s.name) + "\": required, letters, digits, _ or -, at most " +
                        std::to_string(kMaxNameChars) + " characters (it names the results folder)");
    }
    checkTimingAgainstSampleRate(top, s);
    readMotion(top, s);
    readDisturbances(top, s.environment, s.disturbances);
    s.estimators = readEstimatorList(top, file_, errors_);
    for (EstimatorSpec& spec : s.estimators) spec.applyEnvironment(s.environment.known());
    top.reportUnknownKeys();
    if (!errors_.empty()) throw InputError(errors_);
    return s;
  }

  /// Optional: absent or [] is the undisturbed Earth field. Needs the environment read first.
  void readDisturbances(YamlReader& top, const sim::Environment& environment,
                        std::vector<sim::MagDisturbance>& disturbances) {
    const YAML::Node* list = top.take("disturbances");
    if (list == nullptr || (list->IsSequence() && list->size() == 0)) return;
    const std::size_t before = errors_.size();
    readList(*list, "disturbances", disturbances);
    if (errors_.size() != before) return;  // cross-item rules only on a well-formed list
    std::vector<std::string> problems;
    sim::validateDisturbances(disturbances, environment, "disturbances", problems);
    for (const auto& p : problems) errors_.push_back(locate(file_, list->Mark()) + p);
  }

  const std::vector<std::string>& errors() const { return errors_; }

 private:
  /// The sensor timing rules that need the sample rate, which another group holds; checked here
  /// so they are input errors before anything runs rather than a failed run.
  void checkTimingAgainstSampleRate(YamlReader& top, const Scenario& s) {
    if (!(s.simulation.sample_rate_hz > 0.0)) return;  // reported by its own range check
    const double dt_s = 1.0 / s.simulation.sample_rate_hz;
    const YAML::Node* sensor = top.take("sensor");
    for (const auto& p : sim::timingProblems(s.sensor.timing, dt_s, dt_s, "sensor.timing")) {
      errors_.push_back((sensor != nullptr ? locate(file_, sensor->Mark()) : top.where()) + p);
    }
  }

  /// One item of a list of tagged maps: checks it is a map with a known `type`, emplaces that
  /// alternative and reads its fields (and, for a repeat block, its phases).
  template <class Variant>
  bool readStep(const YAML::Node& item, const std::string& path, Variant& out) {
    if (!item.IsMap()) {
      errors_.push_back(locate(file_, item.Mark()) + path + " = " + showNode(item) +
                        ": expected a map {type: ..., ...}");
      return false;
    }
    YamlReader reader(item, path, file_, errors_);
    const YAML::Node* type = reader.take("type");
    std::string name;
    if (type == nullptr) {
      errors_.push_back(reader.where() + path + ".type: missing (one of: " +
                        typeList<Variant>(indicesOf<Variant>()) + ")");
      return false;
    }
    if (!reader.scalarText(*type, "type", name)) return false;
    if (!emplaceByType(out, name, indicesOf<Variant>())) {
      reader.error(*type, "type", "must be one of: " + typeList<Variant>(indicesOf<Variant>()));
      return false;
    }
    std::visit(
        [&](auto& phase) {
          phase.visit(reader);
          if constexpr (std::is_same_v<std::decay_t<decltype(phase)>, sim::RepeatBlock>) {
            readPhaseList(reader, path + ".phases", phase.phases);
          }
        },
        out);
    reader.reportUnknownKeys();
    return true;
  }

  template <class Step>
  void readList(const YAML::Node& list, const std::string& path, std::vector<Step>& steps) {
    if (!list.IsSequence() || list.size() == 0) {
      errors_.push_back(locate(file_, list.Mark()) + path + " = " + showNode(list) +
                        ": expected a non-empty list of {type: ..., ...}");
      return;
    }
    for (std::size_t i = 0; i < list.size(); ++i) {
      Step step;
      if (readStep(list[i], path + "[" + std::to_string(i) + "]", step)) steps.push_back(std::move(step));
    }
  }

  void readPhaseList(YamlReader& block, const std::string& path, std::vector<sim::BasicPhase>& phases) {
    const YAML::Node* list = block.take("phases");
    if (list == nullptr) {
      errors_.push_back(block.where() + path + ": missing (the phases of one cycle)");
      return;
    }
    readList(*list, path, phases);
  }

  void readMotion(YamlReader& top, Scenario& s) {
    sim::MotionScript& motion = s.motion;
    const YAML::Node* list = top.take("motion");
    if (list == nullptr) {
      errors_.push_back(top.where() + "motion: missing (a list of phases)");
      return;
    }
    const std::size_t before = errors_.size();
    readList(*list, "motion", motion.steps);
    if (errors_.size() != before) return;  // cross-step rules only on a well-formed script
    std::vector<std::string> problems;
    loadRecordedMotion(motion, file_, s.simulation.sample_rate_hz, problems);
    if (problems.empty()) motion.validate("motion", problems);  // (a log that failed to load says why)
    // MotionScript names its list "steps"; in YAML the list is the value of motion: itself
    const std::string struct_path = "motion.steps";
    for (auto p : problems) {
      if (p.rfind(struct_path, 0) == 0) p.replace(0, struct_path.size(), "motion");
      errors_.push_back(locate(file_, list->Mark()) + p);
    }
  }

  std::string file_;
  std::vector<std::string> errors_;
};

/// Writes one tagged list item (a phase) and, for a repeat block, its phases.
template <class Variant>
void writeStep(std::string& out, int indent, Variant& step) {
  std::visit(
      [&](auto& phase) {
        using PhaseT = std::decay_t<decltype(phase)>;
        YamlWriter item(out, indent, true);
        item.line("type", PhaseT::kType, "");
        phase.visit(item);
        if constexpr (std::is_same_v<PhaseT, sim::RepeatBlock>) {
          item.line("phases", "", "one cycle");
          for (auto& inner : phase.phases) writeStep(out, indent + 4, inner);
        }
      },
      step);
}

template <class Variant, std::size_t... I>
void documentSteps(std::string& md, const std::string& path, std::index_sequence<I...>) {
  (
      [&] {
        using PhaseT = std::variant_alternative_t<I, Variant>;
        md += std::string("\n#### `type: ") + PhaseT::kType + "`\n\n";
        md += markdownTable(documentParams<PhaseT>(path));
      }(),
      ...);
}

}  // namespace

Scenario parseScenario(const std::string& yaml_text, const std::string& file) {
  Scenario scenario = ScenarioParser(file).parse(loadYaml(yaml_text, file));
  scenario.source = file;
  return scenario;
}

Scenario parseScenario(const YAML::Node& root, const std::string& file) { return ScenarioParser(file).parse(root); }

void readDisturbanceList(YamlReader& top, const std::string& file, const sim::Environment& environment,
                         std::vector<sim::MagDisturbance>& disturbances, std::vector<std::string>& errors) {
  ScenarioParser parser(file);
  parser.readDisturbances(top, environment, disturbances);
  errors.insert(errors.end(), parser.errors().begin(), parser.errors().end());
}

std::string handlingText(const Scenario& scenario) {
  Scenario s = scenario;  // visit() is non-const
  std::string out;
  YamlWriter top(out, 0);
  top.group("simulation", s.simulation);
  top.value({"gravity_mps2", "", 1.0, Range::any(), ""}, s.environment.gravity_mps2);
  top.value({"handling_seed", "", 1.0, Range::any(), ""}, s.handlingSeed());
  top.line("motion", "", "");
  for (auto& step : s.motion.steps) writeStep(out, 4, step);
  return out;
}

std::string deviceText(const Scenario& scenario) {
  Scenario s = scenario;
  std::string out = handlingText(s);
  YamlWriter top(out, 0);
  top.group("environment", s.environment);
  top.line("disturbances", "", "");
  for (auto& disturbance : s.disturbances) writeStep(out, 4, disturbance);
  top.group("sensor", s.sensor);
  top.value({"sensor_seed", "", 1.0, Range::any(), ""}, s.sensorSeed());
  return out;
}

Scenario loadScenario(const std::filesystem::path& path) {
  return parseScenario(readConfigText(path, "scenario"), path.string());
}

std::string resolvedYaml(const Scenario& scenario) {
  Scenario s = scenario;  // visit() is non-const
  std::string out =
      "# Resolved scenario: every parameter with the value this run used (YAML units).\n"
      "# `imubench run` of this file reproduces the run.\n";
  YamlWriter top(out, 0);
  s.visitHeader(top);
  top.line("motion", "", "");
  for (auto& step : s.motion.steps) writeStep(out, 4, step);
  top.line("disturbances", s.disturbances.empty() ? "[]" : "",
           "labelled magnetic disturbances; bit i of truth.csv's disturbance column = item i");
  for (auto& disturbance : s.disturbances) writeStep(out, 4, disturbance);
  const KnownEnvironment env = s.environment.known();
  writeEstimatorList(out, s.estimators, &env);
  return out;
}

std::string parametersMarkdown() {
  std::string md;
  Scenario defaults;
  md += "### Top level, `simulation`, `environment`, `sensor`, `evaluation`\n\n";
  std::vector<ParamDoc> rows;
  ParamsDocVisitor top("", rows);
  defaults.visitHeader(top);
  md += markdownTable(rows);
  md += "\n### `motion`: a list of phases, each `{type: <name>, ...}`\n";
  documentSteps<sim::MotionStep>(md, "motion[]", indicesOf<sim::MotionStep>());
  md += "\n`repeat` also takes `phases:`, a list of the phases above (not `repeat`): one cycle.\n";
  md += "\n### `disturbances`: an optional list of magnetic disturbances, each `{type: <name>, ...}`\n";
  md += "\nAt most 8, windows may overlap. Bit i of truth.csv's `disturbance` column is set while item i's window "
        "[start_s, end_s] contains t. Field changes are in W (ENU); see sim/mag_disturbance.hpp for the model.\n";
  documentSteps<sim::MagDisturbance>(md, "disturbances[]", indicesOf<sim::MagDisturbance>());
  md += estimatorListMarkdown();
  return md;
}

}  // namespace imubench::app

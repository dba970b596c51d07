#include "imubench/app/scenario_template.hpp"

#include <algorithm>
#include <cctype>

#include "imubench/app/errors.hpp"

namespace imubench::app {
namespace {

/// The file label of derived scenarios in the validator's messages, which instantiate() replaces.
constexpr std::string_view kDerived = "(derived scenario)";

/// Optional top-level keys a spec may set though the base leaves them unset.
bool optionalSeedKey(const TreePath& path) {
  return path.steps.size() == 1 && path.steps[0].kind == TreePath::Step::Kind::kKey &&
         (path.steps[0].key == "handling_seed" || path.steps[0].key == "sensor_seed");
}

/// "key.path = value: reason" of a validator message (its "file:line:col: " removed).
std::string_view messageBody(std::string_view message) {
  if (message.substr(0, kDerived.size()) != kDerived) return message;
  std::size_t i = kDerived.size();
  // ":line:col" if the node had a position
  while (i < message.size() && message[i] == ':' && i + 1 < message.size() &&
         std::isdigit(static_cast<unsigned char>(message[i + 1])) != 0) {
    ++i;
    while (i < message.size() && std::isdigit(static_cast<unsigned char>(message[i])) != 0) ++i;
  }
  if (message.substr(i, 2) == ": ") i += 2;
  return message.substr(i);
}

/// How many leading characters of a and b agree, cut back to a whole path component.
std::size_t commonPathLength(std::string_view a, std::string_view b) {
  std::size_t n = 0;
  while (n < a.size() && n < b.size() && a[n] == b[n]) ++n;
  if ((n == a.size() || a[n] == '.' || a[n] == '[') && (n == b.size() || b[n] == '.' || b[n] == '[')) return n;
  while (n > 0 && a[n - 1] != '.' && a[n - 1] != '[') --n;
  return n;
}

/// The override a problem with key path `key` is due to: one whose path contains the key or lies
/// under it, else the one sharing the longest path prefix with it (a cross-field rule).
const Override& culprit(std::span<const Override> overrides, std::string_view key) {
  const Override* best = &overrides.front();
  std::size_t best_length = 0;
  for (const Override& o : overrides) {
    if (pathWithin(key, o.index_path) || pathWithin(o.index_path, key)) return o;
    const std::size_t length = commonPathLength(key, o.index_path);
    if (length > best_length) {
      best = &o;
      best_length = length;
    }
  }
  return *best;
}

/// Messages of the validator or the preflight check, each at the source of its culprit override.
std::vector<std::string> atOverrides(std::span<const Override> overrides, const std::string& context,
                                     const std::vector<std::string>& messages) {
  std::vector<std::string> located;
  for (const std::string& m : messages) {
    const std::string_view body = messageBody(m);
    const std::string_view key = body.substr(0, body.find_first_of(" :"));
    located.push_back(culprit(overrides, key).source + context + std::string(body));
  }
  return located;
}

/// Where a path leads in a tree that is being edited (mutable nodes).
YAML::Node nodeAt(YAML::Node root, const std::string& index_path) {
  std::string error;
  const auto path = parseTreePath(index_path, &error);
  const auto resolved = path ? resolveTreePath(root, *path, &error) : std::nullopt;
  return resolved ? resolved->node : YAML::Node();
}

/// True if `key` (an index path) holds a value the overrides or the base's own file set, rather
/// than one the base derived from its environment: an override sets it when its path is the key,
/// or an ancestor whose new value holds the key (a later override decides over an earlier one).
bool keySet(std::string_view key, bool set_in_base, std::span<const Override> overrides) {
  std::string error;
  const auto key_path = parseTreePath(key, &error);
  bool set = set_in_base;
  for (const Override& o : overrides) {
    if (!pathWithin(key, o.index_path)) continue;
    const auto o_path = parseTreePath(o.index_path, &error);
    if (!key_path || !o_path) continue;
    TreePath below;
    below.steps.assign(key_path->steps.begin() + static_cast<std::ptrdiff_t>(o_path->steps.size()),
                       key_path->steps.end());
    set = below.steps.empty() || resolveTreePath(o.value, below, &error).has_value();
  }
  return set;
}

/// The rule of a scenario file for a derived one: its estimators' environment parameters follow
/// the derived environment (a draw's declination, field, gravity) unless the base's file or an
/// override set them. The base's resolved YAML states every value, so the parser took them all
/// as set.
void followEnvironment(Scenario& derived, const Scenario& base, std::span<const Override> overrides) {
  for (std::size_t i = 0; i < derived.estimators.size(); ++i) {
    EstimatorSpec& spec = derived.estimators[i];
    const EstimatorSpec* before =
        i < base.estimators.size() && base.estimators[i].name == spec.name ? &base.estimators[i] : nullptr;
    std::vector<std::string> set;
    for (const EnvironmentParam& p : spec.environmentParams()) {
      const bool set_in_base = before != nullptr && std::find(before->environment_keys_set.begin(),
                                                              before->environment_keys_set.end(),
                                                              p.key) != before->environment_keys_set.end();
      if (keySet("estimators" + indexSuffix(i) + ".params." + p.key, set_in_base, overrides)) set.push_back(p.key);
    }
    spec.environment_keys_set = std::move(set);
    spec.applyEnvironment(derived.environment.known());
  }
}

}  // namespace

YAML::Node yamlValue(const std::string& text) { return YAML::Load(text); }

ScenarioTemplate::ScenarioTemplate(const Scenario& base) : base_(base), tree_(YAML::Load(resolvedYaml(base))) {}

std::optional<ResolvedPath> ScenarioTemplate::resolve(const TreePath& path, std::string* error) const {
  if (optionalSeedKey(path) && !tree_[path.steps[0].key].IsDefined()) {
    const std::uint64_t seed = path.steps[0].key == "handling_seed" ? base_.handlingSeed() : base_.sensorSeed();
    return ResolvedPath{YAML::Node(std::to_string(seed)), path.steps[0].key};
  }
  return resolveTreePath(tree_, path, error);
}

Scenario ScenarioTemplate::instantiate(std::span<const Override> overrides, const std::string& context,
                                       const RunLimits& limits) const {
  YAML::Node tree = YAML::Clone(tree_);
  for (const Override& o : overrides) {
    if (o.index_path == "handling_seed" || o.index_path == "sensor_seed") {
      tree[o.index_path] = o.value;  // may be absent from the resolved base
      continue;
    }
    YAML::Node at = nodeAt(tree, o.index_path);
    if (!at.IsDefined()) throw InputError(o.source + context + o.index_path + ": no such key (internal error)");
    at = o.value;  // assigns in place: `at` refers into the tree
  }
  Scenario scenario;
  try {
    scenario = parseScenario(tree, std::string(kDerived));
    followEnvironment(scenario, base_, overrides);
  } catch (const InputError& e) {
    if (overrides.empty()) throw;
    throw InputError(atOverrides(overrides, context, e.messages()));
  }
  std::vector<std::string> problems = preflightProblems(scenario, limits);
  if (problems.empty()) return scenario;
  if (overrides.empty()) {
    for (auto& p : problems) p = base_.source + ": " + context + p;
    throw InputError(problems);
  }
  throw InputError(atOverrides(overrides, context, problems));
}

}  // namespace imubench::app

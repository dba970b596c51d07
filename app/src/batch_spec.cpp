#include "imubench/app/batch_spec.hpp"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <sstream>

#include "imubench/app/errors.hpp"
#include "imubench/app/format.hpp"
#include "imubench/app/run_metrics.hpp"

namespace imubench::app {
namespace {

bool validBatchName(const std::string& name) {
  return !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '-';
  });
}

std::string nameList(const std::vector<EstimatorSpec>& specs) {
  std::string s;
  for (const auto& e : specs) s += (s.empty() ? "" : ", ") + e.name;
  return s;
}

std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

/// Selects the spec's estimators (in the spec's order) from the base.
void selectEstimators(YamlReader& top, const std::string& file, Scenario& base, std::vector<std::string>& errors) {
  const YAML::Node* list = top.take("estimators");
  if (list == nullptr) return;
  if (!list->IsSequence() || list->size() == 0) {
    errors.push_back(locate(file, list->Mark()) + "estimators = " + showNode(*list) +
                     ": expected a non-empty list of the scenario's estimator names");
    return;
  }
  std::vector<EstimatorSpec> selected;
  for (std::size_t i = 0; i < list->size(); ++i) {
    const YAML::Node item = (*list)[i];
    const std::string key = "estimators[" + std::to_string(i) + "]";
    const auto found = std::find_if(base.estimators.begin(), base.estimators.end(),
                                    [&](const EstimatorSpec& e) { return item.IsScalar() && e.name == item.Scalar(); });
    if (found == base.estimators.end()) {
      errors.push_back(locate(file, item.Mark()) + key + " = " + showNode(item) +
                       ": not an estimator of the scenario (its estimators: " + nameList(base.estimators) + ")");
    } else if (std::any_of(selected.begin(), selected.end(), [&](const auto& e) { return e.name == found->name; })) {
      errors.push_back(locate(file, item.Mark()) + key + " = " + showNode(item) + ": listed twice");
    } else {
      selected.push_back(*found);
    }
  }
  if (selected.size() == list->size()) base.estimators = std::move(selected);
}

}  // namespace

std::optional<std::string> readFileFromDisk(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) return std::nullopt;
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

YAML::Node loadSpecYaml(const std::string& text, const std::string& file, const char* what) {
  // the scenario reader's loader: one document, no quote left open, nothing yaml-cpp would loop on
  const YAML::Node root = loadYaml(text, file);
  if (!root.IsMap()) throw InputError(locate(file, root.Mark()) + what + " must be a YAML map (name:, scenario:, ...)");
  return root;
}

void readBatchBase(YamlReader& top, const std::string& spec_text, const std::string& spec_file, const ReadFile& read,
                   BatchBase& base, std::vector<std::string>& errors) {
  top.value({"name", "-", 1.0, Range::any(), ""}, base.name);
  top.value({"description", "-", 1.0, Range::any(), ""}, base.description);
  const YAML::Node* name = top.take("name");
  if (!validBatchName(base.name)) {
    errors.push_back((name != nullptr ? locate(spec_file, name->Mark()) : top.where()) + "name = \"" + base.name +
                     "\": required, letters, digits, _ or -");
  }
  const YAML::Node* scenario = top.take("scenario");
  bool have_base = false;
  if (scenario == nullptr) {
    errors.push_back(top.where() + "scenario: missing (a scenario file, relative to this file, or an inline map)");
  } else if (scenario->IsMap()) {
    try {
      base.scenario = parseScenario(*scenario, spec_file);
      have_base = true;
    } catch (const InputError& e) {
      errors.insert(errors.end(), e.messages().begin(), e.messages().end());
    }
  } else if (scenario->IsScalar() && !scenario->Scalar().empty()) {
    std::filesystem::path path(scenario->Scalar());
    if (path.is_relative()) path = std::filesystem::path(spec_file).parent_path() / path;
    base.scenario_file = path.lexically_normal().string();
    const std::optional<std::string> text = read(path);
    if (!text) {
      errors.push_back(locate(spec_file, scenario->Mark()) + "scenario = " + showNode(*scenario) + ": cannot read " +
                       base.scenario_file + " (does it exist?)");
    } else {
      try {
        base.scenario = parseScenario(*text, base.scenario_file);
        have_base = true;
      } catch (const InputError& e) {
        errors.insert(errors.end(), e.messages().begin(), e.messages().end());
      }
    }
  } else {
    errors.push_back(locate(spec_file, scenario->Mark()) + "scenario = " + showNode(*scenario) +
                     ": expected a scenario file name or an inline scenario map");
  }
  if (!have_base) {
    top.take("estimators");
    return;
  }
  selectEstimators(top, spec_file, base.scenario, errors);
  for (const auto& e : base.scenario.estimators) {
    if (reservedMetricPrefix(e.name)) {
      errors.push_back((scenario != nullptr ? locate(spec_file, scenario->Mark()) : top.where()) + "estimator name " +
                       e.name + ": reserved in batches (it prefixes the run's own figures); rename it");
    }
  }
  base.digest = digestHex(spec_text + '\0' + resolvedYaml(base.scenario));
}

std::optional<SpecPath> readSpecPath(const YAML::Node& node, const std::string& key_path, const std::string& file,
                                     const ScenarioTemplate& base, std::vector<std::string>& errors) {
  SpecPath p;
  p.where = locate(file, node.Mark());
  if (!node.IsScalar()) {
    errors.push_back(p.where + key_path + " = " + showNode(node) + ": expected a key path, e.g. sensor.gyro.turn_on_bias_dps");
    return std::nullopt;
  }
  std::string error;
  const auto path = parseTreePath(node.Scalar(), &error);
  const auto resolved = path ? base.resolve(*path, &error) : std::nullopt;
  if (!resolved) {
    errors.push_back(p.where + key_path + " = " + node.Scalar() + ": " + error);
    return std::nullopt;
  }
  p.path = *path;
  p.resolved = *resolved;
  return p;
}

std::string numbersYaml(const std::vector<double>& values, std::size_t rows, std::size_t cols) {
  if (rows == 0) return values.empty() ? "0" : formatDouble(values[0]);
  std::string s = "[";
  const std::size_t per_row = cols == 0 ? values.size() : cols;
  for (std::size_t r = 0; r < (cols == 0 ? 1 : rows); ++r) {
    if (r > 0) s += ", ";
    if (cols > 0) s += "[";
    for (std::size_t c = 0; c < per_row; ++c) {
      if (c > 0) s += ", ";
      s += formatDouble(values[r * per_row + c]);
    }
    if (cols > 0) s += "]";
  }
  return s + "]";
}

std::string NumericValue::elementSuffix(std::size_t k) const {
  if (rows == 0) return "";
  if (cols == 0) return indexSuffix(k);
  return indexSuffix(k / cols) + indexSuffix(k % cols);
}

std::optional<NumericValue> numericValue(const YAML::Node& node) {
  const auto number = [](const YAML::Node& n, double& x) {
    return n.IsScalar() && n.Tag() != "!" && parseDouble(n.Scalar(), x);
  };
  NumericValue v;
  double x = 0.0;
  if (number(node, x)) {
    v.values = {x};
    return v;
  }
  if (!node.IsSequence() || node.size() == 0) return std::nullopt;
  v.rows = node.size();
  for (std::size_t r = 0; r < node.size(); ++r) {
    const YAML::Node row = node[r];
    if (number(row, x)) {
      if (v.cols > 0) return std::nullopt;
      v.values.push_back(x);
      continue;
    }
    if (!row.IsSequence() || row.size() == 0 || (r > 0 && v.cols != row.size()) || (r > 0 && v.cols == 0)) {
      return std::nullopt;
    }
    v.cols = row.size();
    for (std::size_t c = 0; c < row.size(); ++c) {
      if (!number(row[c], x)) return std::nullopt;
      v.values.push_back(x);
    }
  }
  return v;
}

std::string nearestNames(const std::string& name, const std::vector<std::string>& candidates) {
  std::vector<std::pair<std::size_t, std::string>> ranked;
  for (const auto& c : candidates) ranked.emplace_back(editDistance(name, c), c);
  std::stable_sort(ranked.begin(), ranked.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::string s;
  for (std::size_t i = 0; i < ranked.size() && i < 3; ++i) s += (s.empty() ? "" : ", ") + ranked[i].second;
  return s;
}

std::string unknownMetricReason(const std::string& metric, const Scenario& base, const std::vector<std::string>& possible) {
  if (std::find(possible.begin(), possible.end(), metric) != possible.end()) return "";
  const std::string estimator = metric.substr(0, metric.find('.'));
  const bool known_estimator =
      reservedMetricPrefix(estimator) ||
      std::any_of(base.estimators.begin(), base.estimators.end(), [&](const auto& e) { return e.name == estimator; });
  if (!known_estimator) {
    return "no estimator '" + estimator + "' in the batch (estimators: " + nameList(base.estimators) +
           "; also ellipsoid_fit and run)";
  }
  std::vector<std::string> own;
  for (const auto& p : possible) {
    if (p.starts_with(estimator + ".")) own.push_back(p.substr(estimator.size() + 1));
  }
  return estimator + " has no metric '" + metric.substr(estimator.size() + 1) + "' (nearest: " +
         nearestNames(metric.substr(estimator.size() + 1), own) + "; every name: docs/metrics.md)";
}

std::string digestHex(std::string_view text) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  static const char* kHex = "0123456789abcdef";
  std::string s(16, '0');
  for (int i = 15; i >= 0; --i, h >>= 4) s[static_cast<std::size_t>(i)] = kHex[h & 0xf];
  return s;
}

}  // namespace imubench::app

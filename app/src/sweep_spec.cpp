#include "imubench/app/sweep_spec.hpp"

#include <cmath>
#include <set>

#include "imubench/app/errors.hpp"
#include "imubench/app/format.hpp"
#include "imubench/app/run_metrics.hpp"
#include "imubench/sim/rng.hpp"

namespace imubench::app {
namespace {

/// The most runs (points times seeds) a sweep may have.
constexpr double kMaxRuns = 1e5;
/// Invalid points whose messages are listed before the rest are counted only.
constexpr std::size_t kBadPointsListed = 3;

/// The points of {from, to, step} or {from, to, count, scale}; false with errors recorded.
bool readRange(const YAML::Node& node, const std::string& key, const std::string& file, SweepAxis& axis,
               std::vector<std::string>& errors) {
  if (!node.IsMap()) {
    errors.push_back(locate(file, node.Mark()) + key + " = " + showNode(node) +
                     ": expected {from: ..., to: ..., step: ...} or {from: ..., to: ..., count: ..., scale: log}");
    return false;
  }
  const std::size_t before = errors.size();
  YamlReader reader(node, key, file, errors);
  double from = std::nan(""), to = std::nan(""), step = std::nan("");
  int count = -1;
  std::string scale = "linear";
  reader.value({"from", "-", 1.0, Range::any(), ""}, from);
  reader.value({"to", "-", 1.0, Range::any(), ""}, to);
  reader.value({"step", "-", 1.0, Range::any(), ""}, step);
  reader.value({"count", "-", 1.0, Range::any(), ""}, count);
  reader.value({"scale", "-", 1.0, Range::any(), ""}, scale);
  const YAML::Node* step_node = reader.take("step");
  const YAML::Node* count_node = reader.take("count");
  const YAML::Node* scale_node = reader.take("scale");
  reader.reportUnknownKeys();
  if (errors.size() != before) return false;
  const auto fail = [&](const YAML::Node* at, const std::string& why) {
    errors.push_back(locate(file, (at != nullptr ? *at : node).Mark()) + key + " = " + showNode(node) + ": " + why);
    return false;
  };
  if (std::isnan(from) || std::isnan(to)) return fail(nullptr, "needs from and to");
  if ((step_node != nullptr) == (count_node != nullptr)) return fail(nullptr, "needs exactly one of step and count");
  if (scale != "linear" && scale != "log") return fail(scale_node, "scale = " + scale + ": must be linear or log");
  axis.log = scale == "log";
  axis.range = true;
  axis.lo = std::min(from, to);
  axis.hi = std::max(from, to);
  if (axis.log && !(from > 0.0 && to > 0.0)) return fail(nullptr, "a log range needs from > 0 and to > 0");
  std::vector<double> x;
  if (step_node != nullptr) {
    if (axis.log) return fail(step_node, "a log range takes count, not step");
    if (!(step > 0.0)) return fail(step_node, "step must be > 0");
    if (to < from) return fail(nullptr, "empty range: to < from");
    const double n = std::floor((to - from) / step * (1.0 + 1e-12) + 1e-9);
    if (n + 1.0 > kMaxRuns) return fail(step_node, "more than " + formatDouble(kMaxRuns) + " points");
    for (int i = 0; i <= static_cast<int>(n); ++i) x.push_back(from + i * step);
  } else {
    if (count <= 0) return fail(count_node, "count = " + std::to_string(count) + ": empty range (count must be >= 1)");
    if (count > kMaxRuns) return fail(count_node, "more than " + formatDouble(kMaxRuns) + " points");
    if (count == 1 && from != to) return fail(count_node, "count 1 needs from == to");
    for (int i = 0; i < count; ++i) {
      const double f = count == 1 ? 0.0 : static_cast<double>(i) / (count - 1);
      x.push_back(i == count - 1 ? to : axis.log ? from * std::pow(to / from, f) : from + f * (to - from));
    }
  }
  axis.numeric = true;
  axis.x = x;
  for (double v : x) axis.values.push_back(yamlValue(formatDouble(v)));
  return true;
}

bool readAxis(const YAML::Node& item, const std::string& key, const std::string& file, const ScenarioTemplate& base,
              SweepAxis& axis, std::vector<std::string>& errors) {
  if (!item.IsMap()) {
    errors.push_back(locate(file, item.Mark()) + key + " = " + showNode(item) +
                     ": expected {path: <key>, values: [...]} or {path: <key>, range: {...}}");
    return false;
  }
  const std::size_t before = errors.size();
  YamlReader reader(item, key, file, errors);
  axis.where = locate(file, item.Mark());
  const YAML::Node* path_node = reader.take("path");
  const YAML::Node* values = reader.take("values");
  const YAML::Node* range = reader.take("range");
  reader.reportUnknownKeys();
  if (path_node == nullptr) {
    errors.push_back(axis.where + key + ".path: missing (the scenario key to sweep)");
    return false;
  }
  const auto path = readSpecPath(*path_node, key + ".path", file, base, errors);
  if (!path || errors.size() != before) return false;
  axis.path_text = path->path.text;
  axis.index_path = path->resolved.index_path;
  if ((values != nullptr) == (range != nullptr)) {
    errors.push_back(axis.where + key + ": needs exactly one of values and range");
    return false;
  }
  if (range != nullptr) return readRange(*range, key + ".range", file, axis, errors);
  if (!values->IsSequence() || values->size() == 0) {
    errors.push_back(locate(file, values->Mark()) + key + ".values = " + showNode(*values) +
                     ": expected a non-empty list of values");
    return false;
  }
  axis.numeric = true;
  for (std::size_t i = 0; i < values->size(); ++i) {
    axis.values.push_back((*values)[i]);
    const auto n = numericValue((*values)[i]);
    axis.numeric = axis.numeric && n && n->rows == 0;
    axis.x.push_back(n && n->rows == 0 ? n->values[0] : std::nan(""));
  }
  if (!axis.numeric) axis.x.assign(axis.values.size(), std::nan(""));
  return true;
}

void readSeeds(YamlReader& top, const std::string& file, SweepSpec& spec, std::vector<std::string>& errors) {
  const YAML::Node* seeds = top.take("seeds");
  if (seeds == nullptr) {
    spec.seeds = {spec.base.scenario.seed};
    return;
  }
  std::set<std::uint64_t> seen;
  if (!seeds->IsSequence() || seeds->size() == 0) {
    errors.push_back(locate(file, seeds->Mark()) + "seeds = " + showNode(*seeds) +
                     ": expected a non-empty list of seeds, e.g. [1, 2, 3]");
    return;
  }
  for (std::size_t i = 0; i < seeds->size(); ++i) {
    const YAML::Node item = (*seeds)[i];
    double x = -1.0;
    const bool number = item.IsScalar() && parseDouble(item.Scalar(), x);
    if (!number || x < 0.0 || std::floor(x) != x || x > 9007199254740992.0) {
      errors.push_back(locate(file, item.Mark()) + "seeds[" + std::to_string(i) + "] = " + showNode(item) +
                       ": expected a non-negative integer");
    } else if (!seen.insert(static_cast<std::uint64_t>(x)).second) {
      errors.push_back(locate(file, item.Mark()) + "seeds[" + std::to_string(i) + "] = " + showNode(item) +
                       ": listed twice");
    } else {
      spec.seeds.push_back(static_cast<std::uint64_t>(x));
    }
  }
}

void readSampling(YamlReader& top, const std::string& file, SweepSpec& spec, std::vector<std::string>& errors) {
  const YAML::Node* sampling = top.take("sampling");
  if (sampling == nullptr || (sampling->IsScalar() && sampling->Scalar() == "grid")) return;
  if (!sampling->IsMap()) {
    errors.push_back(locate(file, sampling->Mark()) + "sampling = " + showNode(*sampling) +
                     ": expected grid or {random: <points>, seed: <seed>}");
    return;
  }
  YamlReader reader(*sampling, "sampling", file, errors);
  int points = 0;
  reader.value({"random", "-", 1.0, Range::closed(1, kMaxRuns), "random points"}, points);
  reader.value({"seed", "-", 1.0, Range::atLeast(0), "seed of the random points"}, spec.sampling_seed);
  if (reader.take("random") == nullptr) errors.push_back(reader.where() + "sampling.random: missing (the number of points)");
  reader.reportUnknownKeys();
  spec.random_points = points > 0 ? static_cast<std::size_t>(points) : 0;
}

void readObjectives(YamlReader& top, const std::string& file, SweepSpec& spec, std::vector<std::string>& errors) {
  const YAML::Node* list = top.take("objectives");
  if (list == nullptr) {
    spec.objectives = {{"heading_rmse_deg", false, false},
                       {"inclination_rmse_deg", false, false},
                       {"final_heading_deviation_deg", true, false},
                       {"drift_rate_deg_per_min", true, false}};
    return;
  }
  if (!list->IsSequence() || list->size() == 0) {
    errors.push_back(locate(file, list->Mark()) + "objectives = " + showNode(*list) +
                     ": expected a list such as [min heading_rmse_deg, min abs(final_heading_deviation_deg)]");
    return;
  }
  const std::vector<std::string> possible = possibleMetrics(spec.base.scenario);
  for (std::size_t i = 0; i < list->size(); ++i) {
    const YAML::Node item = (*list)[i];
    const std::string key = "objectives[" + std::to_string(i) + "]";
    const std::string text = item.IsScalar() ? item.Scalar() : "";
    SweepObjective o;
    std::string rest;
    if (text.starts_with("min ")) {
      rest = text.substr(4);
    } else if (text.starts_with("max ")) {
      o.maximize = true;
      rest = text.substr(4);
    }
    if (rest.starts_with("abs(") && rest.ends_with(")")) {
      o.abs = true;
      rest = rest.substr(4, rest.size() - 5);
    }
    o.key = rest;
    if (o.key.empty() || o.key.find_first_of(" ()") != std::string::npos) {
      errors.push_back(locate(file, item.Mark()) + key + " = " + showNode(item) +
                       ": expected min <key> or max <key>, optionally abs(<key>), e.g. min abs(final_heading_deviation_deg)");
      continue;
    }
    bool known = false;
    std::vector<std::string> keys;
    for (const auto& name : possible) {
      const std::string k = name.substr(name.find('.') + 1);
      known = known || k == o.key;
      keys.push_back(k);
    }
    if (!known) {
      errors.push_back(locate(file, item.Mark()) + key + " = " + text + ": no estimator of the batch has '" + o.key +
                       "' (nearest: " + nearestNames(o.key, keys) + ")");
      continue;
    }
    spec.objectives.push_back(o);
  }
}

}  // namespace

std::string SweepObjective::text() const {
  return std::string(maximize ? "max " : "min ") + (abs ? "abs(" + key + ")" : key);
}

SweepSpec parseSweepSpec(const std::string& text, const std::string& file, const ReadFile& read) {
  const YAML::Node root = loadSpecYaml(text, file, "a sweep spec");
  std::vector<std::string> errors;
  SweepSpec spec;
  YamlReader top(root, "", file, errors);
  readBatchBase(top, text, file, read, spec.base, errors);
  const YAML::Node* axes = top.take("axes");
  if (!spec.base.digest.empty()) {
    readSeeds(top, file, spec, errors);
    const ScenarioTemplate base(spec.base.scenario);
    if (axes == nullptr || !axes->IsSequence() || axes->size() == 0) {
      errors.push_back((axes != nullptr ? locate(file, axes->Mark()) : top.where()) +
                       "axes: expected a non-empty list of {path: <key>, values: [...] | range: {...}}");
    } else {
      for (std::size_t i = 0; i < axes->size(); ++i) {
        SweepAxis axis;
        const std::string key = "axes[" + std::to_string(i) + "]";
        if (!readAxis((*axes)[i], key, file, base, axis, errors)) continue;
        for (const auto& other : spec.axes) {
          if (pathWithin(axis.index_path, other.index_path) || pathWithin(other.index_path, axis.index_path)) {
            errors.push_back(axis.where + key + ".path = " + axis.path_text + ": overlaps axis " + other.path_text);
          }
        }
        spec.axes.push_back(std::move(axis));
      }
    }
    readSampling(top, file, spec, errors);
    readObjectives(top, file, spec, errors);
    if (errors.empty()) {
      double points = static_cast<double>(spec.random_points);
      if (spec.random_points == 0) {
        points = 1.0;
        for (const auto& a : spec.axes) points *= static_cast<double>(a.values.size());
      }
      if (points * static_cast<double>(spec.seeds.size()) > kMaxRuns) {
        errors.push_back(top.where() + "axes: " + formatDouble(points) + " points x " + std::to_string(spec.seeds.size()) +
                         " seeds: more than " + formatDouble(kMaxRuns) + " runs");
      }
    }
  } else {
    for (const char* key : {"seeds", "sampling", "objectives"}) top.take(key);
  }
  top.reportUnknownKeys();
  if (!errors.empty()) throw InputError(errors);
  return spec;
}

std::vector<SweepPoint> sweepPoints(const SweepSpec& spec) {
  std::vector<SweepPoint> points;
  if (spec.random_points > 0) {
    sim::Rng rng(sim::deriveSeed(spec.sampling_seed, 0));
    for (std::size_t p = 0; p < spec.random_points; ++p) {
      SweepPoint point;
      point.index = p;
      for (const auto& axis : spec.axes) {
        const double u = rng.uniform01();
        if (axis.range) {
          const double x = axis.log ? axis.lo * std::pow(axis.hi / axis.lo, u) : axis.lo + u * (axis.hi - axis.lo);
          point.values.push_back(yamlValue(formatDouble(x)));
          point.x.push_back(x);
        } else {
          const auto i = std::min(axis.values.size() - 1, static_cast<std::size_t>(u * static_cast<double>(axis.values.size())));
          point.values.push_back(axis.values[i]);
          point.x.push_back(axis.x[i]);
        }
      }
      points.push_back(std::move(point));
    }
    return points;
  }
  std::size_t total = 1;
  for (const auto& axis : spec.axes) total *= axis.values.size();
  for (std::size_t p = 0; p < total; ++p) {
    SweepPoint point;
    point.index = p;
    point.values.resize(spec.axes.size());
    point.x.resize(spec.axes.size());
    std::size_t rest = p;
    for (std::size_t a = spec.axes.size(); a-- > 0;) {
      const std::size_t i = rest % spec.axes[a].values.size();
      rest /= spec.axes[a].values.size();
      point.values[a] = spec.axes[a].values[i];
      point.x[a] = spec.axes[a].x[i];
    }
    points.push_back(std::move(point));
  }
  return points;
}

std::vector<SweepRun> makeSweepRuns(const SweepSpec& spec, const std::vector<SweepPoint>& points, std::size_t first,
                                    std::size_t last, const RunLimits& limits) {
  const ScenarioTemplate base(spec.base.scenario);
  const std::size_t n_seeds = spec.seeds.size();
  std::vector<SweepRun> runs;
  std::vector<std::string> errors;
  std::size_t bad = 0;
  std::size_t last_point = static_cast<std::size_t>(-1);
  for (std::size_t i = first; i < last; ++i) {
    const std::size_t p = i / n_seeds;
    std::vector<Override> overrides;
    for (std::size_t a = 0; a < spec.axes.size(); ++a) {
      overrides.push_back({spec.axes[a].index_path, YAML::Clone(points[p].values[a]), spec.axes[a].where});
    }
    overrides.push_back({"seed", yamlValue(std::to_string(spec.seeds[i % n_seeds])), spec.base.name + ": "});
    try {
      runs.push_back({i, p, spec.seeds[i % n_seeds],
                      base.instantiate(overrides, "point " + std::to_string(p) + ": ", limits)});
    } catch (const InputError& e) {
      if (p == last_point) continue;  // one report per point: the seed does not make a point invalid
      last_point = p;
      if (++bad <= kBadPointsListed) errors.insert(errors.end(), e.messages().begin(), e.messages().end());
    }
  }
  if (bad > 0) {
    errors.push_back(spec.base.name + ": " + std::to_string(bad) + " points are not valid scenarios" +
                     (bad > kBadPointsListed ? " (the first " + std::to_string(kBadPointsListed) + " are listed)" : ""));
    throw InputError(errors);
  }
  return runs;
}

}  // namespace imubench::app

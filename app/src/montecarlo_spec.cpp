#include "imubench/app/montecarlo_spec.hpp"

#include "imubench/app/errors.hpp"
#include "imubench/app/run_metrics.hpp"

namespace imubench::app {
namespace {

/// The most draws a spec may ask for (a bound on validation time and memory, not on statistics).
constexpr double kMaxDraws = 1e6;
/// Bad draws whose messages are listed before the rest are counted only.
constexpr std::size_t kBadDrawsListed = 3;

/// Stream ids under a draw's seed: the sensor seed, then one per variation.
constexpr std::uint64_t kSensorSeedStream = 0;
constexpr std::uint64_t kFirstVariationStream = 1;

void readGates(YamlReader& top, const std::string& file, const BatchBase& base, std::vector<SpecGate>& gates,
               std::vector<std::string>& errors) {
  const YAML::Node* list = top.take("gates");
  if (list == nullptr || (list->IsSequence() && list->size() == 0)) return;
  if (!list->IsSequence()) {
    errors.push_back(locate(file, list->Mark()) + "gates = " + showNode(*list) +
                     ": expected a list of gates, e.g. - p95(abs(paper.final_heading_deviation_deg)) < 1");
    return;
  }
  const std::vector<std::string> possible = possibleMetrics(base.scenario);
  for (std::size_t i = 0; i < list->size(); ++i) {
    const YAML::Node item = (*list)[i];
    const std::string key = "gates[" + std::to_string(i) + "]";
    const std::string where = locate(file, item.Mark());
    if (!item.IsScalar()) {
      errors.push_back(where + key + " = " + showNode(item) + ": expected a gate as text");
      continue;
    }
    std::string error;
    const auto gate = eval::parseGate(item.Scalar(), &error);
    if (!gate) {
      errors.push_back(where + key + " = " + item.Scalar() + ": " + error);
      continue;
    }
    bool ok = true;
    for (const auto* side : {&gate->lhs, &gate->rhs}) {
      if (side->metric.empty()) continue;
      const std::string reason = unknownMetricReason(side->metric, base.scenario, possible);
      if (!reason.empty()) {
        errors.push_back(where + key + " = " + item.Scalar() + ": " + reason);
        ok = false;
      }
    }
    if (ok) gates.push_back({*gate, where});
  }
}

}  // namespace

MonteCarloSpec parseMonteCarloSpec(const std::string& text, const std::string& file, const ReadFile& read) {
  const YAML::Node root = loadSpecYaml(text, file, "a Monte Carlo spec");
  std::vector<std::string> errors;
  MonteCarloSpec spec;
  YamlReader top(root, "", file, errors);
  readBatchBase(top, text, file, read, spec.base, errors);
  int draws = 0;
  top.value({"draws", "-", 1.0, Range::closed(1, kMaxDraws), "number of draws"}, draws);
  if (top.take("draws") == nullptr) errors.push_back(top.where() + "draws: missing (the number of draws, >= 1)");
  spec.draws = draws > 0 ? static_cast<std::size_t>(draws) : 0;
  top.value({"seed", "-", 1.0, Range::atLeast(0), "seed of every draw's randomness"}, spec.seed);
  const YAML::Node* vary = top.take("vary");
  const bool have_base = !spec.base.digest.empty();
  if (have_base) {
    const ScenarioTemplate base(spec.base.scenario);
    if (vary != nullptr && !(vary->IsSequence() && vary->size() == 0)) {
      if (!vary->IsSequence()) {
        errors.push_back(locate(file, vary->Mark()) + "vary = " + showNode(*vary) +
                         ": expected a list of {path: <key>, <distribution>: ...}");
      } else {
        for (std::size_t i = 0; i < vary->size(); ++i) {
          Variation v;
          const std::string key = "vary[" + std::to_string(i) + "]";
          if (!readVariation((*vary)[i], key, file, base, v, errors)) continue;
          const auto overlaps = [](const Variation& a, const Variation& b) {
            std::vector<std::string> pa = a.also, pb = b.also;
            pa.push_back(a.index_path);
            pb.push_back(b.index_path);
            for (const auto& x : pa) {
              for (const auto& y : pb) {
                if (pathWithin(x, y) || pathWithin(y, x)) return true;
              }
            }
            return false;
          };
          for (const auto& other : spec.vary) {
            if (overlaps(v, other)) {
              errors.push_back(v.where + key + ".path = " + v.path_text + ": overlaps " + other.path_text +
                               ", which an earlier item varies");
            }
          }
          if (v.index_path == "sensor_seed") {
            errors.push_back(v.where + key + ".path = sensor_seed: drawn afresh for every draw already");
          }
          spec.vary.push_back(std::move(v));
        }
      }
    }
    readGates(top, file, spec.base, spec.gates, errors);
  } else {
    top.take("gates");
  }
  top.reportUnknownKeys();
  if (!errors.empty()) throw InputError(errors);
  return spec;
}

std::vector<std::string> drawnColumns(const MonteCarloSpec& spec) {
  std::vector<std::string> columns = {"sensor_seed"};
  for (const auto& v : spec.vary) {
    for (auto& c : drawnColumns(v)) columns.push_back(std::move(c));
  }
  return columns;
}

Draw makeDraw(const MonteCarloSpec& spec, const ScenarioTemplate& base, std::size_t k, const RunLimits& limits) {
  Draw d;
  d.index = k;
  const std::uint64_t draw_seed = sim::deriveSeed(spec.seed, static_cast<std::uint64_t>(k));
  // 53 bits: a seed that a CSV column of doubles holds exactly
  const std::uint64_t sensor_seed = sim::deriveSeed(draw_seed, kSensorSeedStream) >> 11;
  std::vector<Override> overrides;
  d.drawn.emplace_back("sensor_seed", static_cast<double>(sensor_seed));
  for (std::size_t i = 0; i < spec.vary.size(); ++i) {
    sim::Rng rng(sim::deriveSeed(draw_seed, kFirstVariationStream + i));
    for (auto& o : drawVariation(spec.vary[i], rng, d.drawn)) overrides.push_back(std::move(o));
  }
  // last: a problem the validator finds belongs to a variation (a sensor seed is always valid)
  overrides.push_back({"sensor_seed", yamlValue(std::to_string(sensor_seed)), spec.base.name + ": "});
  d.scenario = base.instantiate(overrides, "draw " + std::to_string(k) + ": ", limits);
  return d;
}

std::vector<Draw> makeDraws(const MonteCarloSpec& spec, std::size_t first, std::size_t last, const RunLimits& limits) {
  const ScenarioTemplate base(spec.base.scenario);
  std::vector<Draw> draws;
  draws.reserve(last - first);
  std::vector<std::string> errors;
  std::size_t bad = 0;
  for (std::size_t k = first; k < last; ++k) {
    try {
      draws.push_back(makeDraw(spec, base, k, limits));
    } catch (const InputError& e) {
      if (++bad <= kBadDrawsListed) errors.insert(errors.end(), e.messages().begin(), e.messages().end());
    }
  }
  if (bad > 0) {
    errors.push_back(spec.base.name + ": " + std::to_string(bad) + " of " + std::to_string(last - first) +
                     " draws are not valid scenarios" +
                     (bad > kBadDrawsListed ? " (the first " + std::to_string(kBadDrawsListed) + " are listed)" : ""));
    throw InputError(errors);
  }
  return draws;
}

}  // namespace imubench::app

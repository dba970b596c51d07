// Sweep and Monte Carlo specs: paths into the scenario, distributions, gates, and every bad spec
// refused before anything runs with file:line:column and the key.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "../cli/test_support.hpp"
#include "imubench/app/errors.hpp"
#include "imubench/app/montecarlo_spec.hpp"
#include "imubench/app/sweep_spec.hpp"
#include "imubench/app/tree_path.hpp"

namespace imubench::app {
namespace {

using test::kShortScenario;
using test::lineOf;

/// Serves the short scenario as base.yaml.
std::optional<std::string> readBase(const std::filesystem::path& path) {
  if (path.filename() == "base.yaml") return kShortScenario;
  return std::nullopt;
}

/// The limits `imubench run` checks a scenario against on this machine, without --allow-large.
const RunLimits kLimits = RunLimits::ofThisMachine(false);

MonteCarloSpec mc(const std::string& text) { return parseMonteCarloSpec(text, "mc.yaml", readBase); }
SweepSpec sweep(const std::string& text) { return parseSweepSpec(text, "sweep.yaml", readBase); }

/// The messages of the InputError that f throws (a test failure if it throws none).
template <class F>
std::vector<std::string> errorsOf(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.messages();
  }
  ADD_FAILURE() << "no InputError";
  return {};
}

/// True if some message contains every one of the parts.
bool anyContains(const std::vector<std::string>& messages, std::initializer_list<std::string> parts) {
  for (const auto& m : messages) {
    bool all = true;
    for (const auto& p : parts) all = all && m.find(p) != std::string::npos;
    if (all) return true;
  }
  return false;
}

std::string joined(const std::vector<std::string>& messages) {
  std::string s;
  for (const auto& m : messages) s += m + "\n";
  return s;
}

const std::string kMc = R"(name: mc_test
scenario: base.yaml
estimators: [paper, mahony6]
draws: 6
seed: 4
vary:
  - {path: sensor.gyro.turn_on_bias_dps, normal: {sigma: 0.3}}
  - {path: sensor.mag.hard_iron_uT, uniform: [-40, 40]}
  - {path: sensor.mag.soft_iron, soft_iron: {symmetric: 0.05, rotation_deg: [2, 8]}}
  - {path: handling_seed, integers: [1, 3]}
  - {path: "motion[1].duration_s", choice: [2.5, 3, 3.5]}
  - {path: "estimators[paper].params.fusion.lambda_m_per_uT", uniform: [0.05, 0.2]}
gates:
  - p95(abs(paper.final_heading_deviation_deg)) < 10
  - mean(paper.heading_rmse_deg) < 2 * mean(mahony6.heading_rmse_deg)
)";

TEST(TreePath, ParsesKeysIndicesAndNames) {
  std::string error;
  const auto p = parseTreePath("estimators[paper].params.fusion.lambda_m_per_uT", &error);
  ASSERT_TRUE(p) << error;
  ASSERT_EQ(p->steps.size(), 5u);
  EXPECT_EQ(p->steps[1].kind, TreePath::Step::Kind::kName);
  EXPECT_EQ(p->steps[1].key, "paper");
  const auto q = parseTreePath("sensor.mag.soft_iron[0][2]", &error);
  ASSERT_TRUE(q) << error;
  EXPECT_EQ(q->steps[3].kind, TreePath::Step::Kind::kIndex);
  EXPECT_EQ(q->steps[4].index, 2u);
  for (const char* bad : {"", "a..b", "a.", ".a", "a[", "a[]", "a[b c]", "a]b"}) {
    EXPECT_FALSE(parseTreePath(bad, &error)) << bad;
  }
  EXPECT_TRUE(pathWithin("a.b[1].c", "a.b"));
  EXPECT_TRUE(pathWithin("a.b", "a.b"));
  EXPECT_FALSE(pathWithin("a.bc", "a.b"));
}

TEST(MonteCarloSpec, ReadsAndDrawsEachDrawFromItsIndexAlone) {
  const MonteCarloSpec spec = mc(kMc);
  EXPECT_EQ(spec.draws, 6u);
  ASSERT_EQ(spec.base.scenario.estimators.size(), 2u);
  EXPECT_EQ(spec.base.scenario.estimators[1].name, "mahony6");
  ASSERT_EQ(spec.vary.size(), 6u);
  EXPECT_EQ(spec.vary[4].index_path, "motion[1].duration_s");
  EXPECT_EQ(spec.vary[5].index_path, "estimators[0].params.fusion.lambda_m_per_uT");
  ASSERT_EQ(spec.gates.size(), 2u);

  const std::vector<std::string> columns = drawnColumns(spec);
  EXPECT_EQ(columns.front(), "sensor_seed");
  EXPECT_NE(std::find(columns.begin(), columns.end(), "sensor.mag.soft_iron.rotation_deg"), columns.end());
  EXPECT_NE(std::find(columns.begin(), columns.end(), "sensor.mag.hard_iron_uT[2]"), columns.end());

  const std::vector<Draw> all = makeDraws(spec, 0, spec.draws, kLimits);
  const std::vector<Draw> tail = makeDraws(spec, 4, 6, kLimits);
  ASSERT_EQ(all.size(), 6u);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(all[4 + k].drawn, tail[k].drawn) << "draw " << 4 + k << " must not depend on the others";
    EXPECT_EQ(resolvedYaml(all[4 + k].scenario), resolvedYaml(tail[k].scenario));
  }
  std::map<std::string, double> d0(all[0].drawn.begin(), all[0].drawn.end());
  EXPECT_EQ(all[0].drawn.size(), columns.size());
  EXPECT_NE(all[0].drawn, all[1].drawn);
  const Scenario& s = all[0].scenario;
  EXPECT_EQ(*s.sensor_seed, static_cast<std::uint64_t>(d0["sensor_seed"]));
  EXPECT_EQ(s.handlingSeed(), static_cast<std::uint64_t>(d0["handling_seed"]));
  EXPECT_GE(d0["handling_seed"], 1.0);
  EXPECT_LE(d0["handling_seed"], 3.0);
  EXPECT_DOUBLE_EQ(s.sensor.mag.hard_iron(2), d0["sensor.mag.hard_iron_uT[2]"]);
  EXPECT_LE(std::abs(d0["sensor.mag.hard_iron_uT[0]"]), 40.0);
  EXPECT_GE(d0["sensor.mag.soft_iron.rotation_deg"], 2.0);
  EXPECT_LE(d0["sensor.mag.soft_iron.rotation_deg"], 8.0);
  // the drawn W = R (I + E): its polar rotation is the drawn angle
  const Eigen::Matrix3d W = s.sensor.mag.soft_iron;
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(W, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Matrix3d R = svd.matrixU() * svd.matrixV().transpose();
  EXPECT_NEAR(Eigen::AngleAxisd(R).angle() * kRadToDeg, d0["sensor.mag.soft_iron.rotation_deg"], 1e-9);
}

TEST(MonteCarloSpec, BadSpecsNameFileLineColumnAndKey) {
  const auto bad = [](const std::string& from, const std::string& to) {
    return errorsOf([&] { mc(test::replaced(kMc, from, to)); });
  };
  auto e = bad("draws: 6", "draws: 0");
  EXPECT_TRUE(anyContains(e, {"mc.yaml:4:8: draws = 0: must be [1, 1e+06]"})) << joined(e);

  e = bad("sensor.gyro.turn_on_bias_dps", "sensor.gyro.turn_on_bias");
  EXPECT_TRUE(anyContains(e, {"mc.yaml:7:12: vary[0].path = sensor.gyro.turn_on_bias: unknown key",
                              "valid keys of sensor.gyro: noise_density_dps_per_rthz"}))
      << joined(e);

  e = bad("\"motion[1].duration_s\"", "\"motion[7].duration_s\"");
  EXPECT_TRUE(anyContains(e, {"mc.yaml:11:12: vary[4].path = motion[7].duration_s: motion[7]: out of range, motion has 5 "
                              "elements (0 to 4)"}))
      << joined(e);

  e = bad("uniform: [-40, 40]", "uniform: [40, -40]");
  EXPECT_TRUE(anyContains(e, {"mc.yaml:8:46: vary[1].uniform = [40, -40]: empty range"})) << joined(e);

  e = bad("estimators[paper].params", "estimators[ekf].params");
  EXPECT_TRUE(anyContains(e, {"mc.yaml:12:12:", "estimators[ekf]: no element named ekf (names: paper, mahony6)"}))
      << joined(e);

  e = bad("p95(abs(paper.final", "p95(abs(papr.final");
  EXPECT_TRUE(anyContains(e, {"mc.yaml:14:5: gates[0]", "no estimator 'papr' in the batch"})) << joined(e);

  e = bad("mean(mahony6.heading_rmse_deg)", "mean(mahony6.heading_rmse)");
  EXPECT_TRUE(anyContains(e, {"mc.yaml:15:5: gates[1]", "mahony6 has no metric 'heading_rmse' (nearest: heading_rmse_deg"}))
      << joined(e);

  e = bad("estimators: [paper, mahony6]", "estimators: [paper, vqf9]");
  EXPECT_TRUE(anyContains(e, {"mc.yaml:3:21: estimators[1] = vqf9: not an estimator of the scenario"})) << joined(e);

  e = errorsOf([&] { parseMonteCarloSpec(test::replaced(kMc, "base.yaml", "gone.yaml"), "mc.yaml", readBase); });
  EXPECT_TRUE(anyContains(e, {"mc.yaml:2:11: scenario = gone.yaml: cannot read gone.yaml"})) << joined(e);
}

TEST(MonteCarloSpec, AlsoSetsTheDrawnValueInTheOtherKeys) {
  const std::string item = "  - {path: \"estimators[paper].params.fusion.lambda_m_per_uT\", uniform: [0.05, 0.2]}\n";
  const std::string declination =
      "  - {path: environment.declination_deg, uniform: [-20, 20],\n"
      "     also: [\"estimators[paper].params.fusion.declination_deg\"]}\n";
  const MonteCarloSpec spec = mc(test::replaced(kMc, item, declination));
  EXPECT_EQ(drawnColumns(spec).back(), "environment.declination_deg") << "one column: the value is drawn once";
  for (const Draw& d : makeDraws(spec, 0, spec.draws, kLimits)) {
    const double drawn = d.drawn.back().second;
    EXPECT_DOUBLE_EQ(d.scenario.environment.declination * kRadToDeg, drawn);
    // the environment's key and the filter's
    const std::string yaml = resolvedYaml(d.scenario), key = "declination_deg: " + formatDouble(drawn) + " ";
    const std::size_t first = yaml.find(key);
    ASSERT_NE(first, std::string::npos);
    EXPECT_NE(yaml.find(key, first + 1), std::string::npos) << "the filter is not told the drawn declination";
  }
  // an also-key that another item varies, or one that does not exist, is refused at the item
  auto e = errorsOf([&] {
    mc(test::replaced(kMc, item, test::replaced(declination, "fusion.declination_deg", "fusion.lambda_m_per_uT") + item));
  });
  EXPECT_TRUE(anyContains(e, {"vary[6].path = estimators[paper].params.fusion.lambda_m_per_uT: overlaps environment.declination_deg"}))
      << joined(e);
  e = errorsOf([&] { mc(test::replaced(kMc, item, test::replaced(declination, "fusion.declination_deg", "fusion.declination"))); });
  EXPECT_TRUE(anyContains(e, {"vary[5].also[0]", "unknown key"})) << joined(e);
  e = errorsOf([&] { mc(test::replaced(kMc, item, test::replaced(declination, "also: [\"estimators[paper].params.fusion.declination_deg\"]", "also: []"))); });
  EXPECT_TRUE(anyContains(e, {"vary[5].also = []: expected a list of keys that get the same value"})) << joined(e);
}

/// The value (SI) of an estimator's environment parameter by its key, e.g. "fusion.declination_deg".
double environmentParam(const EstimatorSpec& spec, const std::string& key) {
  for (const EnvironmentParam& p : spec.environmentParams()) {
    if (p.key == key) return p.value;
  }
  ADD_FAILURE() << "no environment parameter " << key << " in " << spec.name;
  return NAN;
}

TEST(MonteCarloSpec, EstimatorsFollowADrawnEnvironmentUnlessSet) {
  // paper leaves its declination and field magnitude to the environment, madgwick9_raw sets its
  // declination (-7) in the base's file, and the spec sets paper's gravity itself
  const std::string base = test::replaced(kShortScenario, "{name: paper, type: paper, params: {fusion: {declination_deg: -7}}}",
                                          "{name: paper, type: paper}");
  const auto read = [&](const std::filesystem::path& path) -> std::optional<std::string> {
    if (path.filename() == "base.yaml") return base;
    return std::nullopt;
  };
  const std::string item = "  - {path: \"estimators[paper].params.fusion.lambda_m_per_uT\", uniform: [0.05, 0.2]}\n";
  const std::string text = test::replaced(
      test::replaced(kMc, "estimators: [paper, mahony6]", "estimators: [paper, madgwick9_raw]"), item,
      "  - {path: environment.declination_deg, uniform: [-20, 20]}\n"
      "  - {path: environment.field_magnitude_uT, uniform: [25, 65]}\n"
      "  - {path: environment.gravity_mps2, uniform: [9.78, 9.83]}\n"
      "  - {path: \"estimators[paper].params.fusion.gravity_mps2\", choice: [9.7]}\n");
  const MonteCarloSpec spec = parseMonteCarloSpec(
      test::replaced(text, "  - p95(abs(paper.final_heading_deviation_deg)) < 10\n  - mean(paper.heading_rmse_deg) < 2 * mean(mahony6.heading_rmse_deg)\n", "  - max(paper.heading_rmse_deg) < 90\n"),
      "mc.yaml", read);
  for (const Draw& d : makeDraws(spec, 0, spec.draws, kLimits)) {
    const sim::Environment& env = d.scenario.environment;
    const EstimatorSpec& paper = d.scenario.estimators[0];
    const EstimatorSpec& madgwick = d.scenario.estimators[1];
    EXPECT_NE(env.declination, -7.0 * kDegToRad);
    EXPECT_EQ(environmentParam(paper, "fusion.declination_deg"), env.declination);
    EXPECT_EQ(environmentParam(paper, "fusion.field_norm_uT"), env.field_magnitude_uT);
    EXPECT_EQ(environmentParam(paper, "mag_ekf.reference_field_uT"), env.field_magnitude_uT);
    EXPECT_EQ(environmentParam(paper, "bias_tracker.gravity_mps2"), env.gravity_mps2);
    EXPECT_EQ(environmentParam(paper, "fusion.gravity_mps2"), 9.7) << "the spec set it";
    EXPECT_DOUBLE_EQ(environmentParam(madgwick, "declination_deg"), -7.0 * kDegToRad) << "the base's file set it";
    // resolved.yaml (what --draw K writes) says which follow the draw's environment
    const std::string yaml = resolvedYaml(d.scenario);
    EXPECT_NE(yaml.find("; = environment.declination_deg"), std::string::npos) << yaml;
    EXPECT_NE(yaml.find("; set, environment.declination_deg = "), std::string::npos) << yaml;
  }
}

TEST(MonteCarloSpec, DrawsOutsideAKeysRangeFailBeforeAnythingRuns) {
  // a soft iron drawn near zero is singular in every draw
  const std::string soft_iron = "  - {path: sensor.mag.soft_iron, soft_iron: {symmetric: 0.05, rotation_deg: [2, 8]}}\n";
  MonteCarloSpec spec = mc(test::replaced(kMc, soft_iron, "  - {path: sensor.mag.soft_iron, uniform: [-0.01, 0.01]}\n"));
  auto e = errorsOf([&] { makeDraws(spec, 0, spec.draws, kLimits); });
  EXPECT_TRUE(anyContains(e, {"mc.yaml:9:5: draw 0: sensor.mag.soft_iron = [[", "must be invertible"})) << joined(e);
  EXPECT_TRUE(anyContains(e, {"mc_test: 6 of 6 draws are not valid scenarios (the first 3 are listed)"})) << joined(e);
  // a noise density drawn around 0.007 deg/s/rtHz with sigma 0.02 goes negative in some draws
  spec = mc(test::replaced(kMc, soft_iron, "  - {path: sensor.gyro.noise_density_dps_per_rthz, normal: {sigma: 0.02}}\n"));
  e = errorsOf([&] { makeDraws(spec, 0, spec.draws, kLimits); });
  EXPECT_TRUE(anyContains(e, {"mc.yaml:9:5: draw ", ": sensor.gyro.noise_density_dps_per_rthz = -", "must be >= 0"}))
      << joined(e);
}

TEST(MonteCarloSpec, EveryDrawGetsTheChecksOfARun) {
  // a sample rate drawn so low that 20 s give fewer than 2 samples: refused before anything runs,
  // at the variation, as imubench run refuses the scenario
  const std::string item = "  - {path: \"estimators[paper].params.fusion.lambda_m_per_uT\", uniform: [0.05, 0.2]}\n";
  const MonteCarloSpec spec = mc(test::replaced(kMc, item, "  - {path: simulation.sample_rate_hz, choice: [0.04, 0.02]}\n"));
  const auto e = errorsOf([&] { makeDraws(spec, 0, spec.draws, kLimits); });
  EXPECT_TRUE(anyContains(e, {"mc.yaml:12:5: draw 0: simulation.sample_rate_hz = 0.0", "the estimators need at least 2"}))
      << joined(e);
  EXPECT_TRUE(anyContains(e, {"mc_test: 6 of 6 draws are not valid scenarios"})) << joined(e);
  const ScenarioTemplate base(spec.base.scenario);
  EXPECT_THROW(makeDraw(spec, base, 3, kLimits), InputError);  // --draw K gets the same check
}

const std::string kSweep = R"(name: sweep_test
scenario: base.yaml
estimators: [paper]
seeds: [1, 2]
axes:
  - {path: "estimators[paper].params.fusion.lambda_a_per_mps2", values: [0, 1, 2]}
  - path: "estimators[paper].params.fusion.lambda_m_per_uT"
    range: {from: 0.01, to: 1, count: 3, scale: log}
objectives: [min heading_rmse_deg, min abs(final_heading_deviation_deg)]
)";

TEST(SweepSpec, GridPointsAndRuns) {
  const SweepSpec spec = sweep(kSweep);
  ASSERT_EQ(spec.axes.size(), 2u);
  EXPECT_EQ(spec.axes[1].x, (std::vector<double>{0.01, 0.1, 1.0}));
  EXPECT_TRUE(spec.axes[1].log);
  const auto points = sweepPoints(spec);
  ASSERT_EQ(points.size(), 9u);
  EXPECT_EQ(points[5].x, (std::vector<double>{1.0, 1.0}));  // the first axis varies slowest
  const auto runs = makeSweepRuns(spec, points, 0, 18, kLimits);
  ASSERT_EQ(runs.size(), 18u);
  EXPECT_EQ(runs[11].point, 5u);
  EXPECT_EQ(runs[11].seed, 2u);
  const auto& fusion = std::get<PaperType>(runs[11].scenario.estimators[0].type).params.fusion;
  EXPECT_EQ(fusion.lambda_a, 1.0);
  EXPECT_EQ(fusion.lambda_m, 1.0);
  EXPECT_EQ(runs[11].scenario.seed, 2u);

  const SweepSpec linear = sweep(test::replaced(kSweep, "count: 3, scale: log", "step: 0.33"));
  EXPECT_EQ(linear.axes[1].x.size(), 4u);  // 0.01, 0.34, 0.67, 1.0
  const SweepSpec random = sweep(kSweep + "sampling: {random: 5, seed: 2}\n");
  const auto rp = sweepPoints(random);
  ASSERT_EQ(rp.size(), 5u);
  for (const auto& p : rp) {
    EXPECT_TRUE(p.x[0] == 0.0 || p.x[0] == 1.0 || p.x[0] == 2.0);
    EXPECT_GE(p.x[1], 0.01);
    EXPECT_LE(p.x[1], 1.0);
  }
}

TEST(SweepSpec, BadSpecsNameFileLineColumnAndKey) {
  const auto bad = [](const std::string& from, const std::string& to) {
    return errorsOf([&] { sweep(test::replaced(kSweep, from, to)); });
  };
  auto e = bad("from: 0.01", "from: -1");
  EXPECT_TRUE(anyContains(e, {"sweep.yaml:8:12: axes[1].range = ", "a log range needs from > 0 and to > 0"})) << joined(e);
  e = bad("count: 3", "count: 0");
  EXPECT_TRUE(anyContains(e, {"sweep.yaml:8:", "count = 0: empty range"})) << joined(e);
  e = bad("from: 0.01, to: 1, count: 3, scale: log", "from: 1, to: 0.5, step: 0.1");
  EXPECT_TRUE(anyContains(e, {"sweep.yaml:8:12: axes[1].range", "empty range: to < from"})) << joined(e);
  e = bad("values: [0, 1, 2]", "values: []");
  EXPECT_TRUE(anyContains(e, {"sweep.yaml:6:", "axes[0].values = ", "non-empty list"})) << joined(e);
  e = bad("min heading_rmse_deg", "min heading_rms_deg");
  EXPECT_TRUE(anyContains(e, {"sweep.yaml:9:", "objectives[0] = min heading_rms_deg: no estimator of the batch has"}))
      << joined(e);
  // a value the scenario refuses: reported at the axis, with the point
  SweepSpec negative = sweep(test::replaced(kSweep, "values: [0, 1, 2]", "values: [0, -1, 2]"));
  e = errorsOf([&] { makeSweepRuns(negative, sweepPoints(negative), 0, 18, kLimits); });
  EXPECT_TRUE(anyContains(e, {"sweep.yaml:6:5: point 3: estimators[0].params.fusion.lambda_a_per_mps2 = -1: must be >= 0"}))
      << joined(e);
}

TEST(SweepSpec, EveryPointGetsTheChecksOfARun) {
  // a physics step so small that 20 s take 4e8 steps: large (more than --allow-large's 3e8) but
  // feasible; 1e-10 s (2e11 steps) cannot finish, --allow-large or not
  const std::string axis = "  - {path: \"estimators[paper].params.fusion.lambda_a_per_mps2\", values: [0, 1, 2]}\n";
  SweepSpec spec = sweep(test::replaced(kSweep, axis, "  - {path: simulation.physics_dt_s, values: [0.001, 5e-8]}\n"));
  const auto points = sweepPoints(spec);
  auto e = errorsOf([&] { makeSweepRuns(spec, points, 0, points.size() * 2, kLimits); });
  EXPECT_TRUE(anyContains(e, {"sweep.yaml:6:5: point 3: simulation.physics_dt_s = 5e-08: ",
                              "400000001 physics steps", "needs --allow-large"}))
      << joined(e);
  EXPECT_FALSE(anyContains(e, {"point 0:"})) << joined(e);
  RunLimits large = kLimits;
  large.allow_large = true;
  EXPECT_EQ(makeSweepRuns(spec, points, 0, points.size() * 2, large).size(), points.size() * 2);

  spec = sweep(test::replaced(kSweep, axis, "  - {path: simulation.physics_dt_s, values: [0.001, 1e-10]}\n"));
  e = errorsOf([&] { makeSweepRuns(spec, sweepPoints(spec), 0, sweepPoints(spec).size() * 2, large); });
  EXPECT_TRUE(anyContains(e, {"sweep.yaml:6:5: point 3: simulation.physics_dt_s = 1e-10: ", "cannot finish"})) << joined(e);
}

}  // namespace
}  // namespace imubench::app

// One contract, every registered estimator (style.md rule 11): unit quaternion, convergence from
// a wrong start at rest, zero gains = strapdown, setState(state()) idempotence, no NaN on
// degenerate input, and the sample-validity rules (sample_validity.hpp): a non-finite channel
// never reaches the state, dt <= 0 skips the sample, a gap is not integrated, a held magnetometer
// reading is not fused.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "imubench/estimator/quaternion.hpp"
#include "imubench/estimator/registry.hpp"

#include "../draws_in_order.hpp"
#include "../estimator_test_support.hpp"

namespace imubench {
namespace {

constexpr double kDt = 0.01;
constexpr double kG = 9.81;

Eigen::Vector3d earthField_uT() {
  const double I = 59 * kDegToRad;
  return 54.5 * Eigen::Vector3d(0, std::cos(I), -std::sin(I));
}

EstimatorSpec specFor(std::string_view type, InitialAttitude init) {
  EstimatorSpec spec;
  spec.name = std::string(type);
  spec.type = *estimatorTypeFromName(type);
  std::visit([&](auto& t) { t.params.initial_attitude = init; }, spec.type);
  return spec;
}

// zero gains: one overload per Params type (a new type fails to compile here until it has one)
void zeroGains(PaperEstimatorParams& p) {
  p.fusion.kp_a = p.fusion.ki_a = 0.0;
  p.fusion.kp_m = p.fusion.ki_m = 0.0;
  p.on_gate_open = PaperEstimatorParams::GateOpenHeading::kNone;
  p.bias_tracker.still_threshold = 1e-300;  // never still: the bias stays 0
}
void zeroGains(MahonyParams& p) { p.kp = p.ki = 0.0; }
void zeroGains(MadgwickParams& p) { p.beta = 0.0; }
void zeroGains(VqfParams& p) {
  p.tau_acc_s = p.tau_mag_s = std::numeric_limits<double>::infinity();  // filters that never move
  p.bias.motion_enabled = p.bias.rest_enabled = false;
}
void zeroGains(EstimatorSpec& spec) {
  std::visit([](auto& t) { zeroGains(t.params); }, spec.type);
}

/// Error quaternion q_e = q^ ⊗ q⁻¹ split as in evaluation.md (rad).
double headingError(const Eigen::Quaterniond& est, const Eigen::Quaterniond& truth) {
  const Eigen::Quaterniond e = est * truth.conjugate();
  return 2.0 * std::atan(std::abs(e.z() / e.w()));
}
double inclinationError(const Eigen::Quaterniond& est, const Eigen::Quaterniond& truth) {
  const Eigen::Quaterniond e = est * truth.conjugate();
  return 2.0 * std::acos(std::min(1.0, std::sqrt(e.w() * e.w() + e.z() * e.z())));
}

std::vector<ImuSample> randomStream(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const auto draw = [&] { return u(rng); };
  std::vector<ImuSample> out(n);
  for (int k = 0; k < n; ++k) {
    out[k].t_s = k * kDt;
    out[k].gyr_B = 3.0 * testing::drawnInOrder<Eigen::Vector3d>(draw);
    out[k].acc_B = Eigen::Vector3d(0, 0, kG) + 4.0 * testing::drawnInOrder<Eigen::Vector3d>(draw);
    out[k].mag_B = earthField_uT() + 30.0 * testing::drawnInOrder<Eigen::Vector3d>(draw);
  }
  return out;
}

using testing::diagnostic;

template <class T>
bool roundTripState(Estimator& a, Estimator& fresh) {
  auto* ta = dynamic_cast<T*>(&a);
  auto* tb = dynamic_cast<T*>(&fresh);
  if (ta == nullptr || tb == nullptr) return false;
  const auto state = ta->state();
  ta->setState(state);
  tb->setState(state);
  return true;
}

class EstimatorContract : public ::testing::TestWithParam<std::string_view> {};

TEST_P(EstimatorContract, QuaternionStaysUnitOverALongRandomStream) {
  auto est = makeEstimator(specFor(GetParam(), InitialAttitude::kFirstSample));
  std::vector<double> diag(est->diagnosticNames().size());
  for (const ImuSample& s : randomStream(20000, 1)) {
    est->step(s, kDt);
    ASSERT_NEAR(est->q_WB().norm(), 1.0, 1e-12) << "t = " << s.t_s;
    est->diagnostics(diag);
    for (double v : diag) ASSERT_TRUE(std::isfinite(v)) << "t = " << s.t_s;
  }
}

TEST_P(EstimatorContract, ConvergesFromAWrongStartAtRest) {
  const Eigen::Quaterniond truth =
      Eigen::Quaterniond(Eigen::AngleAxisd(60 * kDegToRad, Eigen::Vector3d::UnitZ())) *
      Eigen::Quaterniond(Eigen::AngleAxisd(30 * kDegToRad, Eigen::Vector3d(1, 1, 0).normalized()));
  EstimatorSpec spec = specFor(GetParam(), InitialAttitude::kIdentity);
  // at rest nothing excites the EKF, so paper's default gate stays shut (calibration_gate.hpp);
  // the paper's own gate rule lets the fusion's convergence be what this tests
  if (auto* paper = std::get_if<PaperType>(&spec.type)) {
    paper->params.gate.min_observability_rad = 0.0;
    paper->params.gate.max_hard_iron_sigma = 0.0;
  }
  auto est = makeEstimator(spec);
  ImuSample s;
  s.acc_B = truth.conjugate() * Eigen::Vector3d(0, 0, kG);
  s.mag_B = truth.conjugate() * earthField_uT();
  ASSERT_GT(headingError(Eigen::Quaterniond::Identity(), truth), 50 * kDegToRad);
  for (int k = 0; k < 20000; ++k) est->step(s, kDt);  // 200 s: the K_i loops settle too
  // from 30° / 60° off; Mahony's K_i loop has a ~K_p/K_i = 100 s tail
  EXPECT_LT(inclinationError(est->q_WB(), truth), 0.5 * kDegToRad);
  if (spec.usesMagnetometer()) {
    EXPECT_LT(headingError(est->q_WB(), truth), 1.0 * kDegToRad);
  } else {
    // yaw is unobservable without a field: the start's heading error must survive
    EXPECT_GT(headingError(est->q_WB(), truth), 30 * kDegToRad);
  }
}

TEST_P(EstimatorContract, ZeroGainsEqualStrapdownIntegration) {
  EstimatorSpec spec = specFor(GetParam(), InitialAttitude::kIdentity);
  zeroGains(spec);
  auto est = makeEstimator(spec);
  Eigen::Quaterniond strapdown = Eigen::Quaterniond::Identity();
  for (const ImuSample& s : randomStream(3000, 2)) {
    est->step(s, kDt);
    strapdown = integrateBodyRate(strapdown, s.gyr_B, kDt);
    ASSERT_LT(est->q_WB().angularDistance(strapdown), 1e-12) << "t = " << s.t_s;
  }
}

TEST_P(EstimatorContract, SetStateOfItsOwnStateChangesNothing) {
  const EstimatorSpec spec = specFor(GetParam(), InitialAttitude::kFirstSample);
  auto a = makeEstimator(spec), reference = makeEstimator(spec), fresh = makeEstimator(spec);
  const std::vector<ImuSample> stream = randomStream(1000, 3);
  for (int k = 0; k < 500; ++k) {
    a->step(stream[k], kDt);
    reference->step(stream[k], kDt);
  }
  ASSERT_TRUE(roundTripState<PaperEstimator>(*a, *fresh) || roundTripState<MahonyEstimator>(*a, *fresh) ||
              roundTripState<MadgwickEstimator>(*a, *fresh) ||
              roundTripState<VqfEstimator>(*a, *fresh) || roundTripState<VqfEkfEstimator>(*a, *fresh))
      << "the estimator exposes no state()/setState()";
  std::vector<double> da(a->diagnosticNames().size()), dr(da.size()), df(da.size());
  for (int k = 500; k < 1000; ++k) {
    a->step(stream[k], kDt);
    reference->step(stream[k], kDt);
    fresh->step(stream[k], kDt);
    ASSERT_EQ(a->q_WB().coeffs(), reference->q_WB().coeffs()) << "k = " << k;
    ASSERT_EQ(fresh->q_WB().coeffs(), reference->q_WB().coeffs()) << "k = " << k;
    a->diagnostics(da);
    reference->diagnostics(dr);
    fresh->diagnostics(df);
    ASSERT_EQ(da, dr) << "k = " << k;
    ASSERT_EQ(df, dr) << "k = " << k;
  }
}

TEST_P(EstimatorContract, DegenerateInputGivesFlagsNotNaN) {
  const EstimatorSpec spec = specFor(GetParam(), InitialAttitude::kFirstSample);
  auto est = makeEstimator(spec);
  ImuSample s;
  s.gyr_B = Eigen::Vector3d(0.01, -0.02, 0.03);
  const Eigen::Vector3d f = Eigen::Vector3d(0, 0, kG), m = earthField_uT();
  struct Case {
    Eigen::Vector3d acc, mag;
  };
  // zero accelerometer, zero magnetometer, both; the first sample is already degenerate
  for (const Case& c : {Case{Eigen::Vector3d::Zero(), m}, Case{f, Eigen::Vector3d::Zero()},
                        Case{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()}}) {
    s.acc_B = c.acc;
    s.mag_B = c.mag;
    for (int k = 0; k < 300; ++k) {
      s.t_s += kDt;
      est->step(s, kDt);
      ASSERT_TRUE(est->q_WB().coeffs().allFinite());
      ASSERT_NEAR(est->q_WB().norm(), 1.0, 1e-12);
      if (k == 0) continue;  // the first sample may only initialise
      if (c.acc.isZero()) {
        EXPECT_EQ(diagnostic(*est, "acc_rejected"), 1.0) << "k = " << k;
      }
      if (c.mag.isZero() && spec.usesMagnetometer()) {
        EXPECT_EQ(diagnostic(*est, "mag_rejected"), 1.0) << "k = " << k;
      }
    }
  }
}

/// Runs a fresh estimator of spec over the samples with their dt's; returns q_WB after each.
std::vector<Eigen::Quaterniond> run(const EstimatorSpec& spec, const std::vector<ImuSample>& samples,
                                    const std::vector<double>& dt) {
  auto est = makeEstimator(spec);
  std::vector<Eigen::Quaterniond> q;
  for (std::size_t k = 0; k < samples.size(); ++k) {
    est->step(samples[k], dt[k]);
    q.push_back(est->q_WB());
  }
  return q;
}

void expectSameAttitudes(const std::vector<Eigen::Quaterniond>& a, const std::vector<Eigen::Quaterniond>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) ASSERT_EQ(a[k].coeffs(), b[k].coeffs()) << "k = " << k;
}

/// The value of a named flag after each step (NaN if the estimator has no such channel).
std::vector<double> flagSeries(const EstimatorSpec& spec, const std::vector<ImuSample>& samples,
                               const std::vector<double>& dt, std::string_view name) {
  auto est = makeEstimator(spec);
  const auto names = est->diagnosticNames();
  std::vector<double> values(names.size()), out;
  for (std::size_t k = 0; k < samples.size(); ++k) {
    est->step(samples[k], dt[k]);
    est->diagnostics(values);
    for (double v : values) EXPECT_TRUE(std::isfinite(v)) << "k = " << k;
    double y = std::nan("");
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (names[i] == name) y = values[i];
    }
    out.push_back(y);
  }
  return out;
}

TEST_P(EstimatorContract, NonFiniteChannelNeverReachesTheState) {
  const EstimatorSpec spec = specFor(GetParam(), InitialAttitude::kFirstSample);
  const std::vector<ImuSample> stream = randomStream(1500, 4);
  const std::vector<double> dt(stream.size(), kDt);
  struct Channel {
    Eigen::Vector3d ImuSample::*value;
    std::uint8_t bit;
    const char* flag;
  };
  const double nan = std::nan("");
  for (const Channel& c : {Channel{&ImuSample::gyr_B, kGyrFresh, "gyr_invalid"},
                           Channel{&ImuSample::acc_B, kAccFresh, "acc_invalid"},
                           Channel{&ImuSample::mag_B, kMagFresh, "mag_invalid"}}) {
    SCOPED_TRACE(c.flag);
    // the channel is NaN (or half NaN, half Inf) on a few samples, against the same samples
    // marked as not fresh with a garbage value: both must give the same bits
    std::vector<ImuSample> broken = stream, unmarked = stream;
    for (int k : {0, 600, 601, 900}) {
      broken[k].*c.value = k == 900 ? Eigen::Vector3d(1.0, std::numeric_limits<double>::infinity(), nan)
                                    : Eigen::Vector3d::Constant(nan);
      unmarked[k].*c.value = Eigen::Vector3d(1e6, -3e5, 7e4);
      unmarked[k].fresh = static_cast<std::uint8_t>(unmarked[k].fresh & ~c.bit);
    }
    expectSameAttitudes(run(spec, broken, dt), run(spec, unmarked, dt));
    const bool has_flag = c.bit != kMagFresh || spec.usesMagnetometer();
    const std::vector<double> flag = flagSeries(spec, broken, dt, c.flag);
    if (has_flag) {
      EXPECT_EQ(flag[600], 1.0);
      EXPECT_EQ(flag[900], 1.0);
      EXPECT_EQ(flag[602], 0.0);
    }
  }
}

TEST_P(EstimatorContract, NonPositiveOrNonFiniteDtSkipsTheSample) {
  const EstimatorSpec spec = specFor(GetParam(), InitialAttitude::kFirstSample);
  const std::vector<ImuSample> stream = randomStream(1200, 5);
  std::vector<ImuSample> with_bad;
  std::vector<double> dt_bad;
  for (std::size_t k = 0; k < stream.size(); ++k) {
    if (k == 300 || k == 700 || k == 701) {
      ImuSample garbage = randomStream(1, static_cast<unsigned>(k)).front();
      with_bad.push_back(garbage);
      dt_bad.push_back(k == 300 ? 0.0 : k == 700 ? -kDt : std::nan(""));
    }
    with_bad.push_back(stream[k]);
    dt_bad.push_back(kDt);
  }
  std::vector<Eigen::Quaterniond> q_bad = run(spec, with_bad, dt_bad);
  const std::vector<double> flag = flagSeries(spec, with_bad, dt_bad, "dt_invalid");
  std::vector<Eigen::Quaterniond> q_kept;
  for (std::size_t k = 0; k < q_bad.size(); ++k) {
    const bool bad = !(dt_bad[k] > 0.0);
    EXPECT_EQ(flag[k], bad ? 1.0 : 0.0) << "k = " << k;
    if (bad) {
      ASSERT_GT(k, 0u);
      ASSERT_EQ(q_bad[k].coeffs(), q_bad[k - 1].coeffs()) << "k = " << k;
    } else {
      q_kept.push_back(q_bad[k]);
    }
  }
  expectSameAttitudes(q_kept, run(spec, stream, std::vector<double>(stream.size(), kDt)));
}

TEST_P(EstimatorContract, AGapIsNotIntegrated) {
  const EstimatorSpec spec = specFor(GetParam(), InitialAttitude::kFirstSample);
  std::vector<ImuSample> stream = randomStream(1000, 6);
  std::vector<double> dt(stream.size(), kDt);
  dt[500] = 5.0;  // five seconds without a sample, ended by a fast reading
  stream[500].gyr_B = Eigen::Vector3d(3.0, -3.0, 3.0);
  const std::vector<Eigen::Quaterniond> q = run(spec, stream, dt);
  EXPECT_EQ(q[500].coeffs(), q[499].coeffs());
  const std::vector<double> flag = flagSeries(spec, stream, dt, "gap");
  EXPECT_EQ(flag[500], 1.0);
  EXPECT_EQ(flag[499], 0.0);
  EXPECT_EQ(flag[501], 0.0);
  for (const auto& qk : q) ASSERT_NEAR(qk.norm(), 1.0, 1e-12);
  // just under the threshold is an ordinary step
  dt[500] = 0.099;
  EXPECT_GT(run(spec, stream, dt)[500].angularDistance(q[499]), 0.1);
}

TEST_P(EstimatorContract, AHeldMagnetometerReadingIsNotFused) {
  const EstimatorSpec spec = specFor(GetParam(), InitialAttitude::kFirstSample);
  // the magnetometer updates at a third of the sample rate; between its updates the source holds
  // its reading (fresh bit clear): what the held samples carry must not matter
  std::vector<ImuSample> held = randomStream(1500, 7);
  std::vector<ImuSample> garbage = held;
  const std::vector<ImuSample> noise = randomStream(1500, 8);
  for (std::size_t k = 0; k < held.size(); ++k) {
    if (k % 3 == 0) continue;
    held[k].mag_B = held[k - k % 3].mag_B;
    held[k].fresh = static_cast<std::uint8_t>(kGyrFresh | kAccFresh);
    garbage[k].mag_B = 3.0 * noise[k].mag_B;
    garbage[k].fresh = held[k].fresh;
  }
  const std::vector<double> dt(held.size(), kDt);
  expectSameAttitudes(run(spec, held, dt), run(spec, garbage, dt));
  if (spec.usesMagnetometer()) {
    const std::vector<double> flag = flagSeries(spec, held, dt, "mag_held");
    EXPECT_EQ(flag[3], 0.0);
    EXPECT_EQ(flag[4], 1.0);
    EXPECT_EQ(flag[5], 1.0);
  }
}

INSTANTIATE_TEST_SUITE_P(AllEstimators, EstimatorContract, ::testing::ValuesIn(estimatorTypeNames()),
                         [](const ::testing::TestParamInfo<std::string_view>& param) {
                           return std::string(param.param);
                         });

}  // namespace
}  // namespace imubench

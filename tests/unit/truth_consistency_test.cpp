// The truth stream is physically consistent with itself and with the environment: the gyro
// integrates to the attitude, the accelerometer is the second difference of the position minus
// gravity, the magnetometer is the field rotated into B. Short script, sampled at the physics rate
// so the discrete relations of MuJoCo's semi-implicit Euler step can be checked tightly:
//   v_{k+1} = v_k + a_k dt,  p_{k+1} = p_k + v_{k+1} dt,  q_{k+1} = q_k exp(omega_{k+1} dt / 2).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include <unistd.h>

#include "imubench/estimator/quaternion.hpp"
#include "imubench/sim/simulate.hpp"

namespace imubench::sim {
namespace {

constexpr std::uint64_t kSeed = 5;

// rest 1 s, shake 3 s, place 2 s, 3 clockwise turns in 5 s, pause 1 s: 12 s
MotionScript shortScript() {
  MotionScript script;
  HandheldShakePhase shake;
  shake.duration_s = 3.0;
  script.steps = {RestPhase{1.0}, shake, PlacePhase{2.0, 0.0}, DeskRotationPhase{3.0, 5.0}, PausePhase{1.0}};
  return script;
}

class TruthConsistency : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    params_.sample_rate_hz = 1000.0;  // = physics rate
    truth_ = simulate(shortScript(), env_, params_, kSeed, &stats_);
  }
  static const TruthSample& at(double t_s) { return truth_[static_cast<std::size_t>(std::lround(t_s * 1000.0))]; }

  static inline Environment env_;
  static inline SimParams params_;
  static inline SimStats stats_;
  static inline TruthStream truth_;
};

TEST_F(TruthConsistency, SamplesStartAtZeroAtTheSampleRateWithPhaseLabels) {
  ASSERT_EQ(truth_.size(), 12001u);
  EXPECT_EQ(stats_.physics_steps, 12001);
  for (std::size_t k = 0; k < truth_.size(); ++k) ASSERT_DOUBLE_EQ(truth_[k].t_s, static_cast<double>(k) * 1e-3);
  EXPECT_EQ(at(0.5).phase, Phase::kRest);
  EXPECT_EQ(at(2.5).phase, Phase::kHandheld);
  EXPECT_EQ(at(5.0).phase, Phase::kPlace);
  EXPECT_EQ(at(8.0).phase, Phase::kDeskRotation);
  EXPECT_EQ(at(12.0).phase, Phase::kPause);
}

TEST_F(TruthConsistency, IntegratingTheGyroReproducesTheAttitude) {
  // MuJoCo rotates by the rate after the step, i.e. the next sample's gyro reading
  Eigen::Quaterniond q = truth_.front().q_WB;
  double max_step_error = 0.0;
  for (std::size_t k = 1; k < truth_.size(); ++k) {
    const Eigen::Quaterniond stepped = integrateBodyRate(truth_[k - 1].q_WB, truth_[k].omega_B, 1e-3);
    max_step_error = std::max(max_step_error, stepped.angularDistance(truth_[k].q_WB));
    q = integrateBodyRate(q, truth_[k].omega_B, 1e-3);
  }
  EXPECT_LT(max_step_error, 1e-12);
  EXPECT_LT(q.angularDistance(truth_.back().q_WB), 1e-9);  // after 12 s and ~30 rad of rotation
}

TEST_F(TruthConsistency, AccelerometerIsSecondDifferenceOfPositionMinusGravityInBody) {
  const Eigen::Vector3d g_W = env_.g_W();
  double max_error = 0.0, max_free = 0.0;
  for (std::size_t k = 1; k + 1 < truth_.size(); ++k) {
    const Eigen::Vector3d a_W = (truth_[k + 1].p_W - 2.0 * truth_[k].p_W + truth_[k - 1].p_W) / 1e-6;
    const Eigen::Vector3d expected_B = truth_[k].q_WB.conjugate() * (a_W - g_W);
    max_error = std::max(max_error, (truth_[k].f_B - expected_B).norm());
    max_free = std::max(max_free, a_W.norm());
  }
  EXPECT_LT(max_error, 1e-5);  // the rounding of a second difference of p ~ 0.75 m at dt = 1 ms
  EXPECT_GT(max_free, 1.0);    // the shake does accelerate the module
}

TEST_F(TruthConsistency, MagnetometerIsTheEarthFieldRotatedIntoBody) {
  const Eigen::Vector3d m_W = env_.m_W();
  for (const TruthSample& s : truth_) {
    ASSERT_LT((s.h_B - s.q_WB.conjugate() * m_W).norm(), 1e-9) << "t = " << s.t_s;
  }
  // the Beijing-like default: 54.5 uT, dip 59 deg, declination -7 deg
  EXPECT_NEAR(m_W.norm(), 54.5, 1e-12);
  EXPECT_NEAR(m_W.z(), -54.5 * std::sin(59.0 * kDegToRad), 1e-12);
  EXPECT_NEAR(std::atan2(m_W.x(), m_W.y()), -7.0 * kDegToRad, 1e-12);
}

TEST_F(TruthConsistency, AtRestFlatTheAccelerometerReadsPlusGUp) {
  for (double t = 0.0; t < 1.0; t += 0.01) {
    ASSERT_LT((at(t).f_B - Eigen::Vector3d(0.0, 0.0, 9.81)).norm(), 1e-9) << "t = " << t;
    ASSERT_LT(at(t).omega_B.norm(), 1e-12) << "t = " << t;
  }
  // the closing pause, after the rotation has come to rest on the desk
  for (double t = 11.0; t <= 12.0; t += 0.01) {
    ASSERT_LT((at(t).f_B - Eigen::Vector3d(0.0, 0.0, 9.81)).norm(), 1e-3) << "t = " << t;
  }
}

TEST_F(TruthConsistency, TrackingOfTheScriptIsWithinMicrometresAndMillidegrees) {
  EXPECT_LT(stats_.max_tracking_error_m, 1e-4);
  EXPECT_LT(stats_.max_tracking_error_rad, 1e-3 * kDegToRad * 20.0);
  // on the desk the pose controller holds the table-top height
  EXPECT_NEAR(at(8.0).p_W.z(), 0.754, 1e-6);
}

TEST_F(TruthConsistency, DeskRotationTurnsMinusThreeTurns) {
  double total = 0.0, last = headingRad(at(6.0).q_WB);
  for (double t = 6.0; t <= 11.5; t += 1e-3) {
    const double h = headingRad(at(t).q_WB);
    total += wrapPi(h - last);
    last = h;
  }
  EXPECT_NEAR(total, -3.0 * 2.0 * kPi, 1e-3);
}

TEST_F(TruthConsistency, SameSeedGivesBitIdenticalStreamsAndAnotherSeedDoesNot) {
  const TruthStream again = simulate(shortScript(), env_, params_, kSeed, nullptr);
  ASSERT_EQ(again.size(), truth_.size());
  auto same = [](const TruthSample& a, const TruthSample& b) {
    return std::memcmp(a.q_WB.coeffs().data(), b.q_WB.coeffs().data(), 4 * sizeof(double)) == 0 &&
           std::memcmp(a.omega_B.data(), b.omega_B.data(), 3 * sizeof(double)) == 0 &&
           std::memcmp(a.f_B.data(), b.f_B.data(), 3 * sizeof(double)) == 0 &&
           std::memcmp(a.h_B.data(), b.h_B.data(), 3 * sizeof(double)) == 0 &&
           std::memcmp(a.p_W.data(), b.p_W.data(), 3 * sizeof(double)) == 0 && a.t_s == b.t_s &&
           a.phase == b.phase;
  };
  for (std::size_t k = 0; k < truth_.size(); ++k) ASSERT_TRUE(same(truth_[k], again[k])) << "sample " << k;
  const TruthStream other = simulate(shortScript(), env_, params_, kSeed + 1, nullptr);
  EXPECT_FALSE(same(truth_[2500], other[2500]));
}

// rest 0.5 s, turntable 6 s at 45 deg/s (1 s ramps), free acceleration 8 s at 3 m/s^2, pause 0.5 s
MotionScript handlingScript() {
  MotionScript script;
  FreeAccelerationPhase accel;
  accel.duration_s = 8.0;
  script.steps = {RestPhase{0.5}, TurntablePhase{6.0, 45.0 * kDegToRad, 1.0}, accel, PausePhase{0.5}};
  return script;
}

class HandlingTruth : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    params_.sample_rate_hz = 1000.0;
    truth_ = simulate(handlingScript(), Environment{}, params_, kSeed, &stats_);
  }
  static const TruthSample& at(double t_s) { return truth_[static_cast<std::size_t>(std::lround(t_s * 1000.0))]; }

  static inline SimParams params_;
  static inline SimStats stats_;
  static inline TruthStream truth_;
};

TEST_F(HandlingTruth, TurntableGyroReadsTheConfiguredRateAboutUp) {
  EXPECT_EQ(at(3.0).phase, Phase::kTurntable);
  for (double t = 2.0; t <= 5.5; t += 0.01) {  // between the ramps (1.5 s to 5.5 s)
    const Eigen::Vector3d omega_W = at(t).q_WB * at(t).omega_B;
    ASSERT_NEAR(omega_W.z() * kRadToDeg, 45.0, 1e-3) << "t = " << t;
    ASSERT_LT(omega_W.head<2>().norm() * kRadToDeg, 1e-3) << "t = " << t;
  }
}

TEST_F(HandlingTruth, FreeAccelerationHasTheConfiguredRmsOfSpecificForceMinusGravity) {
  const Eigen::Vector3d g_W = Environment{}.g_W();
  const Trajectory reference(handlingScript(), kSeed, at(0.0).p_W);
  double sum2 = 0.0, reference2 = 0.0;
  int n = 0;
  for (double t = 7.5; t < 13.5; t += 1e-3, ++n) {  // between the ramps (6.5 s + 1 s to 14.5 s - 1 s)
    const TruthSample& s = at(t);
    EXPECT_EQ(s.phase, Phase::kFreeAcceleration);
    // f_B = R^T (a_W - g_W): the kinematic acceleration is f_B + R^T g_W
    sum2 += (s.f_B + s.q_WB.conjugate() * g_W).squaredNorm();
    reference2 += reference.at(s.t_s).a_W.squaredNorm();
  }
  const double rms = std::sqrt(sum2 / n);
  // the script's plateau RMS is accel_rms exactly; tracking by the PD loop costs a little
  EXPECT_NEAR(std::sqrt(reference2 / n), 3.0, 1e-3);
  EXPECT_NEAR(rms, 3.0, 0.03);
  EXPECT_LT(stats_.max_tracking_error_m, 1e-4);
}

TEST(TruthSimulation, DecimatesToTheSampleRate) {
  SimParams params;  // 1 kHz physics, 100 Hz samples
  const TruthStream truth = simulate(shortScript(), Environment{}, params, kSeed);
  ASSERT_EQ(truth.size(), 1201u);
  EXPECT_DOUBLE_EQ(truth[1].t_s, 0.01);
  EXPECT_DOUBLE_EQ(truth.back().t_s, 12.0);
}

bool sameSample(const TruthSample& a, const TruthSample& b) {
  return a.t_s == b.t_s && a.q_WB.coeffs() == b.q_WB.coeffs() && a.omega_B == b.omega_B && a.f_B == b.f_B &&
         a.h_B == b.h_B && a.p_W == b.p_W && a.phase == b.phase;
}

TEST(TruthSimulation, TheStepsBetweenSamplesSkipOnlyWorkNothingReads) {
  // the sensors run only at sampling steps: at 100 Hz the samples are, bit for bit, every tenth of
  // the 1 kHz stream, whose steps all run them
  SimParams every_step;
  every_step.sample_rate_hz = 1000.0;
  const TruthStream dense = simulate(shortScript(), Environment{}, every_step, kSeed);
  const TruthStream sparse = simulate(shortScript(), Environment{}, SimParams{}, kSeed);
  ASSERT_EQ(dense.size(), 10 * (sparse.size() - 1) + 1);
  for (std::size_t i = 0; i < sparse.size(); ++i) {
    ASSERT_TRUE(sameSample(sparse[i], dense[10 * i])) << "sample " << i;
  }
  // contacts and the constraint solver are skipped when no geom can touch another: a module that
  // could collide, over a table that cannot, runs both and gives the same bits
  std::ifstream in(defaultModelFile());
  std::stringstream text;
  text << in.rdbuf();
  std::string model = text.str();
  const auto replace = [&model](const std::string& from, const std::string& to) {
    const std::size_t at = model.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    model.replace(at, from.size(), to);
  };
  replace(R"(contype="0" conaffinity="0")", R"(contype="1" conaffinity="1")");
  replace(R"(<geom name="table")", R"(<geom name="table" contype="0" conaffinity="0")");
  const std::filesystem::path file = std::filesystem::temp_directory_path() /
                                     ("imubench_colliding_module_" + std::to_string(::getpid()) + ".xml");
  std::ofstream(file) << model;
  SimParams colliding;
  colliding.model_file = file.string();
  const TruthStream checked = simulate(shortScript(), Environment{}, colliding, kSeed);
  std::filesystem::remove(file);
  ASSERT_EQ(checked.size(), sparse.size());
  for (std::size_t i = 0; i < sparse.size(); ++i) {
    ASSERT_TRUE(sameSample(checked[i], sparse[i])) << "sample " << i;
  }
}

TEST(TruthSimulation, ReportsBadModelsAndParameters) {
  SimParams params;
  params.model_file = "/nonexistent/module.xml";
  try {
    simulate(shortScript(), Environment{}, params, kSeed);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/module.xml"), std::string::npos) << e.what();
  }
  params = SimParams{};
  params.sample_rate_hz = 300.0;  // 1000 / 300 is not whole
  std::vector<std::string> errors;
  params.validate("sim", errors);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].find("sim.sample_rate_hz = 300"), std::string::npos) << errors[0];
  EXPECT_THROW(simulate(shortScript(), Environment{}, params, kSeed), std::invalid_argument);
}

TEST(TruthSimulation, InstabilityThrowsInsteadOfSilentlyResettingAndWritesNoLog) {
  // a NaN in the script reaches qacc: MuJoCo would warn, reset to t = 0 and carry on
  MotionScript script;
  HandheldShakePhase shake;
  shake.rotation_rate_rms = std::numeric_limits<double>::quiet_NaN();
  script.steps = {RestPhase{0.5}, shake};
  try {
    simulate(script, Environment{}, SimParams{}, kSeed);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("unstable at t = 0.5"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists("MUJOCO_LOG.TXT"));
}

}  // namespace
}  // namespace imubench::sim

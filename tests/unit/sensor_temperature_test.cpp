// Temperature dependence and the hard-iron step against their definitions (temperature.hpp,
// sensor_model.hpp), and every new term off leaving the bits of a run unchanged.
#include "imubench/sim/temperature.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <ostream>
#include <string>
#include <vector>

#include "imubench/sim/sensor_model.hpp"
#include "sensor_test_support.hpp"

namespace imubench::sim {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using namespace testing;

/// A warm-up from 10 to 40 degC with tau = 50 s, reference 25 degC.
TemperatureParams warmUp() {
  TemperatureParams t;
  t.start_degC = 10.0;
  t.end_degC = 40.0;
  t.time_constant_s = 50.0;
  t.reference_degC = 25.0;
  return t;
}

/// The hand-written profile of warmUp(): T(t) = 40 - 30 e^(-t / 50).
double warmUpAt(double t_s) { return 40.0 - 30.0 * std::exp(-t_s / 50.0); }

TEST(TemperatureProfile, ExponentialWarmUpAtHandWorkedPoints) {
  const TemperatureParams p = warmUp();
  EXPECT_DOUBLE_EQ(temperatureAt(p, 0.0), 10.0);
  EXPECT_NEAR(temperatureAt(p, 50.0), 28.963616764856, 1e-9);     // 40 - 30 / e
  EXPECT_NEAR(temperatureAt(p, 50.0 * std::log(2.0)), 25.0, 1e-12);  // halfway: the reference
  EXPECT_NEAR(temperatureAt(p, 1e5), 40.0, 1e-12);
  // the series starts at the first sample, whatever its time
  TruthStream truth = makeTruth(3, 10.0);
  for (auto& s : truth) s.t_s += 100.0;
  SensorParams params;
  params.temperature = p;
  SensorTruth sensor_truth;
  measure(truth, params, 1, &sensor_truth);
  const std::vector<double>& T = sensor_truth.temperature_degC;
  EXPECT_DOUBLE_EQ(T[0], 10.0);
  EXPECT_NEAR(T[2], warmUpAt(0.2), 1e-12);
}

/// One of the two sensors with temperature terms: where its reading, truth, coefficients and
/// bias series live.
struct TemperatureCase {
  const char* name;
  Vector3d ImuSample::*reading;
  Vector3d TruthSample::*truth;
  Vector3d& (*bias_coeff)(SensorParams&);
  Vector3d& (*scale_coeff)(SensorParams&);
  Matrix3d& (*scale_misalignment)(SensorParams&);
  std::vector<Vector3d> SensorTruth::*bias_series;
};

void PrintTo(const TemperatureCase& c, std::ostream* os) { *os << c.name; }

class TemperatureTerms : public ::testing::TestWithParam<TemperatureCase> {};

TEST_P(TemperatureTerms, BiasFollowsTheProfileAndIsPartOfTheTotalBiasSeries) {
  const TemperatureCase& c = GetParam();
  const TruthStream truth = makeTruth(2000, 10.0);  // 200 s
  SensorParams p = noiseFree();
  p.temperature = warmUp();
  const Vector3d coeff(0.01, -0.02, 0.005);  // per degC, in SI units of the sensor
  c.bias_coeff(p) = coeff;
  SensorTruth st;
  const ImuStream imu = measure(truth, p, 4, &st);
  ASSERT_EQ(st.temperature_degC.size(), truth.size());
  for (std::size_t k = 0; k < truth.size(); ++k) {
    const double dT = warmUpAt(truth[k].t_s) - 25.0;
    EXPECT_NEAR(st.temperature_degC[k], warmUpAt(truth[k].t_s), 1e-12) << k;
    EXPECT_LT((imu[k].*c.reading - truth[k].*c.truth - coeff * dT).norm(), 1e-12) << c.name << " " << k;
    EXPECT_LT(((st.*c.bias_series)[k] - coeff * dT).norm(), 1e-12) << c.name << " " << k;
  }
  // at t = 0 the module is 15 degC below the reference: bias -15 coeff
  EXPECT_LT(((st.*c.bias_series)[0] - Vector3d(-0.15, 0.3, -0.075)).norm(), 1e-12);
}

TEST_P(TemperatureTerms, ScaleFollowsTheProfileOnTheDiagonalOfM) {
  const TemperatureCase& c = GetParam();
  const TruthStream truth = makeTruth(2000, 10.0);
  SensorParams p = noiseFree();
  p.temperature = warmUp();
  Matrix3d M;
  M << 0.01, 0.002, 0.0,
       -0.001, -0.02, 0.003,
       0.0, 0.004, 0.005;
  c.scale_misalignment(p) = M;
  const Vector3d coeff(1000e-6, -500e-6, 0.0);  // 1000 and -500 ppm/degC
  c.scale_coeff(p) = coeff;
  const ImuStream imu = measure(truth, p, 4);
  for (std::size_t k = 0; k < truth.size(); ++k) {
    const double dT = warmUpAt(truth[k].t_s) - 25.0;
    Matrix3d M_k = M;
    M_k(0, 0) += 1000e-6 * dT;
    M_k(1, 1) -= 500e-6 * dT;
    const Vector3d expected = (Matrix3d::Identity() + M_k) * (truth[k].*c.truth);
    EXPECT_LT((imu[k].*c.reading - expected).norm(), 1e-12) << c.name << " " << k;
  }
  // hand-worked at t = 0 (dT = -15): x scales by 1 + 0.01 - 0.015 = 0.995 (plus misalignment)
  const Vector3d x0 = truth[0].*c.truth;
  EXPECT_NEAR((imu[0].*c.reading)(0), 0.995 * x0(0) + 0.002 * x0(1), 1e-12);
}

INSTANTIATE_TEST_SUITE_P(
    Sensors, TemperatureTerms,
    ::testing::Values(
        TemperatureCase{"gyro", &ImuSample::gyr_B, &TruthSample::omega_B,
                        [](SensorParams& p) -> Vector3d& { return p.gyro.bias_temp_coeff; },
                        [](SensorParams& p) -> Vector3d& { return p.gyro.scale_temp_coeff; },
                        [](SensorParams& p) -> Matrix3d& { return p.gyro.scale_misalignment; },
                        &SensorTruth::gyro_bias_B},
        TemperatureCase{"accel", &ImuSample::acc_B, &TruthSample::f_B,
                        [](SensorParams& p) -> Vector3d& { return p.accel.bias_temp_coeff; },
                        [](SensorParams& p) -> Vector3d& { return p.accel.scale_temp_coeff; },
                        [](SensorParams& p) -> Matrix3d& { return p.accel.scale_misalignment; },
                        &SensorTruth::accel_bias_series_B}),
    [](const auto& test) { return std::string(test.param.name); });

TEST(TemperatureTerms, YamlUnitsAreDegPerSecondAndPpmPerDegC) {
  // 1 deg/s/degC and 1 ppm/degC in YAML are kDegToRad rad/s/degC and 1e-6 /degC inside
  struct Units {
    std::vector<std::pair<std::string, double>> to_yaml;
    void value(const Field& f, Vector3d&) { to_yaml.emplace_back(f.key, f.to_yaml); }
    void value(const Field&, double&) {}
    void value(const Field&, Matrix3d&) {}
  } units;
  GyroParams g;
  g.visit(units);
  AccelParams a;
  a.visit(units);
  auto factor = [&](const std::string& key, std::size_t nth) {
    std::size_t seen = 0;
    for (const auto& [k, f] : units.to_yaml) {
      if (k == key && seen++ == nth) return f;
    }
    return 0.0;
  };
  EXPECT_DOUBLE_EQ(factor("bias_temp_coeff_dps_per_degC", 0), kRadToDeg);
  EXPECT_DOUBLE_EQ(factor("scale_temp_coeff_ppm_per_degC", 0), 1e6);
  EXPECT_DOUBLE_EQ(factor("bias_temp_coeff_mps2_per_degC", 0), 1.0);
  EXPECT_DOUBLE_EQ(factor("scale_temp_coeff_ppm_per_degC", 1), 1e6);
}

TEST(HardIronStep, AppearsAtItsTimeAndIsRecordedInTheVSeries) {
  const TruthStream truth = makeTruth(500, 100.0);
  SensorParams p = noiseFree();
  const Vector3d V(25.0, -40.0, 15.0), step(5.0, 0.0, -3.0);
  p.mag.hard_iron = V;
  p.mag.hard_iron_step = step;
  p.mag.hard_iron_step_time_s = 2.005;  // between samples 200 and 201: on from 201
  SensorTruth st;
  const ImuStream imu = measure(truth, p, 2, &st);
  ASSERT_EQ(st.hard_iron_V_series_uT.size(), truth.size());
  for (std::size_t k = 0; k < truth.size(); ++k) {
    const Vector3d V_k = k >= 201 ? Vector3d(V + step) : V;
    EXPECT_LT((imu[k].mag_B - truth[k].h_B - V_k).norm(), 1e-12) << k;
    EXPECT_TRUE(sameBits(st.hard_iron_V_series_uT[k], V_k)) << k;
  }
  EXPECT_TRUE(sameBits(st.hard_iron_V_uT, V));  // V at the first sample
}

TEST(HardIronStep, WithAnEndTimeIsOnOverItsWindowOnly) {
  const TruthStream truth = makeTruth(500, 100.0);
  SensorParams p = noiseFree();
  const Vector3d V(25.0, -40.0, 15.0), step(5.0, 0.0, -3.0);
  p.mag.hard_iron = V;
  p.mag.hard_iron_step = step;
  p.mag.hard_iron_step_time_s = 1.0;        // on from sample 100
  p.mag.hard_iron_step_end_time_s = 3.005;  // between samples 300 and 301: off from 301
  SensorTruth st;
  const ImuStream imu = measure(truth, p, 2, &st);
  for (std::size_t k = 0; k < truth.size(); ++k) {
    const Vector3d V_k = k >= 100 && k <= 300 ? Vector3d(V + step) : V;
    EXPECT_LT((imu[k].mag_B - truth[k].h_B - V_k).norm(), 1e-12) << k;
    EXPECT_TRUE(sameBits(st.hard_iron_V_series_uT[k], V_k)) << k;
  }
  std::vector<std::string> errors;
  p.mag.validate("sensor.mag", errors);
  EXPECT_TRUE(errors.empty());
  p.mag.hard_iron_step_end_time_s = 0.5;  // before the start
  p.mag.validate("sensor.mag", errors);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0], "sensor.mag.hard_iron_step_end_time_s = 0.5: must be > sensor.mag.hard_iron_step_time_s = 1 (s), "
                       "or 0 (the step stays on)");
}

TEST(HardIronStep, WithLatencyAppearsThatMuchLater) {
  const TruthStream truth = makeTruth(500, 100.0);
  SensorParams p = noiseFree();
  p.mag.hard_iron_step = Vector3d(0.0, 10.0, 0.0);
  p.mag.hard_iron_step_time_s = 2.0;
  p.timing.mag_latency_s = 0.05;  // the magnet is seen with the field, 5 samples late
  SensorTruth st;
  measure(truth, p, 2, &st);
  EXPECT_EQ(st.hard_iron_V_series_uT[204].y(), 0.0);
  EXPECT_EQ(st.hard_iron_V_series_uT[206].y(), 10.0);
}

TEST(NewSensorTerms, OffLeaveEveryBitUnchanged) {
  const TruthStream truth = makeTruth(3000, 100.0);
  const SensorParams base = allTermsOn();
  SensorParams off = base;
  // parameters that only matter once their term is on
  off.temperature = warmUp();               // coefficients 0: the profile has no effect
  off.mag.hard_iron_step_time_s = 7.0;      // step 0
  off.timing = TimingParams{};              // all 0 (explicitly: rate, latency, jitter, drops)
  SensorTruth st_base, st_off;
  const ImuStream a = measure(truth, base, 13, &st_base);
  const ImuStream b = measure(truth, off, 13, &st_off);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(a[k].t_s, truth[k].t_s);
    ASSERT_EQ(b[k].t_s, truth[k].t_s);
    ASSERT_TRUE(sameBits(a[k].gyr_B, b[k].gyr_B) && sameBits(a[k].acc_B, b[k].acc_B) &&
                sameBits(a[k].mag_B, b[k].mag_B))
        << k;
    ASSERT_TRUE(sameBits(st_base.gyro_bias_B[k], st_off.gyro_bias_B[k])) << k;
  }
  // and the model before these terms is reproduced: mag = W h + V + noise with V constant
  for (const Vector3d& V_k : st_base.hard_iron_V_series_uT) ASSERT_TRUE(sameBits(V_k, base.mag.hard_iron));
}

}  // namespace
}  // namespace imubench::sim

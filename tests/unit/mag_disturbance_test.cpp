// Magnetic disturbances (sim/mag_disturbance.hpp): the dipole field against hand-worked values,
// each modification of the Earth field keeps what it must keep, labels exactly on [start, end],
// the field added in the body frame, and an undisturbed stream left bit-identical.

#include "imubench/sim/mag_disturbance.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace imubench::sim {
namespace {

constexpr double kTol = 1e-12;

/// Inclination (rad, positive down) and declination (rad, east of north) of a field in W.
double inclinationOf(const Eigen::Vector3d& m) { return std::atan2(-m.z(), std::hypot(m.x(), m.y())); }
double declinationOf(const Eigen::Vector3d& m) { return std::atan2(m.x(), m.y()); }

/// The disturbed Earth field m'_W at full weight of one modification.
Eigen::Vector3d modified(const MagDisturbance& d, const Environment& env) {
  return env.m_W() + disturbanceField_W_uT({d}, env, 0.5 * (window(d).start_s + window(d).end_s), Eigen::Vector3d::Zero());
}

template <class D>
D inWindow(D d, double start_s = 10.0, double end_s = 20.0, double ramp_s = 0.0) {
  d.start_s = start_s;
  d.end_s = end_s;
  d.ramp_s = ramp_s;
  return d;
}

TEST(DipoleField, OnAxisIsTwoMu0MOver4PiR3) {
  // mu0 / (4 pi) = 1e-7 T m / A; m = 1 A m^2 at r = 0.1 m: 2e-7 / 1e-3 T = 200 uT along m
  const Eigen::Vector3d b = dipoleField_uT(Eigen::Vector3d(0, 0, 0.1), Eigen::Vector3d(0, 0, 1.0));
  EXPECT_NEAR(b.x(), 0.0, kTol);
  EXPECT_NEAR(b.y(), 0.0, kTol);
  EXPECT_NEAR(b.z(), 200.0, 1e-9);
  // the opposite side of the axis: the same field (even in r)
  EXPECT_NEAR(dipoleField_uT(Eigen::Vector3d(0, 0, -0.1), Eigen::Vector3d(0, 0, 1.0)).z(), 200.0, 1e-9);
}

TEST(DipoleField, EquatorialIsMinusMu0MOver4PiR3AndFallsAsRCubed) {
  const Eigen::Vector3d m(0, 0.5, 0);  // A m^2
  const Eigen::Vector3d b = dipoleField_uT(Eigen::Vector3d(0.2, 0, 0), m);
  // -1e-7 * 0.5 / 0.008 T = -6.25 uT along m
  EXPECT_NEAR(b.x(), 0.0, kTol);
  EXPECT_NEAR(b.y(), -6.25, 1e-12);
  EXPECT_NEAR(b.z(), 0.0, kTol);
  EXPECT_NEAR(dipoleField_uT(Eigen::Vector3d(0.4, 0, 0), m).y(), -6.25 / 8.0, 1e-12);
}

TEST(EarthFieldModification, MagnitudeOnlyKeepsTheDirection) {
  const Environment env;
  MagnitudeDisturbance d = inWindow(MagnitudeDisturbance{});
  d.scale = 1.3;
  const Eigen::Vector3d m = modified(d, env);
  EXPECT_NEAR(m.norm(), 1.3 * 54.5, 1e-9);
  EXPECT_NEAR(m.normalized().dot(env.m_W().normalized()), 1.0, kTol);
}

TEST(EarthFieldModification, InclinationOnlyKeepsHorizontalDirectionAndMagnitude) {
  const Environment env;  // I = 59 deg, D = -7 deg
  InclinationDisturbance d = inWindow(InclinationDisturbance{});
  d.delta = -15.0 * kDegToRad;
  const Eigen::Vector3d m = modified(d, env);
  EXPECT_NEAR(m.norm(), 54.5, 1e-9);
  EXPECT_NEAR(inclinationOf(m), 44.0 * kDegToRad, 1e-12);
  EXPECT_NEAR(declinationOf(m), -7.0 * kDegToRad, 1e-12);
}

TEST(EarthFieldModification, HorizontalRotationKeepsInclinationAndMagnitude) {
  const Environment env;
  HorizontalRotationDisturbance d = inWindow(HorizontalRotationDisturbance{});
  d.delta = 30.0 * kDegToRad;  // counter-clockwise from above: the declination (east of north) drops by 30 deg
  const Eigen::Vector3d m = modified(d, env);
  EXPECT_NEAR(m.norm(), 54.5, 1e-9);
  EXPECT_NEAR(inclinationOf(m), 59.0 * kDegToRad, 1e-12);
  EXPECT_NEAR(declinationOf(m), -37.0 * kDegToRad, 1e-12);
}

TEST(DisturbanceWindow, RampIsASmoothStepInsideTheWindow) {
  const OffsetDisturbance d = inWindow(OffsetDisturbance{}, 10.0, 20.0, 2.0);
  EXPECT_EQ(d.weight(9.999), 0.0);
  EXPECT_EQ(d.weight(10.0), 0.0);
  EXPECT_NEAR(d.weight(11.0), 0.5, kTol);  // the quintic smoothstep is symmetric about its middle
  EXPECT_EQ(d.weight(12.0), 1.0);
  EXPECT_EQ(d.weight(15.0), 1.0);
  EXPECT_NEAR(d.weight(19.0), 0.5, kTol);
  EXPECT_EQ(d.weight(20.0), 0.0);
  EXPECT_EQ(inWindow(OffsetDisturbance{}, 10.0, 20.0, 0.0).weight(10.0), 1.0);  // no ramp: a step
}

TEST(DisturbanceLabel, ExactlyOnTheClosedWindowOneBitPerItem) {
  const std::vector<MagDisturbance> list = {inWindow(OffsetDisturbance{}, 1.0, 2.0),
                                            inWindow(MagnitudeDisturbance{}, 1.5, 3.0)};
  EXPECT_EQ(disturbanceLabel(list, std::nextafter(1.0, 0.0)), 0);
  EXPECT_EQ(disturbanceLabel(list, 1.0), 1);
  EXPECT_EQ(disturbanceLabel(list, 1.5), 3);
  EXPECT_EQ(disturbanceLabel(list, 2.0), 3);
  EXPECT_EQ(disturbanceLabel(list, std::nextafter(2.0, 3.0)), 2);
  EXPECT_EQ(disturbanceLabel(list, 3.0), 2);
  EXPECT_EQ(disturbanceLabel(list, std::nextafter(3.0, 4.0)), 0);
}

TruthStream stream(double dt_s, int samples) {
  TruthStream truth(static_cast<std::size_t>(samples));
  const Environment env;
  for (int k = 0; k < samples; ++k) {
    TruthSample& s = truth[static_cast<std::size_t>(k)];
    s.t_s = k * dt_s;
    s.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(0.1 * k, Eigen::Vector3d(0.2, -0.3, 1.0).normalized()));
    s.p_W = Eigen::Vector3d(0.0, 0.0, 0.754);
    s.h_B = s.q_WB.conjugate() * env.m_W();
  }
  return truth;
}

TEST(ApplyMagDisturbances, NoListLeavesTheStreamBitIdentical) {
  const TruthStream truth = stream(0.1, 50);
  const TruthStream out = applyMagDisturbances(truth, {}, Environment{});
  ASSERT_EQ(out.size(), truth.size());
  for (std::size_t k = 0; k < truth.size(); ++k) {
    EXPECT_EQ(std::memcmp(out[k].h_B.data(), truth[k].h_B.data(), sizeof(double) * 3), 0);
    EXPECT_EQ(out[k].disturbance, 0);
  }
}

TEST(ApplyMagDisturbances, AddsTheWorldFieldInTheBodyFrameInsideTheWindowOnly) {
  const TruthStream truth = stream(0.1, 50);
  const OffsetDisturbance offset = [] {
    OffsetDisturbance d = inWindow(OffsetDisturbance{}, 1.0, 2.0);
    d.field_W_uT = Eigen::Vector3d(0.0, 20.0, -5.0);
    return d;
  }();
  const TruthStream out = applyMagDisturbances(truth, {offset}, Environment{});
  for (std::size_t k = 0; k < truth.size(); ++k) {
    const bool inside = truth[k].t_s >= 1.0 && truth[k].t_s <= 2.0;
    EXPECT_EQ(out[k].disturbance, inside ? 1 : 0) << k;
    if (!inside) {
      EXPECT_EQ(std::memcmp(out[k].h_B.data(), truth[k].h_B.data(), sizeof(double) * 3), 0) << k;
      continue;
    }
    // h_B = R_WB^T (m_W + b_W): the disturbed field rotated into the body
    const Eigen::Vector3d expected = truth[k].q_WB.toRotationMatrix().transpose() *
                                     (Environment{}.m_W() + Eigen::Vector3d(0.0, 20.0, -5.0));
    EXPECT_NEAR((out[k].h_B - expected).norm(), 0.0, 1e-12) << k;
  }
}

TEST(ApplyMagDisturbances, ADipoleTooCloseToTheModuleFailsNamingIt) {
  DipoleDisturbance dipole = inWindow(DipoleDisturbance{}, 1.0, 2.0);
  dipole.position_W_m = Eigen::Vector3d(0.01, 0.0, 0.754);  // 1 cm from the module
  try {
    applyMagDisturbances(stream(0.1, 50), {OffsetDisturbance{}, dipole}, Environment{});
    ADD_FAILURE() << "expected a failure";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("disturbances[1] (dipole): the module is 0.01 m from the dipole"),
              std::string::npos)
        << e.what();
  }
}

TEST(ValidateDisturbances, NamesTheKeyAndTheRule) {
  const Environment env;  // I = 59 deg
  InclinationDisturbance steep = inWindow(InclinationDisturbance{});
  steep.delta = 40.0 * kDegToRad;
  const std::vector<MagDisturbance> list = {inWindow(OffsetDisturbance{}, 5.0, 5.0),
                                            inWindow(MagnitudeDisturbance{}, 5.0, 9.0, 2.5), steep};
  std::vector<std::string> errors;
  validateDisturbances(list, env, "disturbances", errors);
  ASSERT_EQ(errors.size(), 3u);
  EXPECT_EQ(errors[0], "disturbances[0].end_s = 5: must be > start_s = 5");
  EXPECT_EQ(errors[1], "disturbances[1].ramp_s = 2.5: must be <= (end_s - start_s) / 2 = 2");
  EXPECT_EQ(errors[2],
            "disturbances[2].delta_deg = 40: environment.inclination_deg + delta_deg = 99: must stay in [-90, 90]");

  errors.clear();
  validateDisturbances(std::vector<MagDisturbance>(9, inWindow(OffsetDisturbance{})), env, "disturbances", errors);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0], "disturbances: 9 disturbances: at most 8 (one bit each in the truth label)");
}

}  // namespace
}  // namespace imubench::sim

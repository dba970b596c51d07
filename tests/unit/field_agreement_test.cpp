// The field-direction test against the gyro (field_agreement.hpp): hand-worked angles in the
// horizontal plane, a body turning in a constant field never flagged, a field turned in the world
// flagged and, once it turns back, agreeing again without having been learned.
#include "imubench/estimator/field_agreement.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "imubench/estimator/quaternion.hpp"

namespace imubench {
namespace {

const Eigen::Vector3d kUp = Eigen::Vector3d::UnitZ();

FieldAgreementState startedAt(const Eigen::Vector3d& h_B) {
  FieldAgreementState s;
  fieldAgreementRestart(h_B, s);
  return s;
}

TEST(FieldAgreement, TheAngleIsTheHorizontalOne) {
  const FieldAgreementParams p;
  const double dip = 60 * kDegToRad;
  const Eigen::Vector3d h(0.0, 50.0 * std::cos(dip), -50.0 * std::sin(dip));  // north and down
  FieldAgreementState s = startedAt(h);
  // turned 8 deg about the vertical: 8 deg (the full angle between the vectors is about 8 cos(dip) = 4 deg)
  const Eigen::Vector3d turned = Eigen::AngleAxisd(8 * kDegToRad, kUp) * h;
  EXPECT_TRUE(fieldAgreementCheck(p, turned, kUp, 0.0, s));
  EXPECT_NEAR(s.angle_rad * kRadToDeg, 8.0, 1e-9);
  // only the dip changed (a turn about the horizontal east axis): 0
  const Eigen::Vector3d dipped = Eigen::AngleAxisd(20 * kDegToRad, Eigen::Vector3d::UnitX()) * h;
  EXPECT_TRUE(fieldAgreementCheck(p, dipped, kUp, 0.0, s));
  EXPECT_NEAR(s.angle_rad, 0.0, 1e-12);
  // beyond the 10 deg threshold
  const Eigen::Vector3d far = Eigen::AngleAxisd(-25 * kDegToRad, kUp) * h;
  EXPECT_FALSE(fieldAgreementCheck(p, far, kUp, 0.0, s));
  EXPECT_NEAR(s.angle_rad * kRadToDeg, 25.0, 1e-9);
}

TEST(FieldAgreement, AWeakHorizontalFieldWidensTheThresholdByItsNoise) {
  const FieldAgreementParams p;  // 10 deg or 5 sigma
  const Eigen::Vector3d h(0.0, 5.0, -50.0);  // 5 uT horizontal
  FieldAgreementState s = startedAt(h);
  const Eigen::Vector3d turned = Eigen::AngleAxisd(20 * kDegToRad, kUp) * h;
  EXPECT_FALSE(fieldAgreementCheck(p, turned, kUp, 0.1, s));  // 5 * 0.1 / 5 rad = 5.7 deg: 10 deg holds
  EXPECT_TRUE(fieldAgreementCheck(p, turned, kUp, 0.5, s));   // 5 * 0.5 / 5 rad = 28.6 deg
}

TEST(FieldAgreement, OffOrWithoutAReferenceEveryReadingAgrees) {
  FieldAgreementParams p;
  FieldAgreementState s;
  const Eigen::Vector3d h(0.0, 20.0, -40.0);
  EXPECT_TRUE(fieldAgreementCheck(p, h, kUp, 0.3, s));
  s = startedAt(h);
  p.enabled = false;
  EXPECT_TRUE(fieldAgreementCheck(p, -h, kUp, 0.3, s));
}

// The body spins about a tilted axis at 200 deg/s in a constant field, the gyro exact: the
// prediction carries the field along, so the angle stays at rounding level.
TEST(FieldAgreement, ABodyTurningInAConstantFieldAgrees) {
  const FieldAgreementParams p;
  const Eigen::Vector3d m_W(0.0, 22.0, -40.0);
  const Eigen::Vector3d omega_B = 200 * kDegToRad * Eigen::Vector3d(0.3, -0.5, 0.81).normalized();
  const double dt = 0.01;
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  FieldAgreementState s = startedAt(q.conjugate() * m_W);
  double worst = 0.0;
  for (int k = 0; k < 1000; ++k) {
    q = integrateBodyRate(q, omega_B, dt);
    fieldAgreementPredict(quaternionFromVector(omega_B * dt), s);
    const Eigen::Vector3d h_B = q.conjugate() * m_W;
    const Eigen::Vector3d up_B = q.conjugate() * kUp;
    ASSERT_TRUE(fieldAgreementCheck(p, h_B, up_B, 0.0, s)) << k;
    worst = std::max(worst, s.angle_rad);
    fieldAgreementAccept(p, h_B, dt, s);
  }
  EXPECT_LT(worst, 1e-9);
}

// At rest, the world field's horizontal part turns by 30 deg within 0.5 s, stays for 5 s and turns
// back. A first-order tracker with tau 1 s lags a 60 deg/s ramp by 60 (1 - e^-t) deg: 10 deg after
// about 0.18 s. While flagged the prediction is held (the caller does not accept), so the reading
// agrees again as soon as the field is back; the little it followed of the ramp before the flag
// (the ramp's 10.8 deg less the 10 deg lag, under 1 deg) decays with tau afterwards.
TEST(FieldAgreement, AFieldTurnedInTheWorldIsFlaggedAndAgreesOnceItTurnsBack) {
  const FieldAgreementParams p;
  const Eigen::Vector3d m_W(0.0, 22.0, -40.0);
  const double dt = 0.01;
  FieldAgreementState s = startedAt(m_W);
  int first_flag = -1, last_flag = -1;
  for (int k = 0; k < 800; ++k) {
    const double t = k * dt;
    double turn_deg = 0.0;
    if (t >= 1.0 && t < 1.5) turn_deg = 60.0 * (t - 1.0);
    if (t >= 1.5 && t < 6.5) turn_deg = 30.0;
    if (t >= 6.5 && t < 7.0) turn_deg = 30.0 - 60.0 * (t - 6.5);
    const Eigen::Vector3d h_B = Eigen::AngleAxisd(turn_deg * kDegToRad, kUp) * m_W;
    fieldAgreementPredict(Eigen::Quaterniond::Identity(), s);  // the module holds still
    if (fieldAgreementCheck(p, h_B, kUp, 0.3, s)) {
      fieldAgreementAccept(p, h_B, dt, s);
    } else {
      if (first_flag < 0) first_flag = k;
      last_flag = k;
    }
  }
  EXPECT_NEAR(first_flag * dt, 1.0 + 0.18, 0.03);
  EXPECT_GT(last_flag * dt, 6.5);  // flagged until the field turns back ...
  EXPECT_LT(last_flag * dt, 7.0);  // ... and no longer
  EXPECT_LT(s.angle_rad * kRadToDeg, 1.0);
}

}  // namespace
}  // namespace imubench

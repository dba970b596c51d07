// Pins the MuJoCo and Eigen conventions the truth simulation relies on (design.md, style.md 6),
// on the real module model: a free body with sensors on its site "imu".
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <memory>

namespace {

void ignoreWarning(const char*) {}

class MujocoConventions : public ::testing::Test {
 protected:
  void SetUp() override {
    mju_user_warning = ignoreWarning;  // no MUJOCO_LOG.TXT
    char error[1000] = "";
    model_.reset(mj_loadXML(IMUBENCH_SOURCE_DIR "/models/imu_module.xml", nullptr, error, sizeof error));
    ASSERT_TRUE(model_) << error;
    m_ = model_.get();
    data_.reset(mj_makeData(m_));
    d_ = data_.get();
    body_ = mj_name2id(m_, mjOBJ_BODY, "module");
    site_ = mj_name2id(m_, mjOBJ_SITE, "imu");
    ASSERT_GE(body_, 0);
    ASSERT_GE(site_, 0);
    qpos_ = m_->jnt_qposadr[m_->body_jntadr[body_]];
    qvel_ = m_->jnt_dofadr[m_->body_jntadr[body_]];
  }

  /// sensordata of the named sensor
  Eigen::Map<const Eigen::VectorXd> sensor(const char* name) const {
    const int id = mj_name2id(m_, mjOBJ_SENSOR, name);
    EXPECT_GE(id, 0) << name;
    return {d_->sensordata + m_->sensor_adr[id], m_->sensor_dim[id]};
  }
  void setAttitude(const Eigen::Quaterniond& q) {
    d_->qpos[qpos_ + 3] = q.w();
    d_->qpos[qpos_ + 4] = q.x();
    d_->qpos[qpos_ + 5] = q.y();
    d_->qpos[qpos_ + 6] = q.z();
  }
  /// row-major 3x3 of MuJoCo
  static Eigen::Matrix3d matrix(const mjtNum* rowmajor) {
    return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(rowmajor);
  }

  struct ModelDeleter {
    void operator()(mjModel* m) const { mj_deleteModel(m); }
  };
  struct DataDeleter {
    void operator()(mjData* d) const { mj_deleteData(d); }
  };
  std::unique_ptr<mjModel, ModelDeleter> model_;
  std::unique_ptr<mjData, DataDeleter> data_;
  mjModel* m_ = nullptr;
  mjData* d_ = nullptr;
  int body_ = -1, site_ = -1, qpos_ = -1, qvel_ = -1;
};

TEST_F(MujocoConventions, XquatIsScalarFirstBodyToWorld) {
  // 90 deg about world z, written (w, x, y, z)
  const double c = std::sqrt(0.5);
  setAttitude(Eigen::Quaterniond(c, 0.0, 0.0, c));
  mj_forward(m_, d_);
  const Eigen::Vector4d xquat(d_->xquat + 4 * body_);
  EXPECT_NEAR((xquat - Eigen::Vector4d(c, 0.0, 0.0, c)).norm(), 0.0, 1e-12);
  // body -> world: the body's x axis points along world y
  const Eigen::Matrix3d R = matrix(d_->xmat + 9 * body_);
  EXPECT_NEAR((R * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 0.0, 1e-12);
  // framequat on the site reports the same (w, x, y, z)
  EXPECT_NEAR((sensor("imu_quat") - Eigen::Vector4d(c, 0.0, 0.0, c)).norm(), 0.0, 1e-12);
}

TEST_F(MujocoConventions, SiteXmatMapsSiteToWorldAndMagnetometerIsItsTransposeTimesField) {
  const Eigen::Quaterniond q = Eigen::Quaterniond(0.8, 0.3, -0.4, 0.2).normalized();
  setAttitude(q);
  const Eigen::Vector3d field_W(1.5, 20.0, -45.0);
  Eigen::Map<Eigen::Vector3d>(m_->opt.magnetic) = field_W;
  mj_forward(m_, d_);
  const Eigen::Matrix3d R_site = matrix(d_->site_xmat + 9 * site_);
  EXPECT_NEAR((R_site - q.toRotationMatrix()).norm(), 0.0, 1e-12);  // Eigen's q matrix is body->world
  EXPECT_NEAR((sensor("imu_mag") - R_site.transpose() * field_W).norm(), 0.0, 1e-12);
}

TEST_F(MujocoConventions, AccelerometerReadsPlusGUpAtRestAndZeroInFreeFall) {
  const double G = 9.81;
  Eigen::Map<Eigen::Vector3d>(m_->opt.gravity) = Eigen::Vector3d(0.0, 0.0, -G);
  const double mass = m_->body_mass[body_];
  // held still (the table's role), flat
  d_->xfrc_applied[6 * body_ + 2] = mass * G;
  mj_forward(m_, d_);
  EXPECT_NEAR(Eigen::Vector3d(d_->qacc + qvel_).norm(), 0.0, 1e-9);
  EXPECT_NEAR((sensor("imu_acc") - Eigen::Vector3d(0.0, 0.0, G)).norm(), 0.0, 1e-9);
  // held still on its side (90 deg about x): up is the body's +y axis
  setAttitude(Eigen::Quaterniond(Eigen::AngleAxisd(0.5 * M_PI, Eigen::Vector3d::UnitX())));
  mj_forward(m_, d_);
  EXPECT_NEAR((sensor("imu_acc") - Eigen::Vector3d(0.0, G, 0.0)).norm(), 0.0, 1e-9);
  // free fall: no specific force
  d_->xfrc_applied[6 * body_ + 2] = 0.0;
  mj_forward(m_, d_);
  EXPECT_NEAR(sensor("imu_acc").norm(), 0.0, 1e-9);
}

TEST_F(MujocoConventions, FreeJointAngularVelocityAndGyroAreInTheBodyFrame) {
  Eigen::Map<Eigen::Vector3d>(m_->opt.gravity).setZero();
  m_->opt.timestep = 1e-4;
  // tilted: 90 deg about world x, so body z points along world -y
  const Eigen::Quaterniond q0(Eigen::AngleAxisd(0.5 * M_PI, Eigen::Vector3d::UnitX()));
  setAttitude(q0);
  // 1 rad/s about the body z axis (a principal axis of the box: the rate stays constant)
  d_->qvel[qvel_ + 5] = 1.0;
  mj_forward(m_, d_);
  EXPECT_NEAR((sensor("imu_gyro") - Eigen::Vector3d(0.0, 0.0, 1.0)).norm(), 0.0, 1e-12);
  for (int k = 0; k < 1000; ++k) mj_step(m_, d_);  // 0.1 s
  const Eigen::Quaterniond q(d_->qpos[qpos_ + 3], d_->qpos[qpos_ + 4], d_->qpos[qpos_ + 5], d_->qpos[qpos_ + 6]);
  const Eigen::Quaterniond body_rotation = q0 * Eigen::Quaterniond(Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitZ()));
  const Eigen::Quaterniond world_rotation = Eigen::Quaterniond(Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitZ())) * q0;
  EXPECT_LT(q.angularDistance(body_rotation), 1e-9);
  EXPECT_GT(q.angularDistance(world_rotation), 0.1);  // the world-frame reading is clearly wrong
  EXPECT_NEAR((sensor("imu_gyro") - Eigen::Vector3d(0.0, 0.0, 1.0)).norm(), 0.0, 1e-9);
}

TEST_F(MujocoConventions, FreeJointGeneralizedForceIsForceInTheWorldThenTorqueInTheBody) {
  // the truth simulation drives the module through qfrc_applied (sim/simulate.hpp)
  Eigen::Map<Eigen::Vector3d>(m_->opt.gravity).setZero();
  // tilted: 90 deg about world x, so body z points along world -y
  setAttitude(Eigen::Quaterniond(Eigen::AngleAxisd(0.5 * M_PI, Eigen::Vector3d::UnitX())));
  const double mass = m_->body_mass[body_];
  const Eigen::Vector3d inertia_B(m_->body_inertia + 3 * body_);  // principal axes = body axes (a box)
  // 2 N along world x, 1 N m about body z
  d_->qfrc_applied[qvel_] = 2.0;
  d_->qfrc_applied[qvel_ + 5] = 1.0;
  mj_forward(m_, d_);
  const Eigen::Vector3d a_W(d_->qacc + qvel_), alpha_B(d_->qacc + qvel_ + 3);
  EXPECT_NEAR((a_W - Eigen::Vector3d(2.0 / mass, 0.0, 0.0)).norm(), 0.0, 1e-9 / mass);
  EXPECT_NEAR((alpha_B - Eigen::Vector3d(0.0, 0.0, 1.0 / inertia_B.z())).norm(), 0.0, 1e-9 / inertia_B.z());
  // the same wrench as xfrc_applied at the centre of mass: torque in W, about world -y
  d_->qfrc_applied[qvel_] = 0.0;
  d_->qfrc_applied[qvel_ + 5] = 0.0;
  d_->xfrc_applied[6 * body_] = 2.0;
  d_->xfrc_applied[6 * body_ + 4] = -1.0;
  mj_forward(m_, d_);
  EXPECT_NEAR((Eigen::Vector3d(d_->qacc + qvel_) - a_W).norm(), 0.0, 1e-9 / mass);
  EXPECT_NEAR((Eigen::Vector3d(d_->qacc + qvel_ + 3) - alpha_B).norm(), 0.0, 1e-9 / inertia_B.z());
}

TEST(EigenConventions, QuaternionCoeffsAreXyzwWhileTheConstructorIsWxyz) {
  const Eigen::Quaterniond q(1.0, 2.0, 3.0, 4.0);  // (w, x, y, z)
  EXPECT_EQ(q.w(), 1.0);
  EXPECT_EQ(q.coeffs(), Eigen::Vector4d(2.0, 3.0, 4.0, 1.0));
}

}  // namespace

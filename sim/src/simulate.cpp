#include "imubench/sim/simulate.hpp"
#include "imubench/sim/simulation.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <utility>

#ifndef IMUBENCH_MODELS_DIR
#error "IMUBENCH_MODELS_DIR must name the models/ folder (set by sim/truth.cmake)"
#endif

namespace imubench::sim {
namespace {

// Warnings are read from mjData's counters after every step, so the handler only keeps MuJoCo
// from writing MUJOCO_LOG.TXT. Errors become exceptions; the model and data are freed by RAII.
void ignoreWarning(const char*) {}
[[noreturn]] void throwError(const char* message) {
  throw std::runtime_error(std::string("MuJoCo error: ") + message);
}
void installHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_warning = ignoreWarning;
    mju_user_error = throwError;
  });
}

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};

const char* warningName(int i) {
  switch (i) {
    case mjWARN_INERTIA: return "singular inertia";
    case mjWARN_CONTACTFULL: return "contact list full";
    case mjWARN_CNSTRFULL: return "constraint list full";
    case mjWARN_VGEOMFULL: return "visual geom list full";
    case mjWARN_BADQPOS: return "bad number in qpos";
    case mjWARN_BADQVEL: return "bad number in qvel";
    case mjWARN_BADQACC: return "bad number in qacc";
    case mjWARN_BADCTRL: return "bad number in ctrl";
    default: return "unknown warning";
  }
}

/// Where the module's state and sensors live in mjModel/mjData.
struct ModuleLayout {
  int body = -1;
  int qpos = -1;  ///< free joint: position (3) then quaternion w, x, y, z (4)
  int qvel = -1;  ///< free joint: linear velocity in W (3) then angular velocity in B (3)
  int quat = -1, gyro = -1, acc = -1, mag = -1, pos = -1;  ///< sensordata addresses
};

ModuleLayout findModule(const mjModel* m, const std::string& file) {
  auto fail = [&file](const std::string& what) {
    throw std::runtime_error("model " + file + ": " + what);
  };
  ModuleLayout layout;
  const int site = mj_name2id(m, mjOBJ_SITE, "imu");
  if (site < 0) fail("no site named \"imu\"");
  layout.body = m->site_bodyid[site];
  const int joint = m->body_jntadr[layout.body];
  if (joint < 0 || m->body_jntnum[layout.body] != 1 || m->jnt_type[joint] != mjJNT_FREE) {
    fail("the body of site \"imu\" must have exactly one free joint");
  }
  layout.qpos = m->jnt_qposadr[joint];
  layout.qvel = m->jnt_dofadr[joint];
  // the controller tracks the body origin and pushes at the centre of mass: both must be the site
  const Eigen::Map<const Eigen::Vector3d> site_pos(m->site_pos + 3 * site);
  const Eigen::Map<const Eigen::Vector3d> com_pos(m->body_ipos + 3 * layout.body);
  const Eigen::Map<const Eigen::Vector4d> site_quat(m->site_quat + 4 * site);
  if (site_pos.norm() > 1e-9 || com_pos.norm() > 1e-9 ||
      (site_quat - Eigen::Vector4d(1.0, 0.0, 0.0, 0.0)).norm() > 1e-9) {
    fail("site \"imu\" must sit at its body's origin and centre of mass, axes aligned");
  }
  auto sensor = [&](int type, const char* name) {
    for (int i = 0; i < m->nsensor; ++i) {
      if (m->sensor_type[i] == type && m->sensor_objtype[i] == mjOBJ_SITE && m->sensor_objid[i] == site) {
        return m->sensor_adr[i];
      }
    }
    fail(std::string("no ") + name + " sensor on site \"imu\"");
    return -1;
  };
  layout.quat = sensor(mjSENS_FRAMEQUAT, "framequat");
  layout.gyro = sensor(mjSENS_GYRO, "gyro");
  layout.acc = sensor(mjSENS_ACCELEROMETER, "accelerometer");
  layout.mag = sensor(mjSENS_MAGNETOMETER, "magnetometer");
  layout.pos = sensor(mjSENS_FRAMEPOS, "framepos");
  return layout;
}

/// MuJoCo stages that can only compute zeros for this model, as mjDSBL_ flags: skipping them
/// changes no bit of the state, and they were a third of a physics step. Contacts: no explicit
/// pair, and every geom off the world body has contype = conaffinity = 0 (world geoms never collide
/// with each other). The constraint solver: no contact, equality, limit or friction loss. Passive
/// forces: no joint stiffness or damping, no tendon, no fluid.
int stagesThatComputeNothing(const mjModel* m) {
  bool can_touch = m->npair > 0;
  for (int g = 0; g < m->ngeom; ++g) {
    can_touch = can_touch || (m->geom_bodyid[g] != 0 && (m->geom_contype[g] != 0 || m->geom_conaffinity[g] != 0));
  }
  bool constrained = can_touch || m->neq > 0 || m->ntendon > 0;
  bool passive = m->ntendon > 0 || m->opt.density != 0.0 || m->opt.viscosity != 0.0;
  for (int j = 0; j < m->njnt; ++j) {
    constrained = constrained || m->jnt_limited[j] != 0;
    passive = passive || m->jnt_stiffness[j] != 0.0;
  }
  for (int v = 0; v < m->nv; ++v) {
    constrained = constrained || m->dof_frictionloss[v] != 0.0;
    passive = passive || m->dof_damping[v] != 0.0;
  }
  return (can_touch ? 0 : mjDSBL_CONTACT) | (constrained ? 0 : mjDSBL_CONSTRAINT) | (passive ? 0 : mjDSBL_PASSIVE);
}

/// Shortest rotation vector of q (rad).
Eigen::Vector3d rotationVector(const Eigen::Quaterniond& q) {
  const Eigen::AngleAxisd aa(q);
  return aa.angle() * aa.axis();
}

}  // namespace

void SimParams::validate(const std::string& path, std::vector<std::string>& errors) const {
  if (!(physics_dt_s > 0.0) || !(sample_rate_hz > 0.0)) return;  // the ranges report these
  const double ratio = 1.0 / (physics_dt_s * sample_rate_hz);
  const double steps = std::round(ratio);
  if (!(ratio <= kMaxPhysicsSteps)) {  // also catches an infinite ratio, which the test below passes
    errors.push_back(path + ".sample_rate_hz = " + formatExact(sample_rate_hz) + ": " +
                     formatNumber("%.6g", ratio) + " physics steps per sample at physics_dt_s = " +
                     formatExact(physics_dt_s) + " s; raise the sample rate");
  } else if (steps < 1.0 || std::abs(ratio - steps) > 1e-9 * ratio) {
    errors.push_back(path + ".sample_rate_hz = " + formatExact(sample_rate_hz) +
                     ": must divide the physics rate 1/physics_dt_s = " + formatNumber("%.6g", 1.0 / physics_dt_s) +
                     " Hz evenly");
  }
  // explicit PD on a semi-implicit Euler step: keep omega_n dt small for stability and accuracy
  const double omega_dt = 2.0 * kPi * tracking_bandwidth_hz * physics_dt_s;
  if (omega_dt > 0.2) {
    errors.push_back(path + ".tracking_bandwidth_hz = " + formatExact(tracking_bandwidth_hz) +
                     ": must be <= " + formatNumber("%.6g", 0.2 / (2.0 * kPi * physics_dt_s)) +
                     " Hz at physics_dt_s = " + formatExact(physics_dt_s));
  }
}

std::int64_t SimParams::stepsPerSample() const {
  return std::llround(1.0 / (physics_dt_s * sample_rate_hz));
}

double SimParams::sampleCount(double duration_s) const {
  return std::floor(duration_s * sample_rate_hz + 1e-9) + 1.0;
}

double SimParams::physicsStepCount(double duration_s) const {
  return (sampleCount(duration_s) - 1.0) * static_cast<double>(stepsPerSample()) + 1.0;
}

std::string defaultModelFile() { return std::string(IMUBENCH_MODELS_DIR) + "/imu_module.xml"; }

namespace {

std::unique_ptr<mjModel, ModelDeleter> loadModel(const std::string& file) {
  installHandlers();
  char load_error[1000] = "";
  std::unique_ptr<mjModel, ModelDeleter> model(mj_loadXML(file.c_str(), nullptr, load_error, sizeof load_error));
  if (!model) throw std::runtime_error("cannot load MuJoCo model " + file + ": " + load_error);
  return model;
}

}  // namespace

std::string modelProblem(const SimParams& params) {
  const std::string file = params.model_file.empty() ? defaultModelFile() : params.model_file;
  try {
    findModule(loadModel(file).get(), file);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

/// The state of a run between chunks: MuJoCo's model and data, the reference and the controller.
struct Simulation::Impl {
  Impl(const MotionScript& script, const Environment& env, const SimParams& params, std::uint64_t seed,
       SampleProgress sample_progress);

  /// Time (s) of truth sample j: one at t = 0, then one every 1 / sample_rate_hz.
  double sampleTime(std::int64_t j) const { return static_cast<double>(j) / sample_rate_hz; }
  /// Runs physics step k; fills sample if k is a sampling step and returns true then.
  bool step(std::int64_t k, TruthSample& sample);

  std::unique_ptr<mjModel, ModelDeleter> model;
  std::unique_ptr<mjData, DataDeleter> data;
  ModuleLayout layout;
  std::optional<Trajectory> trajectory;  ///< set once the model gives the desk position
  // controller constants: mass, inertia in B, PD gains as a second-order system per axis
  double mass = 0.0;
  Eigen::Matrix3d inertia_B;
  double kp = 0.0, kd = 0.0;
  Eigen::Vector3d g_W;
  double dt = 0.0, sample_rate_hz = 0.0;
  std::int64_t steps_per_sample = 0, n_samples = 0, n_steps = 0;
  std::int64_t next_step = 0;
  std::size_t samples_done = 0;
  SampleProgress progress;
  SimStats stats;
};

Simulation::Impl::Impl(const MotionScript& script, const Environment& env, const SimParams& params,
                       std::uint64_t seed, SampleProgress sample_progress)
    : progress(std::move(sample_progress)) {
  std::vector<std::string> errors;
  params.validate("sim", errors);
  if (!errors.empty()) throw std::invalid_argument(errors.front());
  // load the model and override the environment and time step
  const std::string file = params.model_file.empty() ? defaultModelFile() : params.model_file;
  model = loadModel(file);
  mjModel* m = model.get();
  layout = findModule(m, file);
  m->opt.timestep = params.physics_dt_s;
  Eigen::Map<Eigen::Vector3d>(m->opt.gravity) = env.g_W();
  Eigen::Map<Eigen::Vector3d>(m->opt.magnetic) = env.m_W();
  m->opt.disableflags |= stagesThatComputeNothing(m);
  data.reset(mj_makeData(m));
  mjData* d = data.get();

  const Eigen::Vector3d p_desk_W(m->qpos0[layout.qpos], m->qpos0[layout.qpos + 1], m->qpos0[layout.qpos + 2]);
  trajectory.emplace(script, seed, p_desk_W);

  // start exactly on the reference, with its velocity (the scripted phases start at rest; a
  // recorded motion's smoothed start is at rest only nearly)
  const ReferenceState start = trajectory->at(0.0);
  Eigen::Map<Eigen::Vector3d>(d->qpos + layout.qpos) = start.p_W;
  Eigen::Map<Eigen::Vector4d>(d->qpos + layout.qpos + 3) =
      Eigen::Vector4d(start.q_WB.w(), start.q_WB.x(), start.q_WB.y(), start.q_WB.z());
  Eigen::Map<Eigen::Vector3d>(d->qvel + layout.qvel) = start.v_W;
  Eigen::Map<Eigen::Vector3d>(d->qvel + layout.qvel + 3) = start.omega_B;

  mass = m->body_mass[layout.body];
  const Eigen::Quaterniond q_BI(m->body_iquat[4 * layout.body], m->body_iquat[4 * layout.body + 1],
                                m->body_iquat[4 * layout.body + 2], m->body_iquat[4 * layout.body + 3]);
  const Eigen::Matrix3d R_BI = q_BI.toRotationMatrix();
  inertia_B =
      R_BI * Eigen::Map<const Eigen::Vector3d>(m->body_inertia + 3 * layout.body).asDiagonal() * R_BI.transpose();
  const double omega_n = 2.0 * kPi * params.tracking_bandwidth_hz;
  kp = omega_n * omega_n;
  kd = 2.0 * params.tracking_damping_ratio * omega_n;
  g_W = env.g_W();

  dt = params.physics_dt_s;
  sample_rate_hz = params.sample_rate_hz;
  steps_per_sample = params.stepsPerSample();
  // counted in doubles and bounded before the integer casts (a duration of 1e16 s overflowed)
  const double steps_needed = params.physicsStepCount(trajectory->duration());
  if (!(steps_needed <= kMaxPhysicsSteps)) {
    throw std::invalid_argument("sim: " + formatExact(trajectory->duration()) + " s of motion needs " +
                                formatNumber("%.6g", steps_needed) + " physics steps, more than can be counted");
  }
  n_samples = static_cast<std::int64_t>(params.sampleCount(trajectory->duration()));
  n_steps = static_cast<std::int64_t>(steps_needed);
}

bool Simulation::Impl::step(std::int64_t k, TruthSample& sample) {
  mjModel* m = model.get();
  mjData* d = data.get();
  const double t = static_cast<double>(k) * dt;  // not d->time, which a reset would rewind
  const ReferenceState ref = trajectory->at(t);
  // sensors are read only at sampling steps, and nothing in the dynamics reads them: the other
  // steps skip them (the accelerometer's post-constraint pass was 20 % of a step)
  const bool sampling = k % steps_per_sample == 0;
  if (sampling) {
    m->opt.disableflags &= ~mjDSBL_SENSOR;
  } else {
    m->opt.disableflags |= mjDSBL_SENSOR;
  }
  mj_step1(m, d);

  // state at t (mj_step1 leaves qpos/qvel untouched)
  const Eigen::Vector3d p_W(d->qpos + layout.qpos);
  const Eigen::Quaterniond q_WB(d->qpos[layout.qpos + 3], d->qpos[layout.qpos + 4], d->qpos[layout.qpos + 5],
                                d->qpos[layout.qpos + 6]);
  const Eigen::Vector3d v_W(d->qvel + layout.qvel);
  const Eigen::Vector3d omega_B(d->qvel + layout.qvel + 3);

  // translation: feedforward m (a_ref - g) plus PD
  const Eigen::Vector3d force_W = mass * (ref.a_W + kp * (ref.p_W - p_W) + kd * (ref.v_W - v_W) - g_W);
  // rotation: reference rates carried into the current body frame, PD on the attitude error
  const Eigen::Quaterniond q_err = q_WB.conjugate() * ref.q_WB;  // reference B in current B
  const Eigen::Matrix3d R_err = q_err.toRotationMatrix();
  const Eigen::Vector3d alpha_cmd_B =
      R_err * ref.alpha_B + kp * rotationVector(q_err) + kd * (R_err * ref.omega_B - omega_B);
  const Eigen::Vector3d torque_B = inertia_B * alpha_cmd_B + omega_B.cross(inertia_B * omega_B);
  // the wrench goes straight into the free joint's generalized forces: its translational dofs
  // take the force in W, its rotational dofs (omega_B) the torque in B, as the centre of mass is the
  // joint's origin; xfrc_applied would map the same wrench through a point Jacobian every step (5 %
  // of a step)
  Eigen::Map<Eigen::Vector3d>(d->qfrc_applied + layout.qvel) = force_W;
  Eigen::Map<Eigen::Vector3d>(d->qfrc_applied + layout.qvel + 3) = torque_B;

  stats.max_tracking_error_m = std::max(stats.max_tracking_error_m, (ref.p_W - p_W).norm());
  stats.max_tracking_error_rad = std::max(stats.max_tracking_error_rad, q_WB.angularDistance(ref.q_WB));

  mj_step2(m, d);
  for (int w = 0; w < mjNWARNING; ++w) {
    if (d->warning[w].number > 0) {
      throw std::runtime_error("MuJoCo became unstable at t = " + std::to_string(t) + " s (" + warningName(w) +
                               "); try a smaller physics_dt_s or tracking_bandwidth_hz");
    }
  }
  if (!sampling) return false;
  // all sensors now hold the state at t (see simulate.hpp)
  const mjtNum* s = d->sensordata;
  sample.t_s = sampleTime(k / steps_per_sample);
  sample.q_WB = Eigen::Quaterniond(s[layout.quat], s[layout.quat + 1], s[layout.quat + 2], s[layout.quat + 3]);
  sample.omega_B = Eigen::Vector3d(s + layout.gyro);
  sample.f_B = Eigen::Vector3d(s + layout.acc);
  sample.h_B = Eigen::Vector3d(s + layout.mag);
  sample.p_W = Eigen::Vector3d(s + layout.pos);
  sample.phase = trajectory->phaseAt(sample.t_s);
  return true;
}

Simulation::Simulation(const MotionScript& script, const Environment& env, const SimParams& params,
                       std::uint64_t seed, SampleProgress progress)
    : impl_(std::make_unique<Impl>(script, env, params, seed, std::move(progress))) {}

Simulation::~Simulation() = default;
Simulation::Simulation(Simulation&&) noexcept = default;
Simulation& Simulation::operator=(Simulation&&) noexcept = default;

StreamShape Simulation::shape() const {
  // the times the stepping loop gives its samples, without stepping (a pass over them)
  StreamShape shape{static_cast<std::size_t>(impl_->n_samples), impl_->sampleTime(0),
                    impl_->sampleTime(impl_->n_samples - 1), std::numeric_limits<double>::infinity()};
  for (std::int64_t j = 1; j < impl_->n_samples; ++j) {
    shape.min_spacing_s = std::min(shape.min_spacing_s, impl_->sampleTime(j) - impl_->sampleTime(j - 1));
  }
  return shape;
}

std::size_t Simulation::next(std::size_t max_samples, TruthStream& out) {
  Impl& s = *impl_;
  out.clear();
  out.reserve(std::min(max_samples, static_cast<std::size_t>(s.n_samples) - s.samples_done));
  const auto wall_start = std::chrono::steady_clock::now();
  TruthSample sample;
  while (out.size() < max_samples && s.next_step < s.n_steps) {
    const bool sampled = s.step(s.next_step++, sample);
    if (!sampled) continue;
    out.push_back(sample);
    ++s.samples_done;
    if (s.progress) s.progress(s.samples_done, static_cast<std::size_t>(s.n_samples));
  }
  s.stats.physics_steps = s.next_step;
  s.stats.wall_time_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return out.size();
}

bool Simulation::done() const { return impl_->next_step == impl_->n_steps; }

const SimStats& Simulation::stats() const { return impl_->stats; }

TruthStream simulate(const MotionScript& script, const Environment& env, const SimParams& params,
                     std::uint64_t seed, SimStats* stats, const SampleProgress& progress) {
  Simulation simulation(script, env, params, seed, progress);
  TruthStream truth;
  simulation.next(std::numeric_limits<std::size_t>::max(), truth);
  if (stats != nullptr) *stats = simulation.stats();
  return truth;
}

}  // namespace imubench::sim

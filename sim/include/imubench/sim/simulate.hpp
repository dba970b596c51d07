#pragma once
// MuJoCo simulation of a motion script: the truth stream.
//
// Model. An MJCF (default models/imu_module.xml) with one free-jointed rigid body carrying a
// site "imu" at its origin and centre of mass, and MuJoCo sensors on that site: framequat,
// gyro, accelerometer, magnetometer, framepos. opt.gravity = env.g_W(), opt.magnetic = env.m_W()
// and opt.timestep = physics_dt_s are set here, whatever the file says.
//
// Drive. At each physics step a wrench at the centre of mass (the free joint's qfrc_applied: force
// in W, torque in B) makes the body follow the scripted Trajectory: feedforward m (a_ref - g_W) and
// I alpha + omega x I omega plus a critically damped PD on the pose error at tracking_bandwidth_hz.
// The module's geom does not collide (contype = conaffinity = 0): on the desk the PD holds it at
// the table top, which avoids the ~60 Hz hopping of a box sliding on a table with friction.
//
// Sampling instant. Each physics step runs mj_step1 (position and velocity stages, their sensors),
// sets qfrc_applied, then mj_step2 (acceleration stage, accelerometer, then integration). Sensor
// data read after mj_step2 all belong to the state at the start of that step, time k * dt (not
// d->time, which has advanced): every field of a TruthSample is one instant. Samples are taken
// every physics_rate / sample_rate_hz steps, the first at t = 0, the last at the script's end;
// the steps in between run with MuJoCo's sensors disabled, and a model without contacts,
// constraints or passive forces runs with those stages disabled (all only skip work whose results
// nothing reads or that can only compute zeros).
//
// Truth comes from MuJoCo's sensors, not from the script:
//   framequat -> q_WB, gyro -> omega_B, accelerometer -> f_B, magnetometer -> h_B, framepos -> p_W.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "imubench/core/params.hpp"
#include "imubench/core/streams.hpp"
#include "imubench/sim/environment.hpp"
#include "imubench/sim/motion.hpp"

namespace imubench::sim {

struct SimParams {
  double physics_dt_s = 0.001;          ///< MuJoCo time step (s)
  double sample_rate_hz = 100.0;        ///< truth sample rate (Hz); must divide 1 / physics_dt_s
  std::string model_file;               ///< MJCF path; "" = the built-in models/imu_module.xml
  double tracking_bandwidth_hz = 20.0;  ///< natural frequency of the pose PD (Hz)
  double tracking_damping_ratio = 1.0;  ///< damping ratio of the pose PD (-)

  template <class V>
  void visit(V& v) {
    v.value(Field{"physics_dt_s", "s", 1.0, Range{0.0, 0.001, true, false}, "MuJoCo time step"},
            physics_dt_s);
    v.value(Field{"sample_rate_hz", "Hz", 1.0, Range::above(0.0),
                  "truth sample rate; must divide the physics rate evenly"},
            sample_rate_hz);
    v.value(Field{"model_file", "-", 1.0, Range::any(), "MJCF model; empty = built-in models/imu_module.xml"},
            model_file);
    v.value(Field{"tracking_bandwidth_hz", "Hz", 1.0, Range{0.0, 100.0, true, false},
                  "natural frequency of the pose-tracking PD"},
            tracking_bandwidth_hz);
    v.value(Field{"tracking_damping_ratio", "-", 1.0, Range{0.0, 2.0, true, false},
                  "damping ratio of the pose-tracking PD"},
            tracking_damping_ratio);
  }

  /// The sample rate divides the physics rate; the PD is stable at this time step.
  void validate(const std::string& path, std::vector<std::string>& errors) const;
  /// Physics steps per truth sample (valid after validate() found no error).
  std::int64_t stepsPerSample() const;
  /// Truth samples of a motion of duration_s: one at t = 0, then one every 1 / sample_rate_hz.
  /// A double, so that an absurd duration gives a huge count instead of an overflow.
  double sampleCount(double duration_s) const;
  /// Physics steps that simulate() runs for those samples (a double, as sampleCount()).
  double physicsStepCount(double duration_s) const;
};

/// The most physics steps simulate() accepts: every count below it is exact in a double and an
/// int64 (the cost check of a run refuses far fewer, see app/run_cost.hpp).
inline constexpr double kMaxPhysicsSteps = 9007199254740992.0;  // 2^53

struct SimStats {
  std::int64_t physics_steps = 0;       ///< mj_step1/mj_step2 pairs run
  double wall_time_s = 0.0;             ///< wall time of the stepping loop (s)
  double max_tracking_error_m = 0.0;    ///< max |p - p_ref| over all steps (m)
  double max_tracking_error_rad = 0.0;  ///< max angle of q_ref^-1 q over all steps (rad)
};

/// Path of the built-in model (models/imu_module.xml in the source tree).
std::string defaultModelFile();

/// Why simulate() could not use params' model (it does not load, or lacks the body, site or
/// sensors it needs), or "" if it can. Loads the file.
std::string modelProblem(const SimParams& params);

/// Told after each truth sample how many are done of how many (a progress display).
using SampleProgress = std::function<void(std::size_t done, std::size_t total)>;

/// Simulate the script; the seed drives the random shake. Throws std::runtime_error on a model
/// that fails to load or lacks the expected body/site/sensors, and on MuJoCo instability;
/// std::invalid_argument on invalid params or more than kMaxPhysicsSteps steps. Drains a Simulation
/// (simulation.hpp), which gives the same stream chunk by chunk.
TruthStream simulate(const MotionScript& script, const Environment& env, const SimParams& params,
                     std::uint64_t seed, SimStats* stats = nullptr, const SampleProgress& progress = {});

}  // namespace imubench::sim

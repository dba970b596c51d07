#pragma once
// The motion script: what the hand does with the module, as a list of phases composable in YAML,
// and the smooth reference trajectory the simulation tracks.
//
// Script. A MotionScript is a list of steps; a step is a basic phase or a RepeatBlock of basic
// phases. expandTimeline() unrolls it into TimedSegments (absolute start/end times, Phase label).
// Each phase struct names its YAML `type:` in kType and lists its fields in visit().
//
// Trajectory. Every phase starts where the previous one ended and starts and ends at rest: zero
// linear/angular velocity and acceleration. Inside a phase the pose is C2 (position, orientation,
// their rates and accelerations continuous), so the whole reference is C2 at the joins too and a
// PD plus feedforward controller can track it. The module starts flat (q_WB = identity) at the
// desk pose p_desk_W, the resting position the model gives it on the table.
//   rest, pause     hold the pose.
//   handheld_shake  lift by lift_height_m (quintic), and rotate q = q0 Rz(psi) Ry(theta) Rx(phi)
//                   with each angle a seeded drift plus sum of sinusoids of a warped time sigma(t)
//                   (sigma' and sigma'' vanish at both ends), plus a small translation wobble; it
//                   ends at rest at an arbitrary attitude in the air. The drifts carry roll and yaw
//                   through large angles, so the field is seen from many directions.
//   place           quintic s(tau): p = lerp(p0, p_desk), q = q0 exp(s log(q0^-1 q1)), q1 flat
//                   at the reference yaw.
//   desk_rotation   about the world vertical, rate psi' = 2 pi N (1 - cos(2 pi tau)) / T
//                   (raised cosine, zero rate and acceleration at both ends); clockwise seen
//                   from above is a negative rate about world z.
//
// Randomness. Each handheld_shake segment draws from its own splitmix64 stream seeded from
// (run seed, segment index): portable bits, and phases never share a stream.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "imubench/core/params.hpp"
#include "imubench/core/streams.hpp"

namespace imubench::sim {

/// Still on the desk before the calibration shake.
struct RestPhase {
  static constexpr const char* kType = "rest";
  double duration_s = 5.0;  ///< length (s)

  template <class V>
  void visit(V& v) {
    v.value(Field{"duration_s", "s", 1.0, Range::above(0.0), "length of the phase"}, duration_s);
  }
};

/// Lift off the desk and rotate smoothly at random in the air: the paper's calibration shake.
struct HandheldShakePhase {
  static constexpr const char* kType = "handheld_shake";
  double duration_s = 5.0;                      ///< length (s)
  double lift_height_m = 0.15;                  ///< height above the desk pose (m)
  double rotation_rate_rms = 180.0 * kDegToRad; ///< approximate RMS of |omega| between the ramps (rad/s)
  double bandwidth_hz = 1.0;                    ///< highest frequency of the random rotation (Hz)
  double translation_rms_m = 0.01;              ///< RMS of the hand's wobble per axis (m)
  double ramp_s = 0.5;                          ///< time to speed up from / slow down to rest (s), at most duration/2

  template <class V>
  void visit(V& v) {
    v.value(Field{"duration_s", "s", 1.0, Range::above(0.0), "length of the phase"}, duration_s);
    v.value(Field{"lift_height_m", "m", 1.0, Range::atLeast(0.0), "height lifted above the desk"},
            lift_height_m);
    v.value(Field{"rotation_rate_rms_dps", "deg/s", kRadToDeg, Range::atLeast(0.0),
                  "approximate RMS angular rate of the shake"},
            rotation_rate_rms);
    v.value(Field{"bandwidth_hz", "Hz", 1.0, Range::above(0.0),
                  "highest frequency in the random rotation"},
            bandwidth_hz);
    v.value(Field{"translation_rms_m", "m", 1.0, Range::atLeast(0.0),
                  "RMS of the translation wobble per axis"},
            translation_rms_m);
    v.value(Field{"ramp_s", "s", 1.0, Range::above(0.0),
                  "time to speed up from and slow down to rest (clamped to duration/2)"},
            ramp_s);
  }
};

/// Put the module back down flat on the desk at a reference yaw.
struct PlacePhase {
  static constexpr const char* kType = "place";
  double duration_s = 3.0;  ///< length (s)
  double yaw = 0.0;         ///< heading of the module once placed (rad)

  template <class V>
  void visit(V& v) {
    v.value(Field{"duration_s", "s", 1.0, Range::above(0.0), "length of the phase"}, duration_s);
    v.value(Field{"yaw_deg", "deg", kRadToDeg, Range::closed(-180.0, 180.0),
                  "heading once placed on the desk"},
            yaw);
  }
};

/// Turn flat on the desk about the vertical with a raised-cosine rate profile.
struct DeskRotationPhase {
  static constexpr const char* kType = "desk_rotation";
  enum class Direction { kClockwise, kCounterclockwise };
  double turns = 3.0;                         ///< number of full turns (-)
  double duration_s = 10.0;                   ///< length (s); peak rate = 2 * 360 deg * turns / duration
  Direction direction = Direction::kClockwise;  ///< seen from above; clockwise = negative rate about z

  template <class V>
  void visit(V& v) {
    v.value(Field{"turns", "turn", 1.0, Range::above(0.0), "number of turns about the vertical"},
            turns);
    v.value(Field{"duration_s", "s", 1.0, Range::above(0.0), "length of the phase"}, duration_s);
    v.choice(Choice<Direction>{"direction",
                               {{"clockwise", Direction::kClockwise},
                                {"counterclockwise", Direction::kCounterclockwise}},
                               "sense of rotation seen from above"},
             direction);
  }
};

/// Still on the desk between rotations: a "stop" of the paper's tables.
struct PausePhase {
  static constexpr const char* kType = "pause";
  double duration_s = 6.5;  ///< length (s)

  template <class V>
  void visit(V& v) {
    v.value(Field{"duration_s", "s", 1.0, Range::above(0.0), "length of the phase"}, duration_s);
  }
};

using BasicPhase = std::variant<RestPhase, HandheldShakePhase, PlacePhase, DeskRotationPhase, PausePhase>;

/// Repeats its phases in whole cycles while the next full cycle still ends by until_s, then
/// extends the last phase of the last cycle (if it is a pause) or appends a pause, so that the
/// block ends at until_s exactly.
struct RepeatBlock {
  static constexpr const char* kType = "repeat";
  double until_s = 670.0;           ///< absolute time at which the block ends (s)
  std::vector<BasicPhase> phases;   ///< one cycle (listed in YAML under `phases:`)

  template <class V>
  void visit(V& v) {
    v.value(Field{"until_s", "s", 1.0, Range::above(0.0), "absolute time at which the repetition ends"},
            until_s);
  }
};

using MotionStep = std::variant<RestPhase, HandheldShakePhase, PlacePhase, DeskRotationPhase, PausePhase, RepeatBlock>;

struct MotionScript {
  std::vector<MotionStep> steps;

  /// Cross-step rules: at least one step, no empty repeat, until_s not before the block starts.
  void validate(const std::string& path, std::vector<std::string>& errors) const;
};

/// The paper's desk-rotation experiment: rest 5 s, shake 5 s, place 3 s, pause 10 s (the
/// reference stop), then {3 clockwise turns in 10 s, pause 6.5 s} repeated until until_s.
MotionScript paperDeskRotationScript(double until_s);

/// One phase of the expanded timeline.
struct TimedSegment {
  double t_start_s = 0.0;   ///< start time (s)
  double t_end_s = 0.0;     ///< end time (s)
  Phase phase = Phase::kRest;
  std::size_t step_index = 0;  ///< index of the MotionScript step it came from
  int cycle = -1;              ///< cycle within a RepeatBlock (a filler pause: the last cycle's), -1 outside one
  BasicPhase spec;             ///< the phase's parameters (durations as expanded)
};

/// Unroll the script into consecutive segments starting at t = 0. Pure.
std::vector<TimedSegment> expandTimeline(const MotionScript& script);
/// End time of the expanded timeline (s).
double totalDuration(const MotionScript& script);
/// Number of desk-rotation turns in the expanded timeline (rounded to whole turns).
int totalTurns(const MotionScript& script);

/// Reference pose and its derivatives at one instant.
struct ReferenceState {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();             ///< position (m)
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();             ///< velocity (m/s)
  Eigen::Vector3d a_W = Eigen::Vector3d::Zero();             ///< kinematic acceleration (m/s^2)
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();  ///< attitude, body to world
  Eigen::Vector3d omega_B = Eigen::Vector3d::Zero();         ///< angular velocity in B (rad/s)
  Eigen::Vector3d alpha_B = Eigen::Vector3d::Zero();         ///< angular acceleration in B (rad/s^2)
};

/// The scripted reference trajectory of a script for one seed.
class Trajectory {
 public:
  /// p_desk_W: where the module rests flat on the desk (its pose at t = 0).
  Trajectory(const MotionScript& script, std::uint64_t seed, const Eigen::Vector3d& p_desk_W);

  /// Reference at time t_s, clamped to [0, duration()].
  ReferenceState at(double t_s) const;
  /// Phase label at t_s (segments are half-open [start, end), the last one closed).
  Phase phaseAt(double t_s) const;
  double duration() const { return segments_.empty() ? 0.0 : segments_.back().t_end_s; }
  const std::vector<TimedSegment>& timeline() const { return segments_; }

 private:
  /// Seeded drift plus sum of sinusoids g(u) = c u + sum_k A_k (sin(w_k u + phi_k) - sin phi_k),
  /// so g(0) = 0; the drift carries the angles through large excursions.
  struct Sinusoids {
    static constexpr int kCount = 4;
    double drift = 0.0;
    double amplitude[kCount] = {};
    double omega_rad_s[kCount] = {};
    double phase_rad[kCount] = {};
  };
  struct Segment {
    ReferenceState start;           ///< pose at the segment's start (at rest)
    Sinusoids angle[3];             ///< shake: yaw, pitch, roll about body z, y, x (rad)
    Sinusoids wobble[3];            ///< shake: translation per world axis (m)
  };
  std::size_t segmentIndex(double t_s) const;
  ReferenceState evaluate(std::size_t index, double t_local_s) const;

  std::vector<TimedSegment> segments_;
  std::vector<Segment> data_;
  Eigen::Vector3d p_desk_W_;
};

}  // namespace imubench::sim

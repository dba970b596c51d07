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
//   turntable       about the world vertical, psi = rate sigma(t), sigma the shake's warped time
//                   (the rate ramps up and down with a cubic smoothstep, constant in between).
// The phases below that return to their start pose multiply their excursion by a window W(t):
// a quintic rise over the ramp, 1, a quintic fall (W, W', W'' vanish at both ends, so the
// product with any smooth g is C2 and at rest at the joins).
//   free_acceleration  p = p0 + W (h z + g(t)), g a seeded sum of sinusoids per world axis, one
//                   in each quarter of [bandwidth/2, bandwidth], scaled so that the RMS of |g''|
//                   between the ramps is accel_rms exactly; a small windowed rotation wobble about
//                   the body axes (same form, set by rotation_rms).
//   desk_translation   p = p0 + W A sin(2 pi t / T) d, d horizontal; attitude held.
//   tilt            q = q0 Ry(W c cos(2 pi t / T)) Rx(W c sin(2 pi t / T)), c = max_tilt: a lean of
//                   c whose direction sweeps around the vertical once per period; position held.
//   figure8         p = p0 + W (h z + L (sin wt) x + (L/2)(sin 2wt) z), roll W (pi/2) sin wt,
//                   pitch W (pi/3) sin 2wt and a yaw of half a turn per figure, ramped by sigma;
//                   it ends back at p0, turned about the vertical.
// A random_handling block expands into a seeded sequence of the phases above, each one a
// segment of its own (own label, own stream), all starting and ending flat on the desk.
// Any phase can carry a `vibration:` (see Vibration): a windowed sinusoidal translation added on
// top of its pose.
//
// Randomness. Each handheld_shake and free_acceleration segment draws from its own splitmix64 stream seeded from
// (run seed, segment index): portable bits, and phases never share a stream. A random_handling
// block draws its sequence from a stream of (run seed, step index, seed_offset).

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

/// A sinusoidal translational vibration along a world axis, on top of any phase (off by
/// default): x = W(t) (a / w^2) sin(w t), W the window that fades it in and out (at rest at the
/// joins), so the peak of its acceleration is a between the fades.
struct Vibration {
  enum class Axis { kX, kY, kZ };
  double accel_amplitude_mps2 = 0.0;  ///< peak acceleration a (m/s^2); 0 = no vibration
  double frequency_hz = 20.0;         ///< frequency (Hz)
  Axis axis = Axis::kZ;               ///< world axis of the displacement
  double ramp_s = 0.2;                ///< fade-in and fade-out time (s), at most half the phase

  template <class V>
  void visit(V& v) {
    v.value(Field{"accel_amplitude_mps2", "m/s^2", 1.0, Range::atLeast(0.0),
                  "peak acceleration of the vibration; 0 = none"},
            accel_amplitude_mps2);
    v.value(Field{"frequency_hz", "Hz", 1.0, Range::above(0.0), "vibration frequency"}, frequency_hz);
    v.choice(Choice<Axis>{"axis", {{"x", Axis::kX}, {"y", Axis::kY}, {"z", Axis::kZ}},
                          "world axis of the vibration"},
             axis);
    v.value(Field{"ramp_s", "s", 1.0, Range::above(0.0), "fade-in and fade-out time (clamped to duration/2)"},
            ramp_s);
  }
};

/// Still on the desk before the calibration shake.
struct RestPhase {
  static constexpr const char* kType = "rest";
  double duration_s = 5.0;  ///< length (s)
  Vibration vibration{};  ///< optional vibration on top (`vibration:`)

  template <class V>
  void visit(V& v) {
    v.value(Field{"duration_s", "s", 1.0, Range::above(0.0), "length of the phase"}, duration_s);
    v.group("vibration", vibration);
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
  Vibration vibration{};  ///< optional vibration on top (`vibration:`)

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
    v.group("vibration", vibration);
  }
};

/// Put the module back down flat on the desk at a reference yaw.
struct PlacePhase {
  static constexpr const char* kType = "place";
  double duration_s = 3.0;  ///< length (s)
  double yaw = 0.0;         ///< heading of the module once placed (rad)
  Vibration vibration{};  ///< optional vibration on top (`vibration:`)

  template <class V>
  void visit(V& v) {
    v.value(Field{"duration_s", "s", 1.0, Range::above(0.0), "length of the phase"}, duration_s);
    v.value(Field{"yaw_deg", "deg", kRadToDeg, Range::closed(-180.0, 180.0),
                  "heading once placed on the desk"},
            yaw);
    v.group("vibration", vibration);
  }
};

/// Turn flat on the desk about the vertical with a raised-cosine rate profile.
struct DeskRotationPhase {
  static constexpr const char* kType = "desk_rotation";
  enum class Direction { kClockwise, kCounterclockwise };
  double turns = 3.0;                         ///< number of full turns (-)
  double duration_s = 10.0;                   ///< length (s); peak rate = 2 * 360 deg * turns / duration
  Direction direction = Direction::kClockwise;  ///< seen from above; clockwise = negative rate about z
  Vibration vibration{};  ///< optional vibration on top (`vibration:`)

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
    v.group("vibration", vibration);
  }
};

/// Spin at a constant rate about the world vertical, as on a rate table, with smooth spin-up and
/// spin-down ramps. A long spin passes the stillness test of the paper's bias tracker (eq. 2).
struct TurntablePhase {
  static constexpr const char* kType = "turntable";
  double duration_s = 60.0;        ///< length (s), ramps included
  double rate = 30.0 * kDegToRad;  ///< rate about world up between the ramps, signed (rad/s)
  double ramp_s = 2.0;             ///< spin-up and spin-down time (s), at most duration/2
  Vibration vibration{};  ///< optional vibration on top (`vibration:`)

  template <class V>
  void visit(V& v) {
    v.value(Field{"duration_s", "s", 1.0, Range::above(0.0), "length of the phase, ramps included"},
            duration_s);
    v.value(Field{"rate_dps", "deg/s", kRadToDeg, Range::closed(-2000.0, 2000.0),
                  "constant rate about world up between the ramps (negative: clockwise from above)"},
            rate);
    v.value(Field{"ramp_s", "s", 1.0, Range::above(0.0),
                  "spin-up and spin-down time (clamped to duration/2)"},
            ramp_s);
    v.group("vibration", vibration);
  }
};

/// Shake in the hand with random translational acceleration and little rotation: lifted by
/// lift_height_m, then back to the start pose. Exercises the accelerometer trust xi_a.
struct FreeAccelerationPhase {
  static constexpr const char* kType = "free_acceleration";
  double duration_s = 10.0;                   ///< length (s), ramps included
  double accel_rms_mps2 = 3.0;                ///< RMS of |a_W| between the ramps (m/s^2)
  double bandwidth_hz = 3.0;                  ///< highest frequency of the acceleration (Hz); lowest is half
  double rotation_rms = 5.0 * kDegToRad;      ///< approximate RMS of |omega| between the ramps (rad/s)
  double lift_height_m = 0.2;                 ///< height above the start pose (m)
  double ramp_s = 1.0;                        ///< time to lift and start shaking / to stop and set down (s)
  Vibration vibration{};  ///< optional vibration on top (`vibration:`)

  template <class V>
  void visit(V& v) {
    v.value(Field{"duration_s", "s", 1.0, Range::above(0.0), "length of the phase, ramps included"},
            duration_s);
    v.value(Field{"accel_rms_mps2", "m/s^2", 1.0, Range::atLeast(0.0),
                  "RMS of the translational acceleration between the ramps"},
            accel_rms_mps2);
    v.value(Field{"bandwidth_hz", "Hz", 1.0, Range::above(0.0),
                  "highest frequency of the acceleration (the lowest is half of it)"},
            bandwidth_hz);
    v.value(Field{"rotation_rms_dps", "deg/s", kRadToDeg, Range::atLeast(0.0),
                  "approximate RMS angular rate of the hand's wobble"},
            rotation_rms);
    v.value(Field{"lift_height_m", "m", 1.0, Range::atLeast(0.0), "height lifted above the start pose"},
            lift_height_m);
    v.value(Field{"ramp_s", "s", 1.0, Range::above(0.0),
                  "time to lift and start shaking, and to stop and set down (clamped to duration/2)"},
            ramp_s);
    v.group("vibration", vibration);
  }
};

/// Slide back and forth flat on the desk, without rotation, ending where it started.
struct DeskTranslationPhase {
  static constexpr const char* kType = "desk_translation";
  double duration_s = 10.0;  ///< length (s)
  double amplitude_m = 0.1;  ///< peak displacement from the start, between the ramps (m)
  double period_s = 2.0;     ///< period of one back-and-forth slide (s)
  double direction = 0.0;    ///< direction of the slides, from world x towards world y (rad)
  Vibration vibration{};  ///< optional vibration on top (`vibration:`)

  template <class V>
  void visit(V& v) {
    v.value(Field{"duration_s", "s", 1.0, Range::above(0.0), "length of the phase"}, duration_s);
    v.value(Field{"amplitude_m", "m", 1.0, Range::atLeast(0.0), "peak displacement from the start"},
            amplitude_m);
    v.value(Field{"period_s", "s", 1.0, Range::above(0.0),
                  "period of one slide back and forth (also the ramp time, at most duration/2)"},
            period_s);
    v.value(Field{"direction_deg", "deg", kRadToDeg, Range::closed(-180.0, 180.0),
                  "direction of the slides, from world x towards world y"},
            direction);
    v.group("vibration", vibration);
  }
};

/// Slow tilts in place: the module leans by up to max_tilt (exactly max_tilt four times per
/// period, 29.6 deg at worst for 30) in a direction that sweeps once around the vertical per
/// period (coning), easing in and out of level.
struct TiltPhase {
  static constexpr const char* kType = "tilt";
  double duration_s = 20.0;          ///< length (s), ramps included
  double max_tilt = 30.0 * kDegToRad;  ///< tilt from the start attitude between the ramps (rad)
  double period_s = 10.0;            ///< time for the lean to sweep once around (s); also the ramp time
  Vibration vibration{};  ///< optional vibration on top (`vibration:`)

  template <class V>
  void visit(V& v) {
    v.value(Field{"duration_s", "s", 1.0, Range::above(0.0), "length of the phase"}, duration_s);
    v.value(Field{"max_tilt_deg", "deg", kRadToDeg, Range::closed(0.0, 80.0),
                  "tilt away from the start attitude between the ramps"},
            max_tilt);
    v.value(Field{"period_s", "s", 1.0, Range::above(0.0),
                  "time for the lean to sweep once around (also the ramp time, at most duration/2)"},
            period_s);
    v.group("vibration", vibration);
  }
};

/// The figure-8 in the air used before ellipsoid fitting: the hand traces a figure 8 while the
/// module rolls, pitches and turns, showing the magnetometer the field from many directions.
struct Figure8Phase {
  static constexpr const char* kType = "figure8";
  double duration_s = 20.0;    ///< length (s), ramps included
  double period_s = 4.0;       ///< time for one figure 8 (s)
  double size_m = 0.2;         ///< half-width of the figure 8 (m)
  double lift_height_m = 0.25; ///< height of the figure's centre above the start pose (m)
  double ramp_s = 1.0;         ///< time to lift and speed up / slow down and set down (s)
  Vibration vibration{};  ///< optional vibration on top (`vibration:`)

  template <class V>
  void visit(V& v) {
    v.value(Field{"duration_s", "s", 1.0, Range::above(0.0), "length of the phase, ramps included"},
            duration_s);
    v.value(Field{"period_s", "s", 1.0, Range::above(0.0), "time for one figure 8"}, period_s);
    v.value(Field{"size_m", "m", 1.0, Range::atLeast(0.0), "half-width of the figure 8"}, size_m);
    v.value(Field{"lift_height_m", "m", 1.0, Range::atLeast(0.0), "height of the figure's centre"},
            lift_height_m);
    v.value(Field{"ramp_s", "s", 1.0, Range::above(0.0),
                  "time to lift and speed up, and to slow down and set down (clamped to duration/2)"},
            ramp_s);
    v.group("vibration", vibration);
  }
};

/// Still on the desk between rotations: a "stop" of the paper's tables.
struct PausePhase {
  static constexpr const char* kType = "pause";
  double duration_s = 6.5;  ///< length (s)
  Vibration vibration{};  ///< optional vibration on top (`vibration:`)

  template <class V>
  void visit(V& v) {
    v.value(Field{"duration_s", "s", 1.0, Range::above(0.0), "length of the phase"}, duration_s);
    v.group("vibration", vibration);
  }
};

using BasicPhase = std::variant<RestPhase, HandheldShakePhase, PlacePhase, DeskRotationPhase, PausePhase,
                                TurntablePhase, FreeAccelerationPhase, DeskTranslationPhase, TiltPhase,
                                Figure8Phase>;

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

/// Relative weights of the motions a random_handling block draws (0 = never drawn).
struct HandlingMix {
  double pause = 1.0;              ///< still on the desk (-)
  double handheld_shake = 1.0;     ///< shake in the air, then put back down (place) (-)
  double desk_rotation = 1.0;      ///< turns on the desk (-)
  double desk_translation = 1.0;   ///< slides on the desk (-)
  double tilt = 1.0;               ///< slow tilts in place (-)
  double free_acceleration = 1.0;  ///< translational shaking in the hand (-)
  double figure8 = 1.0;            ///< figure 8 in the air (-)
  double turntable = 1.0;          ///< constant-rate spin about the vertical (-)

  template <class V>
  void visit(V& v) {
    const auto weight = [&v](const char* key, const char* doc, double& member) {
      v.value(Field{key, "-", 1.0, Range::atLeast(0.0), doc}, member);
    };
    weight("pause", "relative weight of pauses on the desk", pause);
    weight("handheld_shake", "relative weight of shakes in the air (each followed by a place)", handheld_shake);
    weight("desk_rotation", "relative weight of turns on the desk", desk_rotation);
    weight("desk_translation", "relative weight of slides on the desk", desk_translation);
    weight("tilt", "relative weight of slow tilts", tilt);
    weight("free_acceleration", "relative weight of translational shaking in the hand", free_acceleration);
    weight("figure8", "relative weight of figures 8 in the air", figure8);
    weight("turntable", "relative weight of constant-rate spins", turntable);
  }
};

/// Seeded random handling for Monte Carlo: for duration_s, a sequence of the basic motions drawn
/// with the given weights, each of a duration uniform in [min_segment_s, max_segment_s] and
/// randomised parameters (turns and sense, slide direction, tilt, spin rate, place yaw). Every
/// segment starts and ends flat on the desk at the desk height (a shake is followed by a 3 s
/// place), so any order is reachable and the joins are C2 like every other phase. The last
/// segment absorbs the remainder, so the block lasts duration_s exactly (a remainder too short
/// for the drawn motion becomes a pause). Drawn from (run seed, step index, seed_offset).
struct RandomHandlingBlock {
  static constexpr const char* kType = "random_handling";
  /// Shortest segment every motion of the mix fits in (slide period 2 s <= half of it) (s).
  static constexpr double kMinSegment_s = 4.0;
  double duration_s = 600.0;      ///< length of the whole block (s)
  double min_segment_s = 5.0;     ///< shortest drawn segment (s), the place after a shake not counted
  double max_segment_s = 15.0;    ///< longest drawn segment (s)
  std::uint64_t seed_offset = 0;  ///< selects another mix for the same run seed (-)
  HandlingMix weights{};          ///< relative weights of the motions (`weights:`)
  double vibration_fraction = 0.0;  ///< probability that a segment carries `vibration` (-)
  Vibration vibration{};          ///< the vibration those segments carry (`vibration:`)

  template <class V>
  void visit(V& v) {
    v.value(Field{"duration_s", "s", 1.0, Range::above(0.0), "length of the whole block"}, duration_s);
    v.value(Field{"min_segment_s", "s", 1.0, Range::atLeast(kMinSegment_s),
                  "shortest drawn segment (a shake's place not counted)"},
            min_segment_s);
    v.value(Field{"max_segment_s", "s", 1.0, Range::atLeast(kMinSegment_s),
                  "longest drawn segment (>= min_segment_s)"},
            max_segment_s);
    v.value(Field{"seed_offset", "-", 1.0, Range::atLeast(0.0),
                  "another mix for the same run seed (streams differ per offset)"},
            seed_offset);
    v.group("weights", weights);
    v.value(Field{"vibration_fraction", "-", 1.0, Range::closed(0.0, 1.0),
                  "probability that a segment carries the vibration below"},
            vibration_fraction);
    v.group("vibration", vibration);
  }
};

using MotionStep = std::variant<RestPhase, HandheldShakePhase, PlacePhase, DeskRotationPhase, PausePhase,
                                TurntablePhase, FreeAccelerationPhase, DeskTranslationPhase, TiltPhase,
                                Figure8Phase, RepeatBlock, RandomHandlingBlock>;

struct MotionScript {
  std::vector<MotionStep> steps;

  /// Cross-step rules: at least one step, no empty repeat, until_s not before the block starts,
  /// a random_handling block with max_segment_s >= min_segment_s and some positive weight;
  /// per phase, combinations the ranges cannot catch (a free acceleration whose vertical
  /// excursion could exceed its lift, a tilt or slide period longer than half the phase).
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

/// Unroll the script into consecutive segments starting at t = 0. Pure. Only random_handling
/// blocks depend on the run's seed; it is required so that no caller gets another mix by default.
std::vector<TimedSegment> expandTimeline(const MotionScript& script, std::uint64_t seed);
/// End time of the expanded timeline (s); independent of the seed.
double totalDuration(const MotionScript& script);
/// Number of desk-rotation turns in the expanded timeline (rounded to whole turns).
int totalTurns(const MotionScript& script, std::uint64_t seed);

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
    Sinusoids angle[3];             ///< shake, free acceleration: yaw, pitch, roll about body z, y, x (rad)
    Sinusoids wobble[3];            ///< shake, free acceleration: translation per world axis (m)
  };
  /// Scales a free acceleration's translation so that its RMS between the ramps is accel_rms.
  static void normalizeFreeAcceleration(Segment& data, const FreeAccelerationPhase& accel, double duration_s);
  std::size_t segmentIndex(double t_s) const;
  ReferenceState evaluate(std::size_t index, double t_local_s) const;

  std::vector<TimedSegment> segments_;
  std::vector<Segment> data_;
  Eigen::Vector3d p_desk_W_;
};

}  // namespace imubench::sim

#include "imubench/sim/motion.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <sstream>

#include "imubench/sim/splitmix64.hpp"

namespace imubench::sim {
namespace {

constexpr double kTimeTolerance_s = 1e-9;  // absorbs rounding in sums of phase durations

template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};
template <class... F>
Overloaded(F...) -> Overloaded<F...>;

Phase phaseOf(const BasicPhase& spec) {
  return std::visit(Overloaded{[](const RestPhase&) { return Phase::kRest; },
                               [](const HandheldShakePhase&) { return Phase::kHandheld; },
                               [](const PlacePhase&) { return Phase::kPlace; },
                               [](const DeskRotationPhase&) { return Phase::kDeskRotation; },
                               [](const PausePhase&) { return Phase::kPause; },
                               [](const TurntablePhase&) { return Phase::kTurntable; },
                               [](const FreeAccelerationPhase&) { return Phase::kFreeAcceleration; },
                               [](const DeskTranslationPhase&) { return Phase::kFreeAcceleration; },
                               [](const TiltPhase&) { return Phase::kTilt; },
                               [](const Figure8Phase&) { return Phase::kFigure8; }},
                    spec);
}

// the basic phase of a step, nothing for a repeat block
std::optional<BasicPhase> asBasicPhase(const MotionStep& step) {
  return std::visit(Overloaded{[](const RepeatBlock&) { return std::optional<BasicPhase>{}; },
                               [](const RandomHandlingBlock&) { return std::optional<BasicPhase>{}; },
                               [](const auto& phase) { return std::optional<BasicPhase>{phase}; }},
                    step);
}

double durationOf(const BasicPhase& spec) {
  return std::visit([](const auto& p) { return p.duration_s; }, spec);
}

// a splitmix64 stream (splitmix64.hpp), so a seed gives the same shake with every compiler
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() { return splitmix64(state_); }
  /// uniform in [0, 1) from the top 53 bits
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

 private:
  std::uint64_t state_;
};

// one stream per timeline segment, independent of the other segments
SplitMix64 segmentStream(std::uint64_t seed, std::size_t segment_index) {
  SplitMix64 mix(seed ^ (0xD1B54A32D192ED03ULL * (static_cast<std::uint64_t>(segment_index) + 1)));
  return SplitMix64(mix.next());
}

// the stream of a random_handling block: each mixing step is a bijection of the state for a
// fixed input, so (seed, step, offset) triples that differ anywhere give unrelated streams
SplitMix64 handlingStream(std::uint64_t seed, std::size_t step_index, std::uint64_t seed_offset) {
  std::uint64_t state = SplitMix64(seed ^ (0x8CB92BA72F3D8DD7ULL * (static_cast<std::uint64_t>(step_index) + 1))).next();
  state = SplitMix64(state ^ (0xA0761D6478BD642FULL * (seed_offset + 1))).next();
  return SplitMix64(state);
}

// The motions of a random_handling block, in the order of HandlingMix's fields.
enum class HandlingKind { kPause, kShake, kDeskRotation, kDeskTranslation, kTilt, kFreeAcceleration, kFigure8, kTurntable };
constexpr int kHandlingKinds = 8;

std::array<double, kHandlingKinds> weightsOf(const HandlingMix& w) {
  return {w.pause, w.handheld_shake, w.desk_rotation, w.desk_translation, w.tilt, w.free_acceleration,
          w.figure8, w.turntable};
}

constexpr double kHandlingPlace_s = 3.0;                 // the place after a shake (s)
constexpr double kHandlingMaxTurnsPerSecond = 0.3;       // the paper's 3 turns in 10 s at most
constexpr double kHandlingMinTilt = 10.0 * kDegToRad;    // drawn tilt in [10, 30] deg
constexpr double kHandlingMaxTilt = 30.0 * kDegToRad;
constexpr double kHandlingMinSpin = 10.0 * kDegToRad;    // drawn turntable rate in [10, 60] deg/s
constexpr double kHandlingMaxSpin = 60.0 * kDegToRad;

// One drawn motion of duration d (a shake: d, then the place), its parameters from rng.
void appendHandlingMotion(HandlingKind kind, double d, SplitMix64& rng, std::vector<BasicPhase>& out) {
  const auto between = [&rng](double lo, double hi) { return lo + (hi - lo) * rng.uniform(); };
  const auto sign = [&rng] { return rng.uniform() < 0.5 ? -1.0 : 1.0; };
  switch (kind) {
    case HandlingKind::kPause: out.emplace_back(PausePhase{d}); break;
    case HandlingKind::kShake: {
      HandheldShakePhase shake;
      shake.duration_s = d;
      out.emplace_back(shake);
      PlacePhase place;
      place.duration_s = kHandlingPlace_s;
      place.yaw = between(-kPi, kPi);
      out.emplace_back(place);
      break;
    }
    case HandlingKind::kDeskRotation: {
      DeskRotationPhase turn;
      turn.duration_s = d;
      turn.turns = kHandlingMaxTurnsPerSecond * d * between(0.25, 1.0);
      turn.direction = sign() < 0.0 ? DeskRotationPhase::Direction::kClockwise
                                    : DeskRotationPhase::Direction::kCounterclockwise;
      out.emplace_back(turn);
      break;
    }
    case HandlingKind::kDeskTranslation: {
      DeskTranslationPhase slide;
      slide.duration_s = d;
      slide.direction = between(-kPi, kPi);
      out.emplace_back(slide);
      break;
    }
    case HandlingKind::kTilt: {
      TiltPhase tilt;
      tilt.duration_s = d;
      tilt.max_tilt = between(kHandlingMinTilt, kHandlingMaxTilt);
      tilt.period_s = std::min(tilt.period_s, 0.5 * d);
      out.emplace_back(tilt);
      break;
    }
    case HandlingKind::kFreeAcceleration: {
      FreeAccelerationPhase accel;
      accel.duration_s = d;
      out.emplace_back(accel);
      break;
    }
    case HandlingKind::kFigure8: {
      Figure8Phase eight;
      eight.duration_s = d;
      out.emplace_back(eight);
      break;
    }
    case HandlingKind::kTurntable: {
      TurntablePhase table;
      table.duration_s = d;
      table.rate = sign() * between(kHandlingMinSpin, kHandlingMaxSpin);
      out.emplace_back(table);
      break;
    }
  }
}

// The phases of a random_handling block (see RandomHandlingBlock), durations summing to duration_s.
std::vector<BasicPhase> drawHandling(const RandomHandlingBlock& block, SplitMix64 rng) {
  const auto weights = weightsOf(block.weights);
  double total_weight = 0.0;
  for (double w : weights) total_weight += w;
  std::vector<BasicPhase> out;
  double left = block.duration_s;
  while (left > kTimeTolerance_s) {
    // the first kind whose cumulative weight exceeds u (never a zero-weight kind)
    double u = rng.uniform() * total_weight;
    int kind = 0;
    while (kind + 1 < kHandlingKinds && (weights[kind] == 0.0 || u >= weights[kind])) u -= weights[kind++];
    auto handling = static_cast<HandlingKind>(kind);
    double d = block.min_segment_s + (block.max_segment_s - block.min_segment_s) * rng.uniform();
    const auto extra = [&handling] { return handling == HandlingKind::kShake ? kHandlingPlace_s : 0.0; };
    if (left - (d + extra()) < block.min_segment_s) {  // no room for another: the last takes the rest
      d = left - extra();
      if (d < block.min_segment_s) {  // too short for the drawn motion
        handling = HandlingKind::kPause;
        d = left;
      }
    }
    const std::size_t first = out.size();
    appendHandlingMotion(handling, d, rng, out);
    if (block.vibration_fraction > 0.0 && rng.uniform() < block.vibration_fraction) {
      std::visit([&block](auto& p) { p.vibration = block.vibration; }, out[first]);
    }
    left -= d + extra();
  }
  return out;
}

/// A scalar and its first two time derivatives.
struct Scalar2 {
  double x = 0.0, dx = 0.0, ddx = 0.0;
};

// quintic smoothstep on [0, 1]: zero rate and acceleration at both ends
Scalar2 quintic(double tau) {
  tau = std::clamp(tau, 0.0, 1.0);
  const double t2 = tau * tau, t3 = t2 * tau;
  return {t3 * (10.0 - 15.0 * tau + 6.0 * t2), 30.0 * t2 * (1.0 - tau) * (1.0 - tau),
          60.0 * tau * (1.0 - tau) * (1.0 - 2.0 * tau)};
}

// Warped time of the shake: sigma' rises from 0 to 1 over the ramp (cubic smoothstep), stays 1,
// and falls back to 0 at the end, with sigma'' = 0 at both ends and at the ramp joins (C2).
Scalar2 warpedTime(double t, double duration, double ramp) {
  auto rising = [ramp](double s) {  // s in [0, ramp]
    const double x = s / ramp;
    return Scalar2{ramp * (x * x * x - 0.5 * x * x * x * x), x * x * (3.0 - 2.0 * x),
                   6.0 * x * (1.0 - x) / ramp};
  };
  if (t < ramp) return rising(t);
  const double end = duration - ramp;  // sigma(duration), by symmetry of the two ramps
  if (t > duration - ramp) {
    const Scalar2 mirrored = rising(duration - t);
    return {end - mirrored.x, mirrored.dx, -mirrored.ddx};
  }
  return {t - 0.5 * ramp, 1.0, 0.0};
}

// Window of the phases that return to their start: quintic rise over the ramp, 1, quintic fall.
Scalar2 window(double t, double duration, double ramp) {
  if (t < ramp) {
    const Scalar2 q = quintic(t / ramp);
    return {q.x, q.dx / ramp, q.ddx / (ramp * ramp)};
  }
  if (t > duration - ramp) {
    const Scalar2 q = quintic((duration - t) / ramp);
    return {q.x, -q.dx / ramp, q.ddx / (ramp * ramp)};
  }
  return {1.0, 0.0, 0.0};
}

Scalar2 product(const Scalar2& a, const Scalar2& b) {
  return {a.x * b.x, a.dx * b.x + a.x * b.dx, a.ddx * b.x + 2.0 * a.dx * b.dx + a.x * b.ddx};
}

Scalar2 scaled(double c, const Scalar2& a) { return {c * a.x, c * a.dx, c * a.ddx}; }

// sin(w t + phi) and its derivatives
Scalar2 sine(double omega, double t, double phi = 0.0) {
  const double s = std::sin(omega * t + phi), c = std::cos(omega * t + phi);
  return {s, omega * c, -omega * omega * s};
}

// Lowest frequency of a free acceleration, as a fraction of its bandwidth.
constexpr double kFreeAccelerationLowFraction = 0.5;
// Sinusoids per axis of the seeded motions (Trajectory::Sinusoids::kCount).
constexpr int kSinusoidCount = 4;

// Acceleration amplitude of each sinusoid: RMS accel_rms over three axes of kSinusoidCount each.
double freeAccelerationAmplitude(const FreeAccelerationPhase& p) {
  return p.accel_rms_mps2 / std::sqrt(3.0) * std::sqrt(2.0 / kSinusoidCount);
}

// Bound on |g| per axis of a free acceleration (amplitudes a_k / w_k^2, each counted twice for
// the sin(phi_k) offset, all at the lowest frequency). Before the exact-RMS scaling of
// normalizeFreeAcceleration; the spread of the frequencies leaves it a margin of about 1.5.
double freeAccelerationExcursionBound_m(const FreeAccelerationPhase& p) {
  const double omega_low = 2.0 * kPi * p.bandwidth_hz * kFreeAccelerationLowFraction;
  return 2.0 * kSinusoidCount * freeAccelerationAmplitude(p) / (omega_low * omega_low);
}

// integral of cos(omega t + phi) over [t0, t1]
double integralOfCos(double omega, double phi, double t0, double t1) {
  if (std::abs(omega) < 1e-12) return (t1 - t0) * std::cos(phi);
  return (std::sin(omega * t1 + phi) - std::sin(omega * t0 + phi)) / omega;
}

void addTranslation(ReferenceState& out, const Eigen::Vector3d& direction_W, const Scalar2& x) {
  out.p_W += x.x * direction_W;
  out.v_W += x.dx * direction_W;
  out.a_W += x.ddx * direction_W;
}

/// Orientation with its body rate and body angular acceleration.
struct Attitude {
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();
  Eigen::Vector3d omega_B = Eigen::Vector3d::Zero();
  Eigen::Vector3d alpha_B = Eigen::Vector3d::Zero();
};

// Q = Q_parent R(axis_B, a): for a body-fixed axis the rates compose as
//   omega = R^T omega_p + a' u,   alpha = R^T alpha_p - a' u x (R^T omega_p) + a'' u.
Attitude rotateAbout(const Attitude& parent, const Eigen::Vector3d& axis_B, const Scalar2& angle) {
  const Eigen::AngleAxisd turn(angle.x, axis_B);
  const Eigen::Matrix3d R_T = turn.toRotationMatrix().transpose();
  const Eigen::Vector3d carried = R_T * parent.omega_B;
  Attitude out;
  out.q_WB = parent.q_WB * Eigen::Quaterniond(turn);
  out.omega_B = carried + angle.dx * axis_B;
  out.alpha_B = R_T * parent.alpha_B - angle.dx * axis_B.cross(carried) + angle.ddx * axis_B;
  return out;
}

template <class Coeffs>
Scalar2 sumOfSinusoids(const Coeffs& c, const Scalar2& u) {
  double g = c.drift * u.x, dg = c.drift, ddg = 0.0;
  for (int k = 0; k < Coeffs::kCount; ++k) {
    const double arg = c.omega_rad_s[k] * u.x + c.phase_rad[k];
    const double w = c.omega_rad_s[k];
    g += c.amplitude[k] * (std::sin(arg) - std::sin(c.phase_rad[k]));
    dg += c.amplitude[k] * w * std::cos(arg);
    ddg -= c.amplitude[k] * w * w * std::sin(arg);
  }
  // chain rule through the warped time u(t)
  return {g, dg * u.dx, ddg * u.dx * u.dx + dg * u.ddx};
}

std::string number(double x) {
  std::ostringstream out;
  out << x;
  return out.str();
}

// rules within one phase that its fields' ranges cannot express
void validatePhase(const BasicPhase& phase, const std::string& path, std::vector<std::string>& errors) {
  auto periodFits = [&](double period_s, double duration_s) {
    if (period_s > 0.5 * duration_s) {
      errors.push_back(path + ".period_s = " + number(period_s) + ": must be <= duration_s / 2 = " +
                       number(0.5 * duration_s) + " s (the period is also the ease-in and ease-out time)");
    }
  };
  if (const auto* accel = std::get_if<FreeAccelerationPhase>(&phase)) {
    const double bound_m = freeAccelerationExcursionBound_m(*accel);
    if (bound_m > accel->lift_height_m) {
      errors.push_back(path + ".accel_rms_mps2 = " + number(accel->accel_rms_mps2) + " at bandwidth_hz = " +
                       number(accel->bandwidth_hz) + " can move the module " + number(bound_m) +
                       " m up or down, more than lift_height_m = " + number(accel->lift_height_m) +
                       " (raise the lift or the bandwidth, or lower the RMS)");
    }
  } else if (const auto* slide = std::get_if<DeskTranslationPhase>(&phase)) {
    periodFits(slide->period_s, slide->duration_s);
  } else if (const auto* tilt = std::get_if<TiltPhase>(&phase)) {
    periodFits(tilt->period_s, tilt->duration_s);
  }
}

}  // namespace

void MotionScript::validate(const std::string& path, std::vector<std::string>& errors) const {
  if (steps.empty()) errors.push_back(path + ".steps: must list at least one phase");
  double t = 0.0;
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const std::string step_path = path + ".steps[" + std::to_string(i) + "]";
    if (const auto* block = std::get_if<RepeatBlock>(&steps[i])) {
      if (block->phases.empty()) errors.push_back(step_path + ".phases: must list at least one phase");
      for (std::size_t k = 0; k < block->phases.size(); ++k) {
        validatePhase(block->phases[k], step_path + ".phases[" + std::to_string(k) + "]", errors);
      }
      if (block->until_s < t - kTimeTolerance_s) {
        errors.push_back(step_path + ".until_s = " + std::to_string(block->until_s) +
                         ": must be >= " + std::to_string(t) + " s, where the block starts");
      }
      t = std::max(t, block->until_s);
    } else if (const auto* handling = std::get_if<RandomHandlingBlock>(&steps[i])) {
      if (handling->max_segment_s < handling->min_segment_s) {
        errors.push_back(step_path + ".max_segment_s = " + number(handling->max_segment_s) +
                         ": must be >= min_segment_s = " + number(handling->min_segment_s));
      }
      double total_weight = 0.0;
      for (double w : weightsOf(handling->weights)) total_weight += w;
      if (!(total_weight > 0.0)) errors.push_back(step_path + ".weights: at least one weight must be > 0");
      t += handling->duration_s;
    } else {
      const BasicPhase phase = *asBasicPhase(steps[i]);
      validatePhase(phase, step_path, errors);
      t += durationOf(phase);
    }
  }
}

MotionScript paperDeskRotationScript(double until_s) {
  MotionScript script;
  script.steps = {RestPhase{5.0}, HandheldShakePhase{}, PlacePhase{}, PausePhase{10.0}};
  RepeatBlock block;
  block.until_s = until_s;
  block.phases = {DeskRotationPhase{}, PausePhase{6.5}};
  script.steps.emplace_back(std::move(block));
  return script;
}

std::vector<TimedSegment> expandTimeline(const MotionScript& script, std::uint64_t seed) {
  std::vector<TimedSegment> out;
  double t = 0.0;
  auto append = [&](const BasicPhase& spec, std::size_t step, int cycle) {
    const double end = t + durationOf(spec);
    out.push_back({t, end, phaseOf(spec), step, cycle, spec});
    t = end;
  };
  for (std::size_t i = 0; i < script.steps.size(); ++i) {
    if (const auto* handling = std::get_if<RandomHandlingBlock>(&script.steps[i])) {
      for (const BasicPhase& p : drawHandling(*handling, handlingStream(seed, i, handling->seed_offset))) {
        append(p, i, -1);
      }
      continue;
    }
    const auto* block = std::get_if<RepeatBlock>(&script.steps[i]);
    if (block == nullptr) {
      append(*asBasicPhase(script.steps[i]), i, -1);
      continue;
    }
    double cycle_s = 0.0;
    for (const auto& p : block->phases) cycle_s += durationOf(p);
    int cycle = 0;
    while (cycle_s > 0.0 && t + cycle_s <= block->until_s + kTimeTolerance_s) {
      for (const auto& p : block->phases) append(p, i, cycle);
      ++cycle;
    }
    if (block->until_s - t <= kTimeTolerance_s) continue;
    // fill up to until_s: extend a final pause of this block, else append one
    if (cycle > 0 && out.back().phase == Phase::kPause) {
      out.back().t_end_s = block->until_s;
      std::get<PausePhase>(out.back().spec).duration_s = block->until_s - out.back().t_start_s;
      t = block->until_s;
    } else {
      append(PausePhase{block->until_s - t}, i, cycle > 0 ? cycle - 1 : -1);
    }
  }
  return out;
}

double totalDuration(const MotionScript& script) {
  const auto timeline = expandTimeline(script, 0);  // any seed: a random block lasts duration_s
  return timeline.empty() ? 0.0 : timeline.back().t_end_s;
}

int totalTurns(const MotionScript& script, std::uint64_t seed) {
  double turns = 0.0;
  for (const auto& segment : expandTimeline(script, seed)) {
    if (const auto* r = std::get_if<DeskRotationPhase>(&segment.spec)) turns += r->turns;
  }
  return static_cast<int>(std::lround(turns));
}

Trajectory::Trajectory(const MotionScript& script, std::uint64_t seed, const Eigen::Vector3d& p_desk_W)
    : segments_(expandTimeline(script, seed)), p_desk_W_(p_desk_W) {
  static_assert(Sinusoids::kCount == kSinusoidCount);
  ReferenceState start;
  start.p_W = p_desk_W;
  data_.resize(segments_.size());
  for (std::size_t i = 0; i < segments_.size(); ++i) {
    data_[i].start = start;
    SplitMix64 rng = segmentStream(seed, i);
    // sinusoid k at frequency fraction(k, uniform) x bandwidth; its amplitude is `amplitude`
    // divided by omega^order (order 1: amplitude of the rate, order 2: of the acceleration)
    auto draw = [&rng](Sinusoids& s, double amplitude, int order, double bandwidth_hz, auto fraction) {
      for (int k = 0; k < Sinusoids::kCount; ++k) {
        s.omega_rad_s[k] = 2.0 * kPi * bandwidth_hz * fraction(k, rng.uniform());
        s.phase_rad[k] = 2.0 * kPi * rng.uniform();
        s.amplitude[k] = amplitude / std::pow(s.omega_rad_s[k], order);
      }
    };
    const auto shake_band = [](int, double u) { return 0.1 + 0.9 * u; };  // [0.1, 1]
    // free acceleration: the central half of k-th of kCount equal slices of [low, 1], so no two
    // frequencies of an axis nearly coincide (no slow beats in the RMS)
    const auto stratified_band = [](int k, double u) {
      constexpr double kLow = kFreeAccelerationLowFraction;
      return kLow + (1.0 - kLow) * (k + 0.25 + 0.5 * u) / Sinusoids::kCount;
    };
    if (const auto* shake = std::get_if<HandheldShakePhase>(&segments_[i].spec)) {
      // each angle gets a third of the rate variance: two thirds of that as a drift of random
      // sign (large excursions, through full turns), one third spread equally over the
      // sinusoids (angle amplitude = rate amplitude / frequency)
      const double rate_rms_per_angle = shake->rotation_rate_rms / std::sqrt(3.0);
      const double rate_amplitude = rate_rms_per_angle * std::sqrt(2.0 / (3.0 * Sinusoids::kCount));
      const double wobble_amplitude = shake->translation_rms_m * std::sqrt(2.0 / Sinusoids::kCount);
      for (auto& angle : data_[i].angle) {
        draw(angle, rate_amplitude, 1, shake->bandwidth_hz, shake_band);
        angle.drift = (rng.uniform() < 0.5 ? -1.0 : 1.0) * rate_rms_per_angle * std::sqrt(2.0 / 3.0);
      }
      for (auto& axis : data_[i].wobble) draw(axis, wobble_amplitude, 0, shake->bandwidth_hz, shake_band);
    } else if (const auto* accel = std::get_if<FreeAccelerationPhase>(&segments_[i].spec)) {
      const double rate_amplitude = accel->rotation_rms / std::sqrt(3.0) * std::sqrt(2.0 / Sinusoids::kCount);
      for (auto& axis : data_[i].wobble) {
        draw(axis, freeAccelerationAmplitude(*accel), 2, accel->bandwidth_hz, stratified_band);
      }
      for (auto& angle : data_[i].angle) draw(angle, rate_amplitude, 1, accel->bandwidth_hz, stratified_band);
      normalizeFreeAcceleration(data_[i], *accel, segments_[i].t_end_s - segments_[i].t_start_s);
    }
    // the next segment starts at rest where this one ends
    const ReferenceState end = evaluate(i, segments_[i].t_end_s - segments_[i].t_start_s);
    start = ReferenceState{};
    start.p_W = end.p_W;
    start.q_WB = end.q_WB.normalized();
  }
}

void Trajectory::normalizeFreeAcceleration(Segment& data, const FreeAccelerationPhase& accel, double duration_s) {
  // scale the three axes together so that the mean of |a|^2 between the ramps is accel_rms^2
  // exactly; a_k(t) = A_k w_k^2 sin(w_k t + phi_k), and sin x sin y = (cos(x - y) - cos(x + y)) / 2
  const double t0 = std::min(accel.ramp_s, 0.5 * duration_s), t1 = duration_s - t0;
  if (t1 - t0 <= kTimeTolerance_s) return;
  double mean_square = 0.0;
  for (const Sinusoids& axis : data.wobble) {
    for (int k = 0; k < Sinusoids::kCount; ++k) {
      for (int l = 0; l < Sinusoids::kCount; ++l) {
        const double b = axis.amplitude[k] * axis.amplitude[l] * std::pow(axis.omega_rad_s[k] * axis.omega_rad_s[l], 2);
        const double difference = integralOfCos(axis.omega_rad_s[k] - axis.omega_rad_s[l],
                                                axis.phase_rad[k] - axis.phase_rad[l], t0, t1);
        const double sum = integralOfCos(axis.omega_rad_s[k] + axis.omega_rad_s[l],
                                         axis.phase_rad[k] + axis.phase_rad[l], t0, t1);
        mean_square += 0.5 * b * (difference - sum) / (t1 - t0);
      }
    }
  }
  if (!(mean_square > 0.0)) return;  // accel_rms = 0: nothing to scale
  const double scale = accel.accel_rms_mps2 / std::sqrt(mean_square);
  for (Sinusoids& axis : data.wobble) {
    for (double& a : axis.amplitude) a *= scale;
  }
}

std::size_t Trajectory::segmentIndex(double t_s) const {
  const auto it = std::upper_bound(segments_.begin(), segments_.end(), t_s,
                                   [](double t, const TimedSegment& s) { return t < s.t_start_s; });
  if (it == segments_.begin()) return 0;
  return static_cast<std::size_t>(it - segments_.begin()) - 1;
}

ReferenceState Trajectory::at(double t_s) const {
  if (segments_.empty()) {
    ReferenceState rest;
    rest.p_W = p_desk_W_;
    return rest;
  }
  t_s = std::clamp(t_s, 0.0, duration());
  const std::size_t i = segmentIndex(t_s);
  return evaluate(i, std::min(t_s, segments_[i].t_end_s) - segments_[i].t_start_s);
}

Phase Trajectory::phaseAt(double t_s) const {
  return segments_.empty() ? Phase::kRest : segments_[segmentIndex(t_s)].phase;
}

ReferenceState Trajectory::evaluate(std::size_t index, double t) const {
  const TimedSegment& segment = segments_[index];
  const Segment& data = data_[index];
  const double duration = segment.t_end_s - segment.t_start_s;
  ReferenceState out = data.start;
  Attitude attitude{data.start.q_WB, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  auto setAttitude = [&out](const Attitude& a) {
    out.q_WB = a.q_WB;
    out.omega_B = a.omega_B;
    out.alpha_B = a.alpha_B;
  };

  if (const auto* shake = std::get_if<HandheldShakePhase>(&segment.spec)) {
    const double ramp = std::min(shake->ramp_s, 0.5 * duration);
    const Scalar2 u = warpedTime(t, duration, ramp);
    // yaw about the (vertical) body z, then pitch about y, then roll about x
    const Eigen::Vector3d axes[3] = {Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitY(),
                                     Eigen::Vector3d::UnitX()};
    for (int k = 0; k < 3; ++k) attitude = rotateAbout(attitude, axes[k], sumOfSinusoids(data.angle[k], u));
    setAttitude(attitude);
    const Scalar2 lift = quintic(t / ramp);
    out.p_W.z() += shake->lift_height_m * lift.x;
    out.v_W.z() = shake->lift_height_m * lift.dx / ramp;
    out.a_W.z() = shake->lift_height_m * lift.ddx / (ramp * ramp);
    for (int k = 0; k < 3; ++k) {
      const Scalar2 w = sumOfSinusoids(data.wobble[k], u);
      out.p_W[k] += w.x;
      out.v_W[k] += w.dx;
      out.a_W[k] += w.ddx;
    }
  } else if (const auto* place = std::get_if<PlacePhase>(&segment.spec)) {
    const Scalar2 s = quintic(t / duration);
    const Eigen::Vector3d delta = p_desk_W_ - data.start.p_W;
    out.p_W = data.start.p_W + s.x * delta;
    out.v_W = (s.dx / duration) * delta;
    out.a_W = (s.ddx / (duration * duration)) * delta;
    const Eigen::Quaterniond q_target(Eigen::AngleAxisd(place->yaw, Eigen::Vector3d::UnitZ()));
    const Eigen::AngleAxisd error(data.start.q_WB.conjugate() * q_target);  // shortest, angle in [0, pi]
    if (error.angle() > 0.0) {
      const double a = error.angle();
      setAttitude(rotateAbout(attitude, error.axis(),
                              {s.x * a, s.dx * a / duration, s.ddx * a / (duration * duration)}));
    }
  } else if (const auto* turn = std::get_if<DeskRotationPhase>(&segment.spec)) {
    // rotating about the world vertical = about the body-fixed axis R0^T z
    const double sign = turn->direction == DeskRotationPhase::Direction::kClockwise ? -1.0 : 1.0;
    const double total = sign * 2.0 * kPi * turn->turns;
    const double tau = std::clamp(t / duration, 0.0, 1.0);
    const Scalar2 s{tau - std::sin(2.0 * kPi * tau) / (2.0 * kPi), 1.0 - std::cos(2.0 * kPi * tau),
                    2.0 * kPi * std::sin(2.0 * kPi * tau)};
    const Eigen::Vector3d axis_B = data.start.q_WB.conjugate() * Eigen::Vector3d::UnitZ();
    setAttitude(rotateAbout(attitude, axis_B,
                            {total * s.x, total * s.dx / duration, total * s.ddx / (duration * duration)}));
  } else if (const auto* table = std::get_if<TurntablePhase>(&segment.spec)) {
    const Scalar2 u = warpedTime(t, duration, std::min(table->ramp_s, 0.5 * duration));
    const Eigen::Vector3d axis_B = data.start.q_WB.conjugate() * Eigen::Vector3d::UnitZ();
    setAttitude(rotateAbout(attitude, axis_B, scaled(table->rate, u)));
  } else if (const auto* accel = std::get_if<FreeAccelerationPhase>(&segment.spec)) {
    const Scalar2 w = window(t, duration, std::min(accel->ramp_s, 0.5 * duration));
    const Scalar2 time{t, 1.0, 0.0};
    const Eigen::Vector3d axes_B[3] = {Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitY(),
                                       Eigen::Vector3d::UnitX()};
    for (int k = 0; k < 3; ++k) {
      attitude = rotateAbout(attitude, axes_B[k], product(w, sumOfSinusoids(data.angle[k], time)));
      addTranslation(out, Eigen::Vector3d::Unit(k), product(w, sumOfSinusoids(data.wobble[k], time)));
    }
    setAttitude(attitude);
    addTranslation(out, Eigen::Vector3d::UnitZ(), scaled(accel->lift_height_m, w));
  } else if (const auto* slide = std::get_if<DeskTranslationPhase>(&segment.spec)) {
    const Scalar2 w = window(t, duration, slide->period_s);
    const Eigen::Vector3d direction_W(std::cos(slide->direction), std::sin(slide->direction), 0.0);
    addTranslation(out, direction_W, scaled(slide->amplitude_m, product(w, sine(2.0 * kPi / slide->period_s, t))));
  } else if (const auto* tilt = std::get_if<TiltPhase>(&segment.spec)) {
    const Scalar2 w = window(t, duration, tilt->period_s);
    const double omega = 2.0 * kPi / tilt->period_s;
    attitude = rotateAbout(attitude, Eigen::Vector3d::UnitY(),
                           scaled(tilt->max_tilt, product(w, sine(omega, t, 0.5 * kPi))));
    setAttitude(rotateAbout(attitude, Eigen::Vector3d::UnitX(), scaled(tilt->max_tilt, product(w, sine(omega, t)))));
  } else if (const auto* eight = std::get_if<Figure8Phase>(&segment.spec)) {
    const double ramp = std::min(eight->ramp_s, 0.5 * duration);
    const Scalar2 w = window(t, duration, ramp);
    const double omega = 2.0 * kPi / eight->period_s;
    // half a turn of yaw per figure, at rest at both ends through the warped time
    attitude = rotateAbout(attitude, Eigen::Vector3d::UnitZ(),
                           scaled(0.5 * omega, warpedTime(t, duration, ramp)));
    attitude = rotateAbout(attitude, Eigen::Vector3d::UnitY(), scaled(kPi / 3.0, product(w, sine(2.0 * omega, t))));
    setAttitude(rotateAbout(attitude, Eigen::Vector3d::UnitX(), scaled(0.5 * kPi, product(w, sine(omega, t)))));
    addTranslation(out, Eigen::Vector3d::UnitX(), scaled(eight->size_m, product(w, sine(omega, t))));
    Scalar2 height = scaled(0.5 * eight->size_m, sine(2.0 * omega, t));
    height.x += eight->lift_height_m;
    addTranslation(out, Eigen::Vector3d::UnitZ(), product(w, height));
  }
  const Vibration& vibration = std::visit([](const auto& p) -> const Vibration& { return p.vibration; }, segment.spec);
  if (vibration.accel_amplitude_mps2 > 0.0) {
    const double omega = 2.0 * kPi * vibration.frequency_hz;
    const Scalar2 w = window(t, duration, std::min(vibration.ramp_s, 0.5 * duration));
    addTranslation(out, Eigen::Vector3d::Unit(static_cast<Eigen::Index>(vibration.axis)),
                   scaled(vibration.accel_amplitude_mps2 / (omega * omega), product(w, sine(omega, t))));
  }
  return out;
}

}  // namespace imubench::sim

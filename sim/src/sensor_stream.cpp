#include "imubench/sim/sensor_stream.hpp"

#include <cmath>
#include <deque>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "imubench/core/format.hpp"
#include "imubench/sim/rng.hpp"
#include "imubench/sim/sensor_error_terms.hpp"

namespace imubench::sim {
namespace {

/// Per-sample std (unit of density * sqrt(Hz)) of white noise of the given density.
double whiteNoiseSigma(double noise_density, double dt_s) { return noise_density / std::sqrt(dt_s); }

/// The random streams of one inertial sensor.
struct InertialChannels {
  Channel noise, walk, turn_on, instability;
};

/// Bias constant over a run: fixed part plus a per-axis N(0, sigma^2) draw.
Eigen::Vector3d drawConstantBias(const Eigen::Vector3d& fixed, double sigma, Rng rng) {
  return fixed + sigma * gaussian3(rng);
}

/// The gyro's and the accelerometer's common model, y_k = D((I + M_k) x_k + b_k + n_k). P is
/// GyroParams or AccelParams; the three terms they name differently (turn-on bias, its sigma, the
/// per-axis walk) are passed in.
template <class P>
class InertialSensor {
 public:
  InertialSensor(const P& p, const Eigen::Vector3d& fixed_bias, double bias_sigma,
                 const Eigen::Vector3d& bias_random_walk, const InertialChannels& channels, std::uint64_t seed,
                 double dt_s)
      : p_(p),
        noise_(deriveSeed(seed, channels.noise)),
        walk_rng_(deriveSeed(seed, channels.walk)),
        instability_rng_(deriveSeed(seed, channels.instability)),
        b_0_(drawConstantBias(fixed_bias, bias_sigma, Rng(deriveSeed(seed, channels.turn_on)))),
        walking_(!isAllZero(bias_random_walk)),
        walk_(b_0_, bias_random_walk, dt_s),
        unstable_(!isAllZero(p.bias_instability)),
        instability_(p.bias_instability, p.bias_correlation_time, dt_s),
        sigma_(whiteNoiseSigma(p.noise_density, dt_s)) {}

  const Eigen::Vector3d& turnOnBias() const { return b_0_; }

  /// The reading y of the next sample's input x at temperature T; bias: the total bias in it.
  /// Returns true if y was clamped at the range.
  bool measure(const Eigen::Vector3d& x, double T_degC, double reference_degC, Eigen::Vector3d& y,
               Eigen::Vector3d& bias) {
    // without a walk the bias is exactly the constant b_0 (not b_0 + 0 * r, which can flip a -0)
    bias = walking_ ? walk_.next(walk_rng_) : b_0_;
    if (unstable_) bias += instability_.next(instability_rng_);
    addTemperatureBias(bias, p_.bias_temp_coeff, T_degC, reference_degC);
    const Eigen::Matrix3d M_k = scaleMisalignmentAt(p_.scale_misalignment, p_.scale_temp_coeff, T_degC, reference_degC);
    y = applyScaleMisalignment(M_k, x) + bias + sigma_ * gaussian3(noise_);
    return digitise(y, p_.lsb, p_.range);
  }

 private:
  P p_;
  Rng noise_, walk_rng_, instability_rng_;
  Eigen::Vector3d b_0_;
  bool walking_;
  RandomWalk walk_;
  bool unstable_;
  GaussMarkov instability_;
  double sigma_;
};

InertialSensor<GyroParams> makeGyro(const GyroParams& p, std::uint64_t seed, double dt_s) {
  const InertialChannels channels{Channel::kGyroNoise, Channel::kGyroBiasWalk, Channel::kGyroTurnOn,
                                  Channel::kGyroBiasInstability};
  return {p, p.turn_on_bias, p.turn_on_bias_sigma, Eigen::Vector3d::Constant(p.bias_random_walk), channels, seed,
          dt_s};
}

InertialSensor<AccelParams> makeAccel(const AccelParams& p, std::uint64_t seed, double dt_s) {
  const InertialChannels channels{Channel::kAccelNoise, Channel::kAccelBiasWalk, Channel::kAccelTurnOn,
                                  Channel::kAccelBiasInstability};
  return {p, p.bias, p.bias_sigma, p.bias_random_walk, channels, seed, dt_s};
}

/// The magnetometer: m~_j = D(W R_mis h_B(t_j - L) + V(t_j - L) + n_j), latched at its own rate
/// and held between its readings.
class Magnetometer {
 public:
  Magnetometer(const MagParams& p, const TimingParams& timing, std::uint64_t seed, const StreamShape& shape)
      : p_(p),
        latency_s_(timing.mag_latency_s),
        noise_(deriveSeed(seed, Channel::kMagNoise)),
        // white noise per reading, at the rate of the readings
        sigma_(timing.mag_rate_hz > 0.0 ? p.noise_density * std::sqrt(timing.mag_rate_hz)
                                        : whiteNoiseSigma(p.noise_density, shape.nominalDt_s())),
        misaligned_(!isAllZero(p.misalignment)),
        R_mis_(misalignmentRotation(p.misalignment)),
        stepped_(!isAllZero(p.hard_iron_step)),
        t_step_s_(shape.t_first_s + p.hard_iron_step_time_s),
        t_step_end_s_(p.hard_iron_step_end_time_s > 0.0 ? shape.t_first_s + p.hard_iron_step_end_time_s
                                                         : std::numeric_limits<double>::infinity()),
        latch_(shape.t_first_s, timing.mag_rate_hz),
        V_(p.hard_iron) {}

  const Eigen::Matrix3d& misalignment() const { return R_mis_; }

  /// Writes the next sample's reading to y.mag_B (clearing kMagFresh on a held repeat) and its
  /// saturation flag to saturated; V: the hard iron in the reading.
  void measure(const TruthSample& s, ImuSample& y, std::uint8_t& saturated, Eigen::Vector3d& V) {
    const double t_field_s = s.t_s - latency_s_;
    if (latency_s_ > 0.0) remember(s, t_field_s);
    const bool latched = latch_.next(s.t_s);
    if (latched) {
      // a new reading: the field and the hard iron of L ago; held until the next
      const Eigen::Vector3d h_B = latency_s_ > 0.0 ? interpolateSamples(recent_, &TruthSample::h_B, t_field_s) : s.h_B;
      const Eigen::Vector3d h_mag = misaligned_ ? Eigen::Vector3d(R_mis_ * h_B) : h_B;
      const bool on = stepped_ && t_field_s >= t_step_s_ && t_field_s < t_step_end_s_;
      V_ = on ? Eigen::Vector3d(p_.hard_iron + p_.hard_iron_step) : p_.hard_iron;
      y_ = distortField(p_.soft_iron, V_, h_mag) + sigma_ * gaussian3(noise_);
      flag_ = digitise(y_, p_.lsb, p_.range) ? kSaturatedMag : 0;
    }
    y.mag_B = y_;
    if (!latched) y.fresh &= static_cast<std::uint8_t>(~kMagFresh);  // a held repeat
    saturated |= flag_;
    V = V_;
  }

 private:
  /// Keeps s and, of the earlier samples, those after the last one strictly before t_field_s: every
  /// later reading's field time is at or after t_field_s, so this is all its interpolation reads.
  void remember(const TruthSample& s, double t_field_s) {
    recent_.push_back(s);
    while (recent_.size() >= 2 && recent_[1].t_s < t_field_s) recent_.pop_front();
  }

  MagParams p_;
  double latency_s_;
  Rng noise_;
  double sigma_;
  bool misaligned_;
  Eigen::Matrix3d R_mis_;
  bool stepped_;
  double t_step_s_, t_step_end_s_;
  MagLatch latch_;
  std::deque<TruthSample> recent_;  ///< the samples the latency's interpolation may still read
  Eigen::Vector3d y_ = Eigen::Vector3d::Zero(), V_;  ///< the held reading and its hard iron
  std::uint8_t flag_ = 0;                            ///< its saturation flag
};

/// Throws as measure() does if the timing is impossible for a stream of this shape, or if fewer
/// than 2 samples survive the drops (counted on a copy of the drops' own stream).
void checkStream(const SensorParams& params, std::uint64_t seed, const StreamShape& shape) {
  requireTwoSamples(shape.samples);
  const std::vector<std::string> problems =
      timingProblems(params.timing, shape.nominalDt_s(), shape.min_spacing_s, "sensor.timing");
  if (!problems.empty()) {
    std::string text = "sensor model: ";
    for (std::size_t i = 0; i < problems.size(); ++i) text += (i ? "; " : "") + problems[i];
    throw std::invalid_argument(text);
  }
  const double p = params.timing.drop_probability;
  if (!(p > 0.0)) return;
  Rng rng(deriveSeed(seed, Channel::kDropSample));
  std::size_t kept = 0;
  for (std::size_t k = 0; k < shape.samples && kept < 2; ++k) kept += keepSample(p, rng) ? 1 : 0;
  if (kept < 2) {
    throw std::invalid_argument("sensor model: sensor.timing.drop_probability = " + formatExact(p) + " kept " +
                                std::to_string(kept) + " of " + std::to_string(shape.samples) +
                                " samples; at least 2 must remain");
  }
}

template <class T>
void append(std::vector<T>& whole, std::vector<T>&& chunk) {
  if (whole.empty()) {
    whole = std::move(chunk);
  } else {
    whole.insert(whole.end(), chunk.begin(), chunk.end());
  }
}

}  // namespace

struct SensorModel::State {
  State(const SensorParams& params, std::uint64_t seed, const StreamShape& stream)
      : shape(stream),
        temperature(params.temperature),
        timing(params.timing),
        gyro(makeGyro(params.gyro, seed, shape.nominalDt_s())),
        accel(makeAccel(params.accel, seed, shape.nominalDt_s())),
        mag(params.mag, params.timing, seed, shape),
        jitter(deriveSeed(seed, Channel::kTimestampJitter)),
        drop(deriveSeed(seed, Channel::kDropSample)) {
    constants.gyro_turn_on_bias_B = gyro.turnOnBias();
    constants.gyro_scale_misalignment = params.gyro.scale_misalignment;
    constants.accel_bias_B = accel.turnOnBias();
    constants.accel_scale_misalignment = params.accel.scale_misalignment;
    constants.soft_iron_W = params.mag.soft_iron;
    constants.mag_misalignment_R = mag.misalignment();
  }

  StreamShape shape;
  TemperatureParams temperature;
  TimingParams timing;
  InertialSensor<GyroParams> gyro;
  InertialSensor<AccelParams> accel;
  Magnetometer mag;
  Rng jitter, drop;
  std::size_t index = 0;                  ///< index in the whole stream of the next truth sample
  std::uint8_t latched_since_kept = 0;    ///< fresh bits of the samples dropped since the last kept one
  bool kept_any = false;
  SensorTruth constants;
};

SensorModel::SensorModel(const SensorParams& params, std::uint64_t seed, const StreamShape& shape) {
  checkStream(params, seed, shape);
  state_ = std::make_unique<State>(params, seed, shape);
}

SensorModel::~SensorModel() = default;
SensorModel::SensorModel(SensorModel&&) noexcept = default;
SensorModel& SensorModel::operator=(SensorModel&&) noexcept = default;

void SensorModel::next(const TruthStream& chunk, ImuStream& imu, SensorTruth& series) {
  State& st = *state_;
  // past the shape, the drops counted and the dt used would not be this stream's
  if (chunk.size() > st.shape.samples - st.index) {
    throw std::invalid_argument("sensor model: a chunk of " + std::to_string(chunk.size()) + " samples after " +
                                std::to_string(st.index) + " goes past the stream's " +
                                std::to_string(st.shape.samples));
  }
  imu.clear();
  imu.reserve(chunk.size());
  series = SensorTruth{};
  series.gyro_bias_B.reserve(chunk.size());
  series.accel_bias_series_B.reserve(chunk.size());
  series.hard_iron_V_series_uT.reserve(chunk.size());
  series.saturated.reserve(chunk.size());
  series.temperature_degC.reserve(chunk.size());
  series.truth_index.reserve(chunk.size());
  const double jitter_bound_s = kMaxJitterFraction * st.shape.min_spacing_s;
  const bool jittered = st.timing.timestamp_jitter_s > 0.0;
  const bool dropping = st.timing.drop_probability > 0.0;
  const double reference_degC = st.temperature.reference_degC;
  for (const TruthSample& s : chunk) {
    const std::size_t k = st.index++;
    ImuSample y;
    y.t_s = s.t_s;
    const double T_degC = temperatureAt(st.temperature, s.t_s - st.shape.t_first_s);
    std::uint8_t saturated = 0;
    Eigen::Vector3d b_g, b_a, V;
    if (st.gyro.measure(s.omega_B, T_degC, reference_degC, y.gyr_B, b_g)) saturated |= kSaturatedGyro;
    if (st.accel.measure(s.f_B, T_degC, reference_degC, y.acc_B, b_a)) saturated |= kSaturatedAccel;
    st.mag.measure(s, y, saturated, V);
    // the readings are those of the true instant; only the stamp errs
    if (jittered) y.t_s += timestampError(st.timing.timestamp_jitter_s, jitter_bound_s, st.jitter);
    if (dropping) {
      // a reading whose latch sample was dropped is new at the first kept sample that holds it
      st.latched_since_kept |= y.fresh;
      if (!keepSample(st.timing.drop_probability, st.drop)) continue;
      y.fresh = st.latched_since_kept;
      st.latched_since_kept = 0;
    }
    if (!st.kept_any) st.constants.hard_iron_V_uT = V;
    st.kept_any = true;
    imu.push_back(y);
    series.gyro_bias_B.push_back(b_g);
    series.accel_bias_series_B.push_back(b_a);
    series.hard_iron_V_series_uT.push_back(V);
    series.saturated.push_back(saturated);
    series.temperature_degC.push_back(T_degC);
    series.truth_index.push_back(k);
  }
}

void SensorModel::next(const TruthStream& chunk, MeasuredChunk& out) {
  const std::size_t first_index = state_->index;
  next(chunk, out.imu, out.series);
  out.truth.clear();
  out.truth.reserve(out.series.truth_index.size());
  for (const std::size_t k : out.series.truth_index) out.truth.push_back(chunk[k - first_index]);
}

SensorTruth SensorModel::constants() const { return state_->constants; }

void appendSeries(SensorTruth& whole, SensorTruth&& chunk) {
  append(whole.gyro_bias_B, std::move(chunk.gyro_bias_B));
  append(whole.accel_bias_series_B, std::move(chunk.accel_bias_series_B));
  append(whole.hard_iron_V_series_uT, std::move(chunk.hard_iron_V_series_uT));
  append(whole.saturated, std::move(chunk.saturated));
  append(whole.temperature_degC, std::move(chunk.temperature_degC));
  append(whole.truth_index, std::move(chunk.truth_index));
}

}  // namespace imubench::sim

#pragma once
// The MuJoCo simulation of simulate.hpp, resumable: the truth stream produced chunk by chunk, so
// that a long run never holds it whole. The physics state (mjData) is kept between chunks, so the
// chunks, whatever their sizes, concatenate to the bits of simulate(), which drains a Simulation.

#include <cstddef>
#include <cstdint>
#include <memory>

#include "imubench/core/streams.hpp"
#include "imubench/sim/environment.hpp"
#include "imubench/sim/motion.hpp"
#include "imubench/sim/simulate.hpp"
#include "imubench/sim/stream_shape.hpp"

namespace imubench::sim {

class Simulation {
 public:
  /// Validates and loads as simulate() does (the same exceptions, the same messages).
  Simulation(const MotionScript& script, const Environment& env, const SimParams& params, std::uint64_t seed,
             SampleProgress progress = {});
  ~Simulation();  ///< frees MuJoCo's model and data
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;
  Simulation(Simulation&&) noexcept;
  Simulation& operator=(Simulation&&) noexcept;

  /// The stream's shape, known before the first chunk: bit-equal to shapeOf(simulate(...)).
  StreamShape shape() const;
  /// out cleared, then the next at most max_samples samples; returns their count (0 once done()).
  /// Throws std::runtime_error on MuJoCo instability, as simulate() does.
  std::size_t next(std::size_t max_samples, TruthStream& out);
  bool done() const;
  /// Of the steps run so far: complete (physics_steps, wall_time_s, tracking errors) once done().
  const SimStats& stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace imubench::sim

#pragma once
// A delay line or sliding window counted in seconds, not samples: readings are summed into blocks
// of a given duration, and a fixed number of the latest closed blocks is kept (on the stack, no
// allocation). A block closes at the sample nearest to its duration (closesBlock), so at any rate
// the span is exact to half a sample period or block_s / 2, whichever is larger: at a sample rate
// below one per block every reading is a block of its own and the span stretches.
// Used by the bias tracker's stillness intervals and learning delay and the calibration gate's
// window.
//
// Sum is what a block accumulates (a rate vector, or a value and its square); it must support
// += and be given its zero (Eigen types do not default to zero).

#include <algorithm>
#include <array>

namespace imubench {

/// True if a block that now spans duration_s (this sample's step dt_s included) should close
/// here rather than after the next sample: the sample nearest to block_s ends it.
inline bool closesBlock(double duration_s, double dt_s, double block_s) {
  return duration_s >= block_s - 0.5 * dt_s;
}

template <class Sum, int kBlocks>
class TimeBlocks {
 public:
  struct Block {
    Sum sum;                  ///< sum of the readings
    double duration_s = 0.0;  ///< sum of their time steps (s)
    int count = 0;            ///< how many readings
  };

  explicit TimeBlocks(const Sum& zero) : zero_(zero) { clear(); }

  /// Forget every block (the span starts over).
  void clear() {
    for (Block& b : ring_) b = Block{zero_, 0.0, 0};
    current_ = Block{zero_, 0.0, 0};
    head_ = 0;
    filled_ = 0;
  }

  /// Adds one reading over dt_s; closes the current block once it spans block_s. Returns true if
  /// a block closed with this reading.
  bool add(const Sum& x, double dt_s, double block_s) {
    current_.sum += x;
    current_.duration_s += dt_s;
    ++current_.count;
    if (!closesBlock(current_.duration_s, dt_s, block_s)) return false;
    ring_[head_] = current_;
    head_ = (head_ + 1) % kBlocks;
    filled_ = std::min(filled_ + 1, kBlocks);
    current_ = Block{zero_, 0.0, 0};
    return true;
  }

  /// Closed blocks held (<= kBlocks).
  int filled() const { return filled_; }
  /// The closed block `age` closes ago (0 = the latest); age < filled().
  const Block& closed(int age) const { return ring_[(head_ - 1 - age + 2 * kBlocks) % kBlocks]; }
  /// visit(block) on the closed blocks from the latest back, until it returns false (the same
  /// order as closed(0), closed(1), ..., without a division a block).
  /// Two straight runs down the ring (head_ - 1 to 0, then the wrapped part from the end), no
  /// index wrapping a block.
  template <class Visit>
  void visitLatest(Visit&& visit) const {
    const int recent = std::min(filled_, head_);
    for (int i = head_ - 1; i >= head_ - recent; --i) {
      if (!visit(ring_[i])) return;
    }
    for (int i = kBlocks - 1; i >= kBlocks - (filled_ - recent); --i) {
      if (!visit(ring_[i])) return;
    }
  }

 private:
  Sum zero_;
  std::array<Block, kBlocks> ring_{};
  Block current_{};
  int head_ = 0;
  int filled_ = 0;
};

}  // namespace imubench

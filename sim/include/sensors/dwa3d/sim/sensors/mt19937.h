// Mt19937_64: std::mt19937_64's sequence, bit for bit (the same seeding, the same 312-word twist,
// the same tempering), with the twist and the tempering done for the whole block at once in loops
// the compiler vectorizes, so that a draw is a load. The sensors draw from it a hundred thousand
// times a LiDAR frame (docs/performance.md, "the noise streams").
//
// Satisfies UniformRandomBitGenerator. Thread safety: none (one stream per user).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace dwa3d::sim::sensors {

class Mt19937_64 {
 public:
  using result_type = std::uint64_t;
  static constexpr std::size_t kStateSize = 312;

  // std::mt19937_64(seed)'s state.
  explicit Mt19937_64(result_type seed = 5489u);

  static constexpr result_type min() { return 0; }
  static constexpr result_type max() { return ~result_type{0}; }
  // The next number of std::mt19937_64(seed)'s sequence.
  result_type operator()() {
    if (next_ == kStateSize) Refill();
    return out_[next_++];
  }

 private:
  void Refill();  // the next block: twist the state, temper all of it into out_

  alignas(64) std::array<result_type, kStateSize> x_;    // the state, untempered
  alignas(64) std::array<result_type, kStateSize> out_;  // the block being drawn, tempered
  std::size_t next_ = kStateSize;
};

}  // namespace dwa3d::sim::sensors

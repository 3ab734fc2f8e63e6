#include "dwa3d/sim/sensors/mt19937.h"

namespace dwa3d::sim::sensors {
namespace {

// MT19937-64's parameters (std::mt19937_64's template arguments).
constexpr std::size_t kN = Mt19937_64::kStateSize, kM = 156;
constexpr std::uint64_t kUpper = ~std::uint64_t{0} << 31, kLower = ~kUpper;
constexpr std::uint64_t kMatrixA = 0xb5026f5aa96619e9ull;

// One word of the twist: libstdc++'s _M_gen_rand, with the conditional xor as a mask.
inline std::uint64_t Twisted(std::uint64_t word, std::uint64_t next, std::uint64_t far) {
  const std::uint64_t y = (word & kUpper) | (next & kLower);
  return far ^ (y >> 1) ^ ((std::uint64_t{0} - (y & 1u)) & kMatrixA);
}

// The twist in _M_gen_rand's three ranges, each of whose words reads only words already final
// for it (the first range old ones; the second the first range's new ones), so each loop
// vectorizes; then the tempering of every word. Integer operations only, so every clone (AVX-512
// where the CPU has it, else the x86-64 baseline) gives the same words.
[[gnu::target_clones("avx512f", "default")]] void TwistAndTemper(std::uint64_t* __restrict x,
                                                                 std::uint64_t* __restrict out) {
  for (std::size_t k = 0; k < kN - kM; ++k) x[k] = Twisted(x[k], x[k + 1], x[k + kM]);
  for (std::size_t k = kN - kM; k < kN - 1; ++k) {
    x[k] = Twisted(x[k], x[k + 1], x[k - (kN - kM)]);
  }
  x[kN - 1] = Twisted(x[kN - 1], x[0], x[kM - 1]);
  for (std::size_t i = 0; i < kN; ++i) {
    std::uint64_t z = x[i];
    z ^= (z >> 29) & 0x5555555555555555ull;
    z ^= (z << 17) & 0x71d67fffeda60000ull;
    z ^= (z << 37) & 0xfff7eee000000000ull;
    z ^= z >> 43;
    out[i] = z;
  }
}

}  // namespace

Mt19937_64::Mt19937_64(result_type seed) {
  x_[0] = seed;
  for (std::size_t i = 1; i < kN; ++i) {
    result_type v = x_[i - 1];
    v ^= v >> 62;
    v *= 6364136223846793005ull;
    v += i;
    x_[i] = v;
  }
}

void Mt19937_64::Refill() {
  TwistAndTemper(x_.data(), out_.data());
  next_ = 0;
}

}  // namespace dwa3d::sim::sensors

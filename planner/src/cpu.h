// What the CPU running the planner has, for the code paths that use AVX-512 where it exists (each
// gives the same answers as its baseline path, bit for bit).
#pragma once

namespace dwa3d::internal {

// AVX-512F: found once per process.
inline bool Avx512fSupported() {
#if defined(__x86_64__)
  static const bool supported = __builtin_cpu_supports("avx512f");
  return supported;
#else
  return false;
#endif
}

}  // namespace dwa3d::internal

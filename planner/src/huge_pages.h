// Internal: an allocator for large buffers that asks for transparent huge pages.
//
// A buffer of 2 MiB or more is mapped on its own, 2 MiB-aligned, with madvise(MADV_HUGEPAGE)
// (Linux, where transparent huge pages are "madvise" or "always"): its first touch then faults
// once per 2 MiB instead of once per 4 KiB page. A fault costs about 8.5 us on the VMs CI and
// sweeps run on (docs/performance.md), and a plan's grid or a new map region touches hundreds of
// pages. Smaller buffers, and other systems, use std::allocator. Contents are as std::allocator's
// (a std::vector initializes what it allocates). Thread safety: as std::allocator.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <new>
#include <vector>
#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace dwa3d::internal {

inline constexpr std::size_t kHugePage = std::size_t{2} << 20;

// Maps `bytes` (a multiple of kHugePage) at a kHugePage boundary, huge pages asked for; null when
// the system refuses.
inline void* MapHuge(std::size_t bytes) {
#if defined(__linux__)
  // Map one huge page more, then unmap the slack on both sides of the aligned run.
  void* raw =
      mmap(nullptr, bytes + kHugePage, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (raw == MAP_FAILED) return nullptr;
  const auto begin = reinterpret_cast<std::uintptr_t>(raw);
  const std::uintptr_t aligned = (begin + kHugePage - 1) & ~(kHugePage - 1);
  if (aligned > begin) munmap(raw, aligned - begin);
  const std::uintptr_t end = begin + bytes + kHugePage;
  if (end > aligned + bytes)
    munmap(reinterpret_cast<void*>(aligned + bytes), end - aligned - bytes);
  void* p = reinterpret_cast<void*>(aligned);
  madvise(p, bytes, MADV_HUGEPAGE);  // advice only: without it the pages are small
  return p;
#else
  (void)bytes;
  return nullptr;
#endif
}

inline void UnmapHuge(void* p, std::size_t bytes) {
#if defined(__linux__)
  munmap(p, bytes);
#else
  (void)p, (void)bytes;
#endif
}

template <class T>
struct HugePageAllocator {
  using value_type = T;
  HugePageAllocator() = default;
  template <class U>
  HugePageAllocator(const HugePageAllocator<U>&) {}

  static std::size_t Mapped(std::size_t n) {  // 0: not mapped on its own
    const std::size_t bytes = n * sizeof(T);
    return bytes >= kHugePage ? (bytes + kHugePage - 1) & ~(kHugePage - 1) : 0;
  }
  T* allocate(std::size_t n) {
    if (n > std::size_t(-1) / sizeof(T)) throw std::bad_array_new_length();
    if (const std::size_t bytes = Mapped(n); bytes != 0) {
      if (void* p = MapHuge(bytes)) return static_cast<T*>(p);
      throw std::bad_alloc();
    }
    return std::allocator<T>().allocate(n);
  }
  void deallocate(T* p, std::size_t n) {
    if (const std::size_t bytes = Mapped(n); bytes != 0) {
      UnmapHuge(p, bytes);
      return;
    }
    std::allocator<T>().deallocate(p, n);
  }
  template <class U>
  bool operator==(const HugePageAllocator<U>&) const {
    return true;
  }
};

template <class T>
using HugeVector = std::vector<T, HugePageAllocator<T>>;

}  // namespace dwa3d::internal

// Vectors whose storage starts on a cache line (64 bytes), for the
// per-particle records that the pair kernel loads by partner index
// (packed_particles.hpp, PairContacts::j_sums). glibc's malloc hands large
// blocks out 16 bytes past a page boundary, so a 64-byte record at index j
// straddled two cache lines (and a 32-byte one every other time): each
// partner cost one more line than it needs, and the prefetch of its first
// line left the second one to miss.
#pragma once

#include <cstddef>
#include <new>
#include <vector>

namespace soilunit {

inline constexpr std::size_t kCacheLineBytes = 64;

template <class T>
struct CacheAlignedAllocator {
  using value_type = T;
  CacheAlignedAllocator() = default;
  template <class U>
  CacheAlignedAllocator(const CacheAlignedAllocator<U>&) noexcept {}
  T* allocate(std::size_t n) {
    return static_cast<T*>(::operator new(n * sizeof(T), std::align_val_t(kCacheLineBytes)));
  }
  // The unsized aligned delete: clang declares the sized one only with
  // -fsized-deallocation.
  void deallocate(T* p, std::size_t) noexcept { ::operator delete(p, std::align_val_t(kCacheLineBytes)); }
  template <class U>
  bool operator==(const CacheAlignedAllocator<U>&) const noexcept {
    return true;
  }
};

template <class T>
using CacheAlignedVector = std::vector<T, CacheAlignedAllocator<T>>;

}  // namespace soilunit

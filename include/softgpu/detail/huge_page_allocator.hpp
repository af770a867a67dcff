// An allocator for the large buffers the pipeline walks in two dimensions (attachments,
// textures, frame arenas). A 64x64 tile of a 1080p RGBA8 target spans 64 rows 7.5 KiB apart,
// a different 4 KiB page each: with 4 KiB pages every tile visit misses the TLB dozens of
// times, and in a virtual machine each miss is a two-level page walk. Blocks of 2 MiB or
// more are 2 MiB aligned and marked for transparent huge pages (Linux madvise; a hint the
// kernel may ignore); smaller ones come from operator new as usual.
#pragma once

#include <cstddef>
#include <new>

namespace softgpu::detail {

void* allocateLargeBlock(std::size_t bytes);
void freeLargeBlock(void* block, std::size_t bytes) noexcept;

template <class T> struct HugePageAllocator {
  using value_type = T;
  HugePageAllocator() = default;
  template <class U> HugePageAllocator(const HugePageAllocator<U>&) noexcept {}
  T* allocate(std::size_t n) {
    if (n > static_cast<std::size_t>(-1) / sizeof(T)) throw std::bad_array_new_length();
    return static_cast<T*>(allocateLargeBlock(n * sizeof(T)));
  }
  void deallocate(T* p, std::size_t n) noexcept { freeLargeBlock(p, n * sizeof(T)); }
  template <class U> bool operator==(const HugePageAllocator<U>&) const noexcept { return true; }
};

}  // namespace softgpu::detail

// A bump allocator for the data of one render pass (setup primitives, shaded vertices,
// attribute arrays). reset() at the end of the pass keeps the memory, so a frame in the
// steady state allocates nothing from the heap.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <new>
#include <type_traits>
#include <vector>

#include "softgpu/detail/huge_page_allocator.hpp"

namespace softgpu::detail {

// Cache-line aligned: the arenas of frontend chunks are allocated one after another and used
// by different threads at once, and their offsets change with every allocation.
class alignas(64) FrameArena {
 public:
  explicit FrameArena(std::size_t blockSize = 1 << 20) : blockSize_(blockSize) {}
  FrameArena(const FrameArena&) = delete;
  FrameArena& operator=(const FrameArena&) = delete;

  /// Uninitialized storage for `count` objects of a trivially destructible type.
  template <class T> T* allocate(std::size_t count = 1) {
    static_assert(std::is_trivially_destructible_v<T>, "the arena never runs destructors");
    return static_cast<T*>(allocateBytes(count * sizeof(T), alignof(T)));
  }

  void* allocateBytes(std::size_t size, std::size_t alignment) {
    size = std::max<std::size_t>(size, 1);
    while (true) {
      if (current_ == blocks_.size()) {
        const std::size_t blockSize = std::max(blockSize_, size + alignment);
        blocks_.push_back(Block{static_cast<std::byte*>(allocateLargeBlock(blockSize)), blockSize});
      }
      Block& b = blocks_[current_];
      const auto base = reinterpret_cast<std::uintptr_t>(b.memory.get());
      const std::uintptr_t aligned = (base + offset_ + alignment - 1) & ~(std::uintptr_t(alignment) - 1);
      if (aligned + size <= base + b.size) {
        offset_ = aligned + size - base;
        return reinterpret_cast<void*>(aligned);
      }
      ++current_;
      offset_ = 0;
    }
  }

  /// A position in the arena to roll back to, freeing what was allocated after it.
  struct Mark {
    std::size_t block, offset;
  };
  Mark mark() const { return {current_, offset_}; }
  void rollback(Mark m) {
    current_ = m.block;
    offset_ = m.offset;
  }

  /// Prefetches for writing the `bytes` that start `ahead` bytes past the next allocation.
  /// The arena's memory is reused every pass, and its lines were last read by whichever core
  /// rendered the tiles: a store to such a line waits for that core to give it up (110 ns
  /// between the two cores of our 2-vCPU machine, 22 ns from the core's own L3), so a writer
  /// that allocates sequentially asks for the lines early.
  void prefetchForWrite(std::size_t ahead, std::size_t bytes) const {
    if (current_ == blocks_.size()) return;
    const std::byte* next = blocks_[current_].memory.get() + offset_ + ahead;
    for (std::size_t offset = 0; offset < bytes; offset += 64) __builtin_prefetch(next + offset, 1);
  }

  void reset() {
    current_ = 0;
    offset_ = 0;
  }

 private:
  std::size_t blockSize_;
  /// Blocks of 2 MiB or more are huge-page backed (huge_page_allocator.hpp).
  struct Block {
    struct Free {
      std::size_t size;
      void operator()(std::byte* p) const noexcept { freeLargeBlock(p, size); }
    };
    Block(std::byte* p, std::size_t bytes) : memory(p, Free{bytes}), size(bytes) {}
    std::unique_ptr<std::byte[], Free> memory;
    std::size_t size;
  };
  std::vector<Block> blocks_;
  std::size_t current_ = 0, offset_ = 0;
};

}  // namespace softgpu::detail

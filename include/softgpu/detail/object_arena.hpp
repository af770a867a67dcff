// Storage for copies of arbitrary objects (the uniforms a command buffer records) that is
// reused across recordings: reset() destroys the objects but keeps the memory.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <new>
#include <utility>
#include <vector>

namespace softgpu::detail {

class ObjectArena {
 public:
  ObjectArena() = default;
  ObjectArena(const ObjectArena&) = delete;
  ObjectArena& operator=(const ObjectArena&) = delete;
  ~ObjectArena() { reset(); }

  template <class T> const T* copy(const T& value) {
    void* memory = allocate(sizeof(T), alignof(T));
    T* object = new (memory) T(value);
    if constexpr (!std::is_trivially_destructible_v<T>)
      destructors_.push_back({object, [](void* p) { static_cast<T*>(p)->~T(); }});
    return object;
  }

  void reset() {
    for (auto it = destructors_.rbegin(); it != destructors_.rend(); ++it) it->destroy(it->object);
    destructors_.clear();
    block_ = 0;
    offset_ = 0;
  }

 private:
  static constexpr std::size_t kBlockSize = 64 * 1024;
  struct Destructor {
    void* object;
    void (*destroy)(void*);
  };
  struct Block {
    std::unique_ptr<std::byte[]> memory;
    std::size_t size;
  };

  void* allocate(std::size_t size, std::size_t alignment) {
    for (;; ++block_, offset_ = 0) {
      if (block_ == blocks_.size()) {
        const std::size_t blockSize = std::max(kBlockSize, size + alignment);
        blocks_.push_back({std::make_unique<std::byte[]>(blockSize), blockSize});
      }
      Block& b = blocks_[block_];
      std::size_t aligned = (offset_ + alignment - 1) / alignment * alignment;
      // The block's own address matters for alignment too.
      const auto base = reinterpret_cast<std::uintptr_t>(b.memory.get());
      aligned = ((base + aligned + alignment - 1) / alignment * alignment) - base;
      if (aligned + size <= b.size) {
        offset_ = aligned + size;
        return b.memory.get() + aligned;
      }
    }
  }

  std::vector<Block> blocks_;
  std::vector<Destructor> destructors_;
  std::size_t block_ = 0, offset_ = 0;
};

}  // namespace softgpu::detail

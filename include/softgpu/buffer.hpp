// Buffers: linear memory that vertex fetch and index fetch read from.
#pragma once

#include <cstddef>
#include <cstring>
#include <span>
#include <type_traits>
#include <vector>

#include "softgpu/detail/huge_page_allocator.hpp"

namespace softgpu {

class Buffer {
 public:
  Buffer() = default;
  explicit Buffer(std::size_t size) : data_(size) {}
  explicit Buffer(std::span<const std::byte> bytes) : data_(bytes.begin(), bytes.end()) {}
  /// A buffer holding a copy of a contiguous range of trivially copyable values.
  template <class T> requires std::is_trivially_copyable_v<T>
  static Buffer fromSpan(std::span<const T> values) {
    return Buffer(std::as_bytes(values));
  }
  template <class T> requires std::is_trivially_copyable_v<T>
  static Buffer fromVector(const std::vector<T>& values) {
    return fromSpan(std::span<const T>(values));
  }

  std::size_t size() const { return data_.size(); }
  const std::byte* data() const { return data_.data(); }
  std::byte* data() { return data_.data(); }
  /// Copies bytes into the buffer at offset; throws ApiError when they do not fit.
  void write(std::size_t offset, std::span<const std::byte> bytes);

 private:
  std::vector<std::byte, detail::HugePageAllocator<std::byte>> data_;
};

}  // namespace softgpu

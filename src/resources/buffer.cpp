// Buffer updates.
#include "softgpu/buffer.hpp"

#include <string>

#include "softgpu/error.hpp"

namespace softgpu {

void Buffer::write(std::size_t offset, std::span<const std::byte> bytes) {
  if (offset > data_.size() || bytes.size() > data_.size() - offset)
    throw ApiError("Buffer::write: " + std::to_string(bytes.size()) + " bytes at offset " + std::to_string(offset) +
                   " do not fit in a buffer of " + std::to_string(data_.size()));
  std::memcpy(data_.data() + offset, bytes.data(), bytes.size());
}

}  // namespace softgpu

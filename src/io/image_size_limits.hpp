// The sanity bound every image decoder applies to the size a file's header claims, before it
// decodes or allocates anything: a few bytes of header must not make us allocate gigabytes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

#include "softgpu/image.hpp"
#include "softgpu/io/io_error.hpp"

namespace softgpu::io {

/// Throws IoError unless 1 <= width, height <= Image::kMaxDimension and the decoded image,
/// width * height * bytesPerPixel, fits in maxBytes. Takes 64-bit sizes so that a header's
/// absurd values reach the check intact.
inline void checkImageSize(const std::filesystem::path& name, std::int64_t width, std::int64_t height,
                           std::size_t bytesPerPixel, std::size_t maxBytes) {
  const std::string size = std::to_string(width) + "x" + std::to_string(height);
  if (width < 1 || height < 1) throw IoError(name, "the header gives an empty image size " + size);
  if (width > Image::kMaxDimension || height > Image::kMaxDimension)
    throw IoError(name, "the header gives an image size " + size + " beyond the limit of " +
                            std::to_string(Image::kMaxDimension) + " texels per side");
  // Both factors are at most 2^14, so the product cannot overflow 64 bits.
  const auto bytes = static_cast<std::uint64_t>(width) * static_cast<std::uint64_t>(height) * bytesPerPixel;
  if (bytes > maxBytes)
    throw IoError(name, "the header gives an image size " + size + " (" + std::to_string(bytes) +
                            " bytes decoded) beyond the limit of " + std::to_string(maxBytes) + " bytes");
}

}  // namespace softgpu::io

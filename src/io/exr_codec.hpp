// OpenEXR reading and writing through the OpenEXR library, from and to memory.
#pragma once

#include <cstddef>
#include <filesystem>
#include <span>
#include <vector>

#include "softgpu/io/image_file.hpp"

namespace softgpu::io {

/// Throws IoError.
Image decodeExr(std::span<const std::byte> bytes, const std::filesystem::path& name, const ImageLoadOptions& options);
std::vector<std::byte> encodeExr(const Image& image, const std::filesystem::path& name,
                                 const ImageSaveOptions& options);

}  // namespace softgpu::io

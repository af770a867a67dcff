// PNG writing through libpng, into memory.
#pragma once

#include <cstddef>
#include <filesystem>
#include <vector>

#include "softgpu/io/image_file.hpp"

namespace softgpu::io {

/// Throws IoError.
std::vector<std::byte> encodePng(const Image& image, const std::filesystem::path& name,
                                 const ImageSaveOptions& options);

}  // namespace softgpu::io

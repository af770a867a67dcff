// PNG encoding of a rendered color image (through stb_image_write), in memory so that the
// bytes can go to an AtomicFile and a failed encode never touches the output path.
#pragma once

#include <cstddef>
#include <vector>

#include "softgpu/image.hpp"

namespace softgpu::cli {

/// The image as an 8-bit RGB PNG (alpha dropped, as lpref writes its images), row 0 = top.
/// Throws std::runtime_error when stb_image_write fails.
std::vector<std::byte> encodePngRgb(const Image& color);

}  // namespace softgpu::cli

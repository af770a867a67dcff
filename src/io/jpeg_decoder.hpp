// Decoding of JPEG files through libjpeg-turbo (Debian's libjpeg62-turbo), the libjpeg that
// OSS-Fuzz keeps under fuzzing; stb_image's JPEG decoder overran its Huffman tables on
// corrupt files (found by tests/fuzz/fuzz_stb_image, in CI).
#pragma once

#include <cstddef>
#include <filesystem>
#include <span>

#include "softgpu/io/image_file.hpp"

namespace softgpu::io {

/// Baseline, progressive and arithmetic-coded JPEG; grayscale, YCbCr, RGB, CMYK and YCCK files
/// all become RGBA8 (alpha 255). A file that ends early, or whose entropy-coded data is damaged
/// so that pixels would be missing or wrong, is an IoError, as is a bad header or a size beyond
/// `options.maxBytes`.
Image decodeJpeg(std::span<const std::byte> bytes, const std::filesystem::path& name, const ImageLoadOptions& options);

}  // namespace softgpu::io

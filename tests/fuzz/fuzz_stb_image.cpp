// Fuzzes the stb_image family (PNG, JPEG, TGA, BMP, Radiance HDR) through decodeImage: any
// input must give an Image or an IoError, never a crash, a hang or a sanitizer report.
#include <cstddef>
#include <cstdint>
#include <span>

#include "softgpu/io/image_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span bytes(reinterpret_cast<const std::byte*>(data), size);
  // OpenEXR input belongs to fuzz_exr.
  if (size >= 4 && data[0] == 0x76 && data[1] == 0x2f && data[2] == 0x31 && data[3] == 0x01) return -1;
  try {
    // A small byte limit keeps each run within libFuzzer's memory limit; the bound itself is
    // what the tests check.
    (void)softgpu::decodeImage(bytes, "fuzz-input", {.srgb = size % 2 == 1, .maxBytes = std::size_t{4} << 20});
  } catch (const softgpu::IoError&) {
  }
  return 0;
}

// Fuzzes the OpenEXR reader through decodeImage: any input must give an Image or an IoError.
#include <cstddef>
#include <cstdint>
#include <span>

#include "softgpu/io/image_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // Only OpenEXR input (its magic number): the other formats belong to fuzz_stb_image.
  if (size < 4 || data[0] != 0x76 || data[1] != 0x2f || data[2] != 0x31 || data[3] != 0x01) return -1;
  const std::span bytes(reinterpret_cast<const std::byte*>(data), size);
  try {
    (void)softgpu::decodeImage(bytes, "fuzz-input.exr", {.maxBytes = std::size_t{4} << 20});
  } catch (const softgpu::IoError&) {
  }
  return 0;
}

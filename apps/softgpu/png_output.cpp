// PNG encoding through stb_image_write's callback interface, which writes into our buffer.
#include "png_output.hpp"

#include <stb/stb_image_write.h>

#include <cstdint>
#include <stdexcept>

namespace softgpu::cli {
namespace {

void appendBytes(void* context, void* data, int size) {
  auto& out = *static_cast<std::vector<std::byte>*>(context);
  const auto* bytes = static_cast<const std::byte*>(data);
  out.insert(out.end(), bytes, bytes + size);
}

}  // namespace

std::vector<std::byte> encodePngRgb(const Image& color) {
  const std::vector<std::uint8_t> rgba = color.readRGBA8();
  const std::size_t pixels = static_cast<std::size_t>(color.width()) * color.height();
  // stb_image_write reads `comp` consecutive bytes per pixel, so alpha has to go before encoding.
  std::vector<std::uint8_t> rgb(pixels * 3);
  for (std::size_t i = 0; i < pixels; ++i)
    for (int c = 0; c < 3; ++c) rgb[i * 3 + c] = rgba[i * 4 + c];
  std::vector<std::byte> png;
  if (stbi_write_png_to_func(appendBytes, &png, color.width(), color.height(), 3, rgb.data(), color.width() * 3) == 0)
    throw std::runtime_error("PNG encoding failed (" + std::to_string(color.width()) + "x" +
                             std::to_string(color.height()) + ")");
  return png;
}

}  // namespace softgpu::cli

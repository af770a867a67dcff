// Texture files for `softgpu render --texture` (see texture_source.hpp), read with the
// library's image-file loader (softgpu/io/image_file.hpp).
#include "texture_source.hpp"

#include <array>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include "softgpu/io/image_file.hpp"

namespace softgpu::cli {

namespace {
constexpr std::array<Choice<TextureFilterName>, 4> kFilterChoices{{{"nearest", TextureFilterName::Nearest},
                                                                   {"linear", TextureFilterName::Linear},
                                                                   {"trilinear", TextureFilterName::Trilinear},
                                                                   {"aniso16", TextureFilterName::Aniso16}}};
constexpr std::array<Choice<AddressMode>, 3> kWrapChoices{{{"repeat", AddressMode::Repeat},
                                                           {"clamp", AddressMode::ClampToEdge},
                                                           {"mirror", AddressMode::MirroredRepeat}}};
}  // namespace

std::span<const Choice<TextureFilterName>> textureFilterChoices() { return kFilterChoices; }
std::span<const Choice<AddressMode>> textureWrapChoices() { return kWrapChoices; }

SamplerState textureSampler(TextureFilterName filter, AddressMode wrap) {
  switch (filter) {
    case TextureFilterName::Nearest: return SamplerState::preset(Filter::Nearest, false, 1.0f, wrap);
    case TextureFilterName::Linear: return SamplerState::preset(Filter::Linear, false, 1.0f, wrap);
    case TextureFilterName::Trilinear: return SamplerState::preset(Filter::Linear, true, 1.0f, wrap);
    case TextureFilterName::Aniso16: return SamplerState::preset(Filter::Linear, true, 16.0f, wrap);
  }
  return SamplerState::preset(Filter::Linear, true, 1.0f, wrap);
}

std::shared_ptr<const Texture> loadTextureFile(const std::string& path) {
  // RGBA8_UNORM without sRGB decoding, as lpref uploads it (16-bit and float files: RGBA32F).
  const Image image = loadImage(path);
  const std::size_t row = static_cast<std::size_t>(image.width()) * image.texelSize();
  std::vector<std::byte> flipped(row * image.height());
  for (int y = 0; y < image.height(); ++y)  // image row 0 = top; texture row 0 = t = 0 = OBJ v = 0 = bottom
    std::memcpy(flipped.data() + row * y, image.texel(0, image.height() - 1 - y), row);
  auto texture = std::make_shared<Texture>(TextureDesc{.type = TextureType::Tex2D, .format = image.format(),
                                                       .width = image.width(), .height = image.height(), .levels = 0});
  texture->upload(0, 0, flipped);
  texture->generateMipmaps();
  return texture;
}

}  // namespace softgpu::cli

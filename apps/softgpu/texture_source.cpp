// Texture files for `softgpu render --texture` (see texture_source.hpp). The file is decoded
// by stb_image here, behind loadTextureFile, until the library's own image-file loader is
// available to the CLI.
#include "texture_source.hpp"

#include <stb/stb_image.h>

#include <array>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <vector>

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
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw std::runtime_error("cannot load texture " + path + ": no such file");
  int width = 0, height = 0, channels = 0;
  // Refuse what a header claims beyond the texture limits before decoding it.
  if (!stbi_info(path.c_str(), &width, &height, &channels))
    throw std::runtime_error("cannot load texture " + path + ": " + stbi_failure_reason());
  if (width < 1 || height < 1 || width > Texture::kMaxDimension || height > Texture::kMaxDimension)
    throw std::runtime_error("cannot load texture " + path + ": size " + std::to_string(width) + "x" +
                             std::to_string(height) + " is outside 1.." + std::to_string(Texture::kMaxDimension));
  stbi_uc* pixels = stbi_load(path.c_str(), &width, &height, &channels, 4);
  if (!pixels) throw std::runtime_error("cannot load texture " + path + ": " + stbi_failure_reason());
  const std::size_t row = static_cast<std::size_t>(width) * 4;
  std::vector<std::byte> flipped(row * height);
  for (int y = 0; y < height; ++y)  // image row 0 = top; texture row 0 = t = 0 = OBJ v = 0 = bottom
    std::memcpy(flipped.data() + row * y, pixels + row * (height - 1 - y), row);
  stbi_image_free(pixels);
  auto texture = std::make_shared<Texture>(
      TextureDesc{.type = TextureType::Tex2D, .format = Format::RGBA8_UNORM, .width = width, .height = height, .levels = 0});
  texture->upload(0, 0, flipped);
  texture->generateMipmaps();
  return texture;
}

}  // namespace softgpu::cli

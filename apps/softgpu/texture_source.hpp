// --texture FILE -> a mipmapped RGBA8 texture for MeshRenderer, and the --filter / --wrap
// names -> a sampler, with the semantics of the llvmpipe reference (lpref): the image's rows
// flipped so that OBJ v = 0 is its bottom row, RGBA8 UNORM (no sRGB decode), the full mip chain.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "cli_parsing.hpp"
#include "softgpu/sampler.hpp"
#include "softgpu/texture.hpp"

namespace softgpu::cli {

/// The --filter names: nearest (no mips), linear (no mips), trilinear, aniso16 (trilinear with
/// 16x anisotropy), as lpref maps them to GL's filters.
enum class TextureFilterName { Nearest, Linear, Trilinear, Aniso16 };
std::span<const Choice<TextureFilterName>> textureFilterChoices();
/// The --wrap names: repeat, clamp (to edge), mirror (mirrored repeat).
std::span<const Choice<AddressMode>> textureWrapChoices();

SamplerState textureSampler(TextureFilterName filter, AddressMode wrap);

/// Loads an image file (anything stb_image reads: PNG, JPEG, TGA, BMP, ...) as RGBA8 and makes
/// the texture. Throws std::runtime_error naming the file for a file that cannot be read.
std::shared_ptr<const Texture> loadTextureFile(const std::string& path);

}  // namespace softgpu::cli

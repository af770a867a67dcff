// Samplers: how a texture is filtered and addressed, the fields of Vulkan's
// VkSamplerCreateInfo. A Sampler is a validated SamplerState; a SampledTexture binds one to a
// texture, as a combined image sampler (GLSL sampler2D, ...) that shaders take as a uniform.
#pragma once

#include <cstdint>

#include "softgpu/pipeline_state.hpp"
#include "softgpu/texture.hpp"

namespace softgpu {

enum class Filter : std::uint8_t { Nearest, Linear };
enum class MipmapMode : std::uint8_t { Nearest, Linear };
enum class AddressMode : std::uint8_t { Repeat, MirroredRepeat, ClampToEdge, ClampToBorder, MirrorClampToEdge };
/// Border colors of ClampToBorder. The Int variants give the same 0 / 1 values (the texture
/// formats here are all read as float).
enum class BorderColor : std::uint8_t {
  FloatTransparentBlack, IntTransparentBlack, FloatOpaqueBlack, IntOpaqueBlack, FloatOpaqueWhite, IntOpaqueWhite
};

struct SamplerState {
  Filter magFilter = Filter::Linear;
  Filter minFilter = Filter::Linear;
  MipmapMode mipmapMode = MipmapMode::Linear;
  AddressMode addressModeU = AddressMode::Repeat;
  AddressMode addressModeV = AddressMode::Repeat;
  AddressMode addressModeW = AddressMode::Repeat;
  float mipLodBias = 0.0f;
  /// Anisotropic filtering (Vulkan "Texel Anisotropic Filtering"): up to maxAnisotropy
  /// (1..16) probes along the footprint's major axis.
  bool anisotropyEnable = false;
  float maxAnisotropy = 1.0f;
  /// Depth comparison (shadow) sampling: each texel becomes 1 when `reference compareOp
  /// texel` holds, else 0, before filtering (so Linear gives 2x2 percentage-closer filtering).
  bool compareEnable = false;
  CompareOp compareOp = CompareOp::Never;
  float minLod = 0.0f;
  /// Vulkan's VK_LOD_CLAMP_NONE is 1000.
  float maxLod = 1000.0f;
  BorderColor borderColor = BorderColor::FloatTransparentBlack;
  /// Texel coordinates instead of [0, 1]; Vulkan's restrictions apply: minFilter ==
  /// magFilter, mipmapMode Nearest, minLod == maxLod == 0, U and V ClampToEdge or
  /// ClampToBorder, no anisotropy, no comparison; 1D or 2D textures without layers only, read
  /// with textureLod (lod 0) or texelFetch-like calls, no offsets.
  bool unnormalizedCoordinates = false;

  /// The sampler of the CLI's `--filter` names: nearest (no mips), linear (no mips),
  /// trilinear, aniso16 (trilinear and 16x anisotropy), with one address mode for U, V, W.
  static SamplerState preset(Filter filter, bool mipmaps, float anisotropy, AddressMode wrap);
};

/// A validated SamplerState: the constructor throws ApiError for bad enum values, a LOD
/// range with minLod > maxLod, maxAnisotropy outside 1..16, or a break of the unnormalized
/// coordinate rules.
class Sampler {
 public:
  static constexpr float kMaxAnisotropy = 16.0f;

  Sampler() = default;
  explicit Sampler(const SamplerState& state);
  const SamplerState& state() const { return state_; }

 private:
  SamplerState state_;
};

/// A texture with a sampler: what texture(), textureLod(), ... read. The texture must outlive
/// every draw that uses it (as a Vulkan image view must). Throws ApiError when the pair is not
/// allowed (comparison on a non-depth texture, unnormalized coordinates on a mipmapped, array,
/// 3D or cube texture).
class SampledTexture {
 public:
  SampledTexture() = default;
  SampledTexture(const Texture& texture, const Sampler& sampler);

  const Texture* texture() const { return texture_; }
  const SamplerState& sampler() const { return sampler_.state(); }
  bool valid() const { return texture_ != nullptr; }

 private:
  const Texture* texture_ = nullptr;
  Sampler sampler_;
};

}  // namespace softgpu

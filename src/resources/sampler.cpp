// Sampler validation (the valid-usage rules of VkSamplerCreateInfo that apply here) and the
// texture/sampler pairing rules of SampledTexture.
#include "softgpu/sampler.hpp"

#include <cmath>
#include <string>

#include "softgpu/error.hpp"

namespace softgpu {

namespace {

template <class E> void checkEnum(E value, E last, const char* field) {
  if (static_cast<unsigned>(value) > static_cast<unsigned>(last))
    throw ApiError(std::string("Sampler: unknown ") + field + " " + std::to_string(static_cast<unsigned>(value)));
}

bool isClampMode(AddressMode m) { return m == AddressMode::ClampToEdge || m == AddressMode::ClampToBorder; }

}  // namespace

SamplerState SamplerState::preset(Filter filter, bool mipmaps, float anisotropy, AddressMode wrap) {
  SamplerState s;
  s.magFilter = s.minFilter = filter;
  s.mipmapMode = mipmaps ? MipmapMode::Linear : MipmapMode::Nearest;
  // Without mipmaps only the base level is read (GL's non-mipmapped minification filters).
  s.maxLod = mipmaps ? 1000.0f : 0.0f;
  s.addressModeU = s.addressModeV = s.addressModeW = wrap;
  s.anisotropyEnable = anisotropy > 1.0f;
  s.maxAnisotropy = s.anisotropyEnable ? anisotropy : 1.0f;
  return s;
}

Sampler::Sampler(const SamplerState& s) : state_(s) {
  checkEnum(s.magFilter, Filter::Linear, "magFilter");
  checkEnum(s.minFilter, Filter::Linear, "minFilter");
  checkEnum(s.mipmapMode, MipmapMode::Linear, "mipmapMode");
  checkEnum(s.addressModeU, AddressMode::MirrorClampToEdge, "addressModeU");
  checkEnum(s.addressModeV, AddressMode::MirrorClampToEdge, "addressModeV");
  checkEnum(s.addressModeW, AddressMode::MirrorClampToEdge, "addressModeW");
  checkEnum(s.compareOp, CompareOp::Always, "compareOp");
  checkEnum(s.borderColor, BorderColor::IntOpaqueWhite, "borderColor");
  if (!std::isfinite(s.mipLodBias) || !std::isfinite(s.minLod) || std::isnan(s.maxLod))
    throw ApiError("Sampler: mipLodBias, minLod and maxLod must be numbers");
  if (s.minLod > s.maxLod)
    throw ApiError("Sampler: minLod " + std::to_string(s.minLod) + " is greater than maxLod " + std::to_string(s.maxLod));
  if (s.anisotropyEnable && !(s.maxAnisotropy >= 1.0f && s.maxAnisotropy <= kMaxAnisotropy))
    throw ApiError("Sampler: maxAnisotropy " + std::to_string(s.maxAnisotropy) + " is outside 1..16");
  if (!s.anisotropyEnable) state_.maxAnisotropy = 1.0f;
  if (s.unnormalizedCoordinates) {
    // Vulkan VkSamplerCreateInfo, unnormalizedCoordinates valid usage.
    if (s.minFilter != s.magFilter) throw ApiError("Sampler: unnormalizedCoordinates needs minFilter == magFilter");
    if (s.mipmapMode != MipmapMode::Nearest) throw ApiError("Sampler: unnormalizedCoordinates needs mipmapMode Nearest");
    if (s.minLod != 0.0f || s.maxLod != 0.0f) throw ApiError("Sampler: unnormalizedCoordinates needs minLod = maxLod = 0");
    if (!isClampMode(s.addressModeU) || !isClampMode(s.addressModeV))
      throw ApiError("Sampler: unnormalizedCoordinates needs addressModeU/V ClampToEdge or ClampToBorder");
    if (s.anisotropyEnable) throw ApiError("Sampler: unnormalizedCoordinates excludes anisotropy");
    if (s.compareEnable) throw ApiError("Sampler: unnormalizedCoordinates excludes compareEnable");
  }
}

SampledTexture::SampledTexture(const Texture& texture, const Sampler& sampler) : texture_(&texture), sampler_(sampler) {
  if (texture.levels() < 1 || texture.desc().width < 1) throw ApiError("SampledTexture: empty texture");
  const SamplerState& s = sampler.state();
  if (s.compareEnable && !isDepthFormat(texture.format()))
    throw ApiError("SampledTexture: a comparison sampler needs a depth format, not " +
                   std::string(formatName(texture.format())));
  if (s.unnormalizedCoordinates) {
    const TextureType t = texture.type();
    if (t != TextureType::Tex1D && t != TextureType::Tex2D)
      throw ApiError("SampledTexture: unnormalized coordinates need a 1D or 2D texture");
    if (texture.levels() != 1) throw ApiError("SampledTexture: unnormalized coordinates need a single mip level");
  }
}

}  // namespace softgpu

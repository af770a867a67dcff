// The llvmpipe oracle for texturing: draws triangles given in clip space with one vec2
// texture coordinate per vertex through Mesa's llvmpipe (OSMesa), the fragment color being
// texture(tex, uv) of an RGBA8 texture with a full glGenerateMipmap chain and the GL sampler
// state that lpref's --filter / --wrap names choose. Returns RGBA8 with row 0 = top. The
// textured differential tests compare softgpu's sampler with it (mean absolute difference).
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace softgpu::oracle {

struct TexturedVertex {
  std::array<float, 4> clipPosition;  ///< softgpu's clip space (NDC +y up), z in [0, w]
  std::array<float, 2> uv;
};

enum class GlFilter { Nearest, Linear, Trilinear, Aniso16 };
enum class GlWrap { Repeat, Clamp, Mirror };

struct TextureImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;  ///< row 0 = t = 0 (GL's first row)
};

class LlvmpipeTextureReference {
 public:
  LlvmpipeTextureReference();
  ~LlvmpipeTextureReference();
  LlvmpipeTextureReference(const LlvmpipeTextureReference&) = delete;
  LlvmpipeTextureReference& operator=(const LlvmpipeTextureReference&) = delete;

  /// Throws OracleUnavailable (llvmpipe_reference.hpp) without OSMesa, std::runtime_error on
  /// a GL error. No depth test, no culling, no blending, single sample.
  std::vector<std::uint8_t> render(const std::vector<TexturedVertex>& vertices, const std::vector<std::uint32_t>& indices,
                                   int width, int height, const TextureImage& texture, GlFilter filter, GlWrap wrap);

  /// GL_TEXTURE_MAX_ANISOTROPY as read back after an aniso16 render (0 before one).
  float maxAnisotropyReadBack() const { return maxAnisotropy_; }

 private:
  struct Context;
  std::unique_ptr<Context> context_;
  float maxAnisotropy_ = 0.0f;
};

}  // namespace softgpu::oracle

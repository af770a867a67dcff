// Image-based lighting: an environment (an equirectangular HDR image, a uniform color or the
// built-in procedural sky) turned at load time into what the split-sum approximation needs:
//   - a prefiltered specular cube (RGBA32F): level k holds the environment convolved with the
//     GGX lobe of roughness k / (levels - 1), by importance sampling (filtered: each sample
//     reads a mip of the source cube matched to its solid angle);
//   - diffuse irradiance as 9 spherical-harmonic coefficients (Ramamoorthi & Hanrahan 2001);
//   - the BRDF lookup table: a 2D RGBA32F texture over (n.v, roughness) holding the scale A (x)
//     and bias B (y) with which f0 A + B is the directional albedo of the specular lobe.
// Then, in a fragment shader, shadeImageBasedLighting() lights a PbrSurface with them.
//
// Directions: the environment's own space is y up; an equirectangular image has its top row
// at +y and its center column at -z, longitude growing towards +x (u = 0.5 + atan2(x, -z) / 2 pi,
// v = acos(y) / pi). ImageBasedLighting::toEnvironment rotates shading-space directions into it.
// Where it sits: built once per environment (render/environment.cpp, on worker threads, the
// result independent of their number), read by shaders such as render/pbr_shader.hpp.
#pragma once

#include <array>
#include <filesystem>
#include <memory>

#include "softgpu/image.hpp"
#include "softgpu/math.hpp"
#include "softgpu/render/pbr.hpp"
#include "softgpu/sampler.hpp"
#include "softgpu/texture.hpp"
#include "softgpu/texture_functions.hpp"

namespace softgpu::render {

/// The shader-side view of an Environment: a uniform (copyable, no heap). The textures belong
/// to the Environment, which must outlive the draws that use this.
struct ImageBasedLighting {
  SampledTexture specular;  ///< prefiltered cube, trilinear, clamp to edge
  SampledTexture brdfLut;   ///< x = scale A, y = bias B over (u = n.v, v = roughness)
  /// E(n) / pi (the diffuse radiance of a white Lambertian surface) = sum of sh[i] * basis_i(n),
  /// basis = (1, y, z, x, xy, yz, 3z^2 - 1, xz, x^2 - y^2) (normalization and the cosine
  /// convolution folded into the coefficients).
  std::array<vec3, 9> irradianceSh{};
  float maxLod = 0.0f;     ///< specular levels - 1: roughness r reads level r * maxLod
  float intensity = 1.0f;  ///< scales all image-based light
  mat3 toEnvironment;      ///< shading-space direction -> environment direction (a rotation)

  bool valid() const { return specular.valid() && brdfLut.valid(); }
};

/// The 9 basis functions of irradianceSh at unit direction d.
template <class F> std::array<F, 9> shBasis(const vec3T<F>& d) {
  return {F(1.0f), d.y, d.z, d.x, d.x * d.y, d.y * d.z, F(3.0f) * d.z * d.z - F(1.0f), d.x * d.z,
          d.x * d.x - d.y * d.y};
}

/// E(n) / pi for unit shading-space normal n (clamped at 0: the 9-term fit rings slightly
/// negative opposite a bright sun).
template <class F> vec3T<F> diffuseIrradiance(const ImageBasedLighting& ibl, const vec3T<F>& n) {
  const std::array<F, 9> b = shBasis(mat3T<F>(ibl.toEnvironment) * n);
  vec3T<F> e(F(0.0f));
  for (int i = 0; i < 9; ++i) e += vec3T<F>(ibl.irradianceSh[i]) * b[i];
  return max(e, vec3T<F>(F(0.0f)));
}

/// Prefiltered radiance around shading-space direction r for a roughness.
template <class F> vec3T<F> prefilteredRadiance(const ImageBasedLighting& ibl, const vec3T<F>& r, const F& roughness) {
  const vec3T<F> d = mat3T<F>(ibl.toEnvironment) * r;
  return textureLod(ibl.specular, d, saturate(roughness) * F(ibl.maxLod)).xyz();
}

/// The split-sum scale (x) and bias (y) at (n.v, roughness).
template <class F> vec2T<F> brdfScaleBias(const ImageBasedLighting& ibl, const F& nDotV, const F& roughness) {
  return textureLod(ibl.brdfLut, vec2T<F>(nDotV, saturate(roughness)), F(0.0f)).xy();
}

/// Image-based light leaving the surface towards the eye, times occlusion and intensity:
/// specular = prefiltered(reflect(-v, n), roughness) (f0 A + B), diffuse = c_diff (1 - (f0 A + B))
/// E(n) / pi. The diffuse weight is the IBL form of the BRDF's (1 - F): the light the specular
/// lobe reflects on average is not also diffused, so a white dielectric under a uniform white
/// environment reflects exactly the environment (the white furnace).
template <class F> vec3T<F> shadeImageBasedLighting(const ImageBasedLighting& ibl, const PbrSurface<F>& s) {
  const F nDotV = clamp(dot(s.normal, s.view), F(kMinCosine), F(1.0f));
  const vec3T<F> r = s.normal * (F(2.0f) * nDotV) - s.view;
  const vec2T<F> ab = brdfScaleBias(ibl, nDotV, s.roughness);
  const vec3T<F> specularWeight = specularF0(s) * ab.x + vec3T<F>(ab.y);
  const vec3T<F> specular = prefilteredRadiance(ibl, r, s.roughness) * specularWeight;
  const vec3T<F> diffuse = diffuseColor(s) * (vec3T<F>(F(1.0f)) - specularWeight) * diffuseIrradiance(ibl, s.normal);
  return (specular + diffuse) * (s.occlusion * F(ibl.intensity));
}

/// Radiance of the environment seen along shading-space direction d (a sky box), at a
/// prefiltered level (0 = sharp; a higher lod blurs it, e.g. behind a scene).
template <class F> vec3T<F> environmentRadiance(const ImageBasedLighting& ibl, const vec3T<F>& d, const F& lod) {
  return textureLod(ibl.specular, mat3T<F>(ibl.toEnvironment) * d, lod).xyz() * F(ibl.intensity);
}

/// How much work building an environment does (load time against quality; docs/pbr.md has
/// measurements).
struct EnvironmentOptions {
  /// Face size of the prefiltered cube's level 0 (roughness 0), a power of two in [8, 2048].
  int specularSize = 128;
  /// Levels of the prefiltered cube, in [2, log2(specularSize) + 1]; level k has roughness
  /// k / (levels - 1). The default 5 ends at 8 x 8 faces for roughness 1.
  int specularLevels = 5;
  /// GGX importance samples per texel of levels 1.. (Hammersley points), in [1, 65536].
  int specularSamples = 64;
  /// BRDF table size (lutSize^2 entries) and samples per entry (with 1024 the entries are
  /// within 5e-3 of the integral for n.v >= 0.3; towards grazing views the error grows, about
  /// 1e-2 at n.v = 0.14).
  int lutSize = 32;
  int lutSamples = 1024;
  /// Worker threads for the prefiltering; 0 = std::thread::hardware_concurrency(). The result
  /// does not depend on it (every texel is computed alone).
  int threads = 0;
};

/// A prefiltered environment: the textures and coefficients behind ImageBasedLighting.
/// Copies share the (immutable) textures.
class Environment {
 public:
  /// An equirectangular image file (Radiance .hdr or OpenEXR; 8-bit files are read as sRGB).
  /// Throws IoError for a missing, unreadable or malformed file (softgpu/io/image_file.hpp) and
  /// for an image smaller than 2 x 1 texels; ApiError for bad options. Non-finite and
  /// negative texels are read as 0.
  static Environment fromFile(const std::filesystem::path& path, const EnvironmentOptions& options = {});
  /// An equirectangular image in memory (any float or UNORM color format, linear RGB).
  static Environment fromEquirectangular(const Image& image, const EnvironmentOptions& options = {});
  /// The built-in procedural sky: a blue gradient from a pale horizon to the zenith, a warm
  /// sun near (0.45, 0.6, 0.65) with a soft glow, and a darker ground below the horizon. A white
  /// surface facing up gets E / pi of about (0.65, 0.8, 1.15).
  static Environment defaultSky(const EnvironmentOptions& options = {});
  /// The same radiance from every direction (the white furnace test).
  static Environment uniform(const vec3& radiance, const EnvironmentOptions& options = {});

  /// The shader uniform for this environment.
  ImageBasedLighting lighting(float intensity = 1.0f, const mat3& toEnvironment = mat3()) const;

  const Texture& specularCube() const { return *specular_; }
  const Texture& brdfLut() const { return *lut_; }
  const std::array<vec3, 9>& irradianceSh() const { return sh_; }

 private:
  friend struct EnvironmentBuilder;
  Environment() = default;
  std::shared_ptr<const Texture> specular_, lut_;
  std::array<vec3, 9> sh_{};
};

/// The BRDF table alone: lutSize^2 texels, texel (i, j) at n.v = (i + 0.5) / size, roughness
/// = (j + 0.5) / size, holding (A, B, 0, 1) integrated with `samples` Hammersley GGX samples.
/// Environments built in one process share the table of each (size, samples).
Texture makeBrdfLut(int size, int samples);
/// The same, on `threads` threads (the result does not depend on their number).
Texture makeBrdfLut(int size, int samples, int threads);

}  // namespace softgpu::render

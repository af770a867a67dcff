// The texture functions of GLSL for shaders, generic over the lane type F (float for one
// fragment, Lanes for a batch of 2x2 quads): texture, textureLod, textureGrad,
// textureOffset, texelFetch, textureSize, textureQueryLod, textureGather, and the
// comparison (shadow) forms textureCompare / textureLodCompare / textureGatherCompare.
//
// The coordinate P has as many components as the texture type needs (GLSL's rules): 1D u;
// 1D array (u, layer); 2D (u, v); 2D array (u, v, layer); 3D (u, v, w); cube a direction
// (x, y, z); cube array (x, y, z, cube). Missing components read as 0. Implicit LOD (texture,
// textureOffset) uses the coarse derivatives of P within each 2x2 quad; with F = float there
// is no quad, the derivatives are 0 and the base level is read (after minLod and bias). An
// unbound (default-constructed) SampledTexture reads 0 from every function.
#pragma once

#include <cstdint>

#include "softgpu/detail/texture_sampling.hpp"
#include "softgpu/sampler.hpp"

namespace softgpu {

template <class F> concept LaneType = std::is_same_v<F, float> || kIsLanes<F>;

namespace detail {
template <class F> vec4T<F> widen(const F& p) { return {p, F(0.0f), F(0.0f), F(0.0f)}; }
template <class F> vec4T<F> widen(const vec2T<F>& p) { return {p.x, p.y, F(0.0f), F(0.0f)}; }
template <class F> vec4T<F> widen(const vec3T<F>& p) { return {p.x, p.y, p.z, F(0.0f)}; }
template <class F> vec4T<F> widen(const vec4T<F>& p) { return p; }

template <class P> struct CoordLane { using type = P; };
template <class F> struct CoordLane<vec2T<F>> { using type = F; };
template <class F> struct CoordLane<vec3T<F>> { using type = F; };
template <class F> struct CoordLane<vec4T<F>> { using type = F; };
}  // namespace detail

/// The lane type of a coordinate (F itself, or the component type of a vector).
template <class P> using CoordLaneT = typename detail::CoordLane<P>::type;
/// A texture coordinate: F, vec2T<F>, vec3T<F> or vec4T<F> of a lane type F.
template <class P> concept TextureCoord = LaneType<CoordLaneT<P>>;

/// GLSL texture(sampler, P [, bias]): implicit LOD from the quad's derivatives.
template <TextureCoord P>
vec4T<CoordLaneT<P>> texture(const SampledTexture& s, const P& p, const CoordLaneT<P>& bias = CoordLaneT<P>(0.0f)) {
  using F = CoordLaneT<P>;
  const vec4T<F> q = detail::widen(p);
  return detail::sample(s, detail::makeRequest<F>(s, q, detail::LodSource::Implicit, bias, {}, {}));
}

/// GLSL textureLod(sampler, P, lod): an explicit level of detail (sampler bias still adds).
template <TextureCoord P> vec4T<CoordLaneT<P>> textureLod(const SampledTexture& s, const P& p, const CoordLaneT<P>& lod) {
  using F = CoordLaneT<P>;
  return detail::sample(s, detail::makeRequest<F>(s, detail::widen(p), detail::LodSource::Explicit, lod, {}, {}));
}

/// GLSL textureGrad(sampler, P, dPdx, dPdy): LOD (and anisotropy) from given derivatives.
/// For cube maps the derivatives are of the direction.
template <TextureCoord P> vec4T<CoordLaneT<P>> textureGrad(const SampledTexture& s, const P& p, const P& dPdx, const P& dPdy) {
  using F = CoordLaneT<P>;
  return detail::sample(s, detail::makeRequest<F>(s, detail::widen(p), detail::LodSource::Gradient, F(0.0f),
                                                  detail::widen(dPdx), detail::widen(dPdy)));
}

/// GLSL textureOffset(sampler, P, offset [, bias]): texel offset on every level (not cube).
template <TextureCoord P>
vec4T<CoordLaneT<P>> textureOffset(const SampledTexture& s, const P& p, TexelOffset offset,
                                   const CoordLaneT<P>& bias = CoordLaneT<P>(0.0f)) {
  using F = CoordLaneT<P>;
  detail::SampleRequest<F> r = detail::makeRequest<F>(s, detail::widen(p), detail::LodSource::Implicit, bias, {}, {});
  r.offset = offset;
  return detail::sample(s, r);
}

/// GLSL textureLodOffset(sampler, P, lod, offset).
template <TextureCoord P>
vec4T<CoordLaneT<P>> textureLodOffset(const SampledTexture& s, const P& p, const CoordLaneT<P>& lod, TexelOffset offset) {
  using F = CoordLaneT<P>;
  detail::SampleRequest<F> r = detail::makeRequest<F>(s, detail::widen(p), detail::LodSource::Explicit, lod, {}, {});
  r.offset = offset;
  return detail::sample(s, r);
}

/// Comparison sampling (GLSL texture on a sampler*Shadow): the fraction of the filter's
/// texels for which `reference compareOp texel` holds; with a Linear filter the 2x2 bilinear
/// weights of the passing texels (percentage-closer filtering).
template <TextureCoord P>
CoordLaneT<P> textureCompare(const SampledTexture& s, const P& p, const CoordLaneT<P>& reference,
                             const CoordLaneT<P>& bias = CoordLaneT<P>(0.0f)) {
  using F = CoordLaneT<P>;
  detail::SampleRequest<F> r = detail::makeRequest<F>(s, detail::widen(p), detail::LodSource::Implicit, bias, {}, {});
  r.compare = s.sampler().compareEnable;
  r.reference = reference;
  return detail::sample(s, r).x;
}

template <TextureCoord P>
CoordLaneT<P> textureLodCompare(const SampledTexture& s, const P& p, const CoordLaneT<P>& reference,
                                const CoordLaneT<P>& lod) {
  using F = CoordLaneT<P>;
  detail::SampleRequest<F> r = detail::makeRequest<F>(s, detail::widen(p), detail::LodSource::Explicit, lod, {}, {});
  r.compare = s.sampler().compareEnable;
  r.reference = reference;
  return detail::sample(s, r).x;
}

/// Integer texel coordinates of texelFetch: x, y, and z = 3D slice or array layer (cube: face
/// + 6 * cube), one int32 per lane.
template <class F> struct TexelCoord {
  detail::IntT<F> x{0}, y{0}, z{0};
};

/// GLSL texelFetch(sampler, P, lod): the texel itself, no filtering or sampler. Coordinates
/// or a level out of range read (0, 0, 0, 0), as Vulkan's robust image access gives.
template <LaneType F> vec4T<F> texelFetch(const SampledTexture& s, const TexelCoord<F>& p, const detail::IntT<F>& lod) {
  using I = detail::IntT<F>;
  if (!s.valid()) return vec4T<F>{F(0.0f)};
  const Texture& tex = *s.texture();
  const TextureLevelTable& table = tex.levelTable();
  const auto inRange = [&](int i) {
    const int l = detail::laneOf(lod, i);
    if (l < 0 || l >= tex.levels()) return false;
    const int slices = tex.type() == TextureType::Tex3D ? table.depth[l] : tex.layers();
    const int x = detail::laneOf(p.x, i), y = detail::laneOf(p.y, i), z = detail::laneOf(p.z, i);
    return x >= 0 && y >= 0 && z >= 0 && x < table.width[l] && y < table.height[l] && z < slices;
  };
  const I ok = detail::generate<I>([&](int i) { return inRange(i) ? 1 : 0; });
  const auto safe = [&](const I& v) { return v * ok; };  // out-of-range lanes read texel 0 of level 0
  const I level = safe(lod);
  const detail::LevelLanes<F> l = detail::gatherLevel<F>(table, level);
  const I offset = detail::texelByteOffset(l, tex.tiled(), static_cast<int>(bytesPerTexel(tex.format())), safe(p.x),
                                           safe(p.y), safe(p.z));
  const vec4T<F> t = detail::loadTexels<F>(tex.format(), tex.data(), offset);
  const F keep = detail::toFloat<F>(ok);
  return {t.x * keep, t.y * keep, t.z * keep, t.w * keep};
}

/// GLSL textureSize(sampler, lod): width, height and depth or layer count as GLSL returns
/// them per type (1D array: (w, layers); cube array: (w, h, cubes)); unused components are 0,
/// and a level out of range gives all 0.
struct TextureSize {
  int x = 0, y = 0, z = 0;
};
inline TextureSize textureSize(const SampledTexture& s, int lod) {
  if (!s.valid()) return {};
  const Texture& t = *s.texture();
  if (lod < 0 || lod >= t.levels()) return {};
  switch (t.type()) {
    case TextureType::Tex1D: return {t.width(lod), 0, 0};
    case TextureType::Tex1DArray: return {t.width(lod), t.layers(), 0};
    case TextureType::Tex2D:
    case TextureType::Cube: return {t.width(lod), t.height(lod), 0};
    case TextureType::Tex2DArray: return {t.width(lod), t.height(lod), t.layers()};
    case TextureType::Tex3D: return {t.width(lod), t.height(lod), t.depth(lod)};
    case TextureType::CubeArray: return {t.width(lod), t.height(lod), t.layers() / 6};
  }
  return {};
}

/// GLSL textureQueryLod(sampler, P): x = the mip level that would be read (clamped to the
/// sampler's LOD range and the texture's levels; rounded as mipmapMode Nearest rounds), y =
/// the computed LOD relative to the base level (with biases, before the clamps).
template <TextureCoord P> vec2T<CoordLaneT<P>> textureQueryLod(const SampledTexture& s, const P& p) {
  using F = CoordLaneT<P>;
  if (!s.valid()) return vec2T<F>{F(0.0f), F(0.0f)};
  const detail::SampleRequest<F> r =
      detail::makeRequest<F>(s, detail::widen(p), detail::LodSource::Implicit, F(0.0f), {}, {});
  const detail::LodResult<F> lod = detail::computeLod(s.sampler(), *s.texture(), detail::filterDims(s.texture()->type()), r);
  F d = detail::safeClamp(lod.clamped, 0.0f, static_cast<float>(s.texture()->levels() - 1));
  if (s.sampler().mipmapMode == MipmapMode::Nearest)
    d = select(d <= F(0.5f), F(0.0f), detail::ceilLanes(d + F(0.5f)) - F(1.0f));
  return {d, lod.lambda};
}

namespace detail {
/// The 2x2 footprint of a bilinear lookup at the base level: component `component` of texels
/// (i0, j1), (i1, j1), (i1, j0), (i0, j0), or their comparison results.
template <class F>
vec4T<F> gather(const SampledTexture& s, const vec4T<F>& p, int component, TexelOffset offset, bool compare,
                const F& reference) {
  if (!s.valid()) return vec4T<F>{F(0.0f)};
  SampleRequest<F> r = makeRequest<F>(s, p, LodSource::Explicit, F(0.0f), {}, {});
  r.offset = offset;
  r.compare = compare;
  r.reference = reference;
  const Texture& tex = *s.texture();
  const LevelLanes<F> level = gatherLevel<F>(tex.levelTable(), IntT<F>(0));
  const vec3T<F> c = s.sampler().unnormalizedCoordinates
                         ? r.coord
                         : vec3T<F>{r.coord.x * level.width, r.coord.y * level.height, F(0.0f)};
  // Each texel of the footprint alone: a linear filter at the texel's own center reads just it.
  const F u0 = floor(c.x - F(0.5f)) + F(0.5f), v0 = floor(c.y - F(0.5f)) + F(0.5f);
  const Mask<F> nearest(false);
  const auto at = [&](float du, float dv) {
    const vec4T<F> t = filterLevel<F, 2>(s, level, {u0 + F(du), v0 + F(dv), F(0.0f)}, r.layer, nearest, r);
    return t[component];
  };
  return {at(0.0f, 1.0f), at(1.0f, 1.0f), at(1.0f, 0.0f), at(0.0f, 0.0f)};
}
}  // namespace detail

/// GLSL textureGather(sampler, P [, comp]) for 2D, 2D array and cube (the face's footprint).
template <TextureCoord P>
vec4T<CoordLaneT<P>> textureGather(const SampledTexture& s, const P& p, int component = 0, TexelOffset offset = {}) {
  using F = CoordLaneT<P>;
  return detail::gather<F>(s, detail::widen(p), component < 0 || component > 3 ? 0 : component, offset, false, F(0.0f));
}

/// GLSL textureGather(sampler*Shadow, P, refZ): the four comparison results.
template <TextureCoord P>
vec4T<CoordLaneT<P>> textureGatherCompare(const SampledTexture& s, const P& p, const CoordLaneT<P>& reference) {
  using F = CoordLaneT<P>;
  return detail::gather<F>(s, detail::widen(p), 0, {}, s.sampler().compareEnable, reference);
}

}  // namespace softgpu

// The texture sampling kernel behind texture(), textureLod(), textureGrad(), ... generic
// over the lane type F. It follows the Vulkan spec's chapter "Image Operations" step by step:
// cube face selection and derivative transformation, scale factor and level of detail
// (with texel anisotropic filtering), level selection, then per level the wrapping and
// texel filtering (nearest, or linear = 2, 4 or 8 taps), depth comparison before filtering.
#pragma once

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <optional>

#include "softgpu/derivatives.hpp"
#include "softgpu/detail/depth_compare.hpp"
#include "softgpu/detail/texel_fetch.hpp"
#include "softgpu/detail/texel_wrap.hpp"
#include "softgpu/detail/texture_fast_path.hpp"
#include "softgpu/sampler.hpp"

namespace softgpu {

/// A constant texel offset of textureOffset and friends (GLSL's ivec offset), added to the
/// texel coordinates of every level before wrapping.
struct TexelOffset {
  int x = 0, y = 0, z = 0;
};

namespace detail {

enum class LodSource { Implicit, Explicit, Gradient };

/// What one texture call asks for, with coordinates already split by texture type.
template <class F> struct SampleRequest {
  vec3T<F> coord;         ///< u, v, w (normalized, or texels with unnormalizedCoordinates)
  F layer{0.0f};          ///< array layer, cube face (+ 6 * cube) or 0: integer-valued
  vec3T<F> ddx, ddy;      ///< derivatives of coord (Implicit and Gradient)
  LodSource lodSource = LodSource::Implicit;
  F lodOrBias{0.0f};      ///< Explicit: the lod; otherwise the shader's bias
  TexelOffset offset;
  bool compare = false;
  F reference{0.0f};      ///< Dref of comparison sampling
};

inline vec4 borderColorValue(BorderColor c) {
  switch (c) {
    case BorderColor::FloatOpaqueBlack:
    case BorderColor::IntOpaqueBlack: return {0.0f, 0.0f, 0.0f, 1.0f};
    case BorderColor::FloatOpaqueWhite:
    case BorderColor::IntOpaqueWhite: return {1.0f, 1.0f, 1.0f, 1.0f};
    default: return {0.0f, 0.0f, 0.0f, 0.0f};
  }
}

/// Number of coordinate dimensions a texture type filters over.
inline int filterDims(TextureType t) {
  switch (t) {
    case TextureType::Tex1D:
    case TextureType::Tex1DArray: return 1;
    case TextureType::Tex3D: return 3;
    default: return 2;
  }
}

/// Vulkan "Cube Map Face Selection and Transformations": the major axis picks the face
/// (ties go to X, then Y), sc/tc/ma are read off the direction by the face's table row. The
/// same linear map applies to derivative vectors, so it is kept as masks plus `apply`.
template <class F> struct CubeFace {
  Mask<F> isX, isY, positive;
  F face;

  explicit CubeFace(const vec3T<F>& r) {
    const F ax = abs(r.x), ay = abs(r.y), az = abs(r.z);
    isX = ax >= ay && ax >= az;
    isY = !isX && ay >= az;
    const F major = select(isX, r.x, select(isY, r.y, r.z));
    positive = major >= F(0.0f);
    const F base = select(isX, F(0.0f), select(isY, F(2.0f), F(4.0f)));
    face = base + select(positive, F(0.0f), F(1.0f));
  }
  /// (sc, tc, ma) of a vector: +X (-z, -y, x), -X (z, -y, x), +Y (x, z, y), -Y (x, -z, y),
  /// +Z (x, -y, z), -Z (-x, -y, z).
  vec3T<F> apply(const vec3T<F>& r) const {
    const F sc = select(isX, select(positive, -r.z, r.z), select(isY, r.x, select(positive, r.x, -r.x)));
    const F tc = select(isY, select(positive, r.z, -r.z), -r.y);
    const F ma = select(isX, r.x, select(isY, r.y, r.z));
    return {sc, tc, ma};
  }
};

/// Face coordinates s, t of a cube direction and (with derivatives) their derivatives, by
/// the spec's "Cube Map Derivative Transformation": d(s) = 0.5 (d(sc) |ma| - sc d|ma|) / ma^2.
template <class F> [[gnu::noinline]] void cubeToFace(SampleRequest<F>& r, bool derivatives) {
  const CubeFace<F> f(r.coord);
  const vec3T<F> m = f.apply(r.coord);
  const F absMa = abs(m.z);
  const F inv = F(1.0f) / absMa;
  const auto faceDerivative = [&](const vec3T<F>& d) {
    const vec3T<F> dm = f.apply(d);
    const F dAbsMa = select(f.positive, dm.z, -dm.z);
    const F k = F(0.5f) * inv * inv;
    return vec3T<F>{k * (dm.x * absMa - m.x * dAbsMa), k * (dm.y * absMa - m.y * dAbsMa), F(0.0f)};
  };
  if (derivatives) {
    r.ddx = faceDerivative(r.ddx);
    r.ddy = faceDerivative(r.ddy);
  }
  r.coord = {F(0.5f) * (m.x * inv + F(1.0f)), F(0.5f) * (m.y * inv + F(1.0f)), F(0.0f)};
  r.layer = r.layer * F(6.0f) + f.face;
}

/// Vulkan "Scale Factor Operation, Level-of-Detail Operation": λ and, with anisotropy, the
/// probe count and the major axis (Texel Anisotropic Filtering: η = min(ρmax/ρmin,
/// maxAnisotropy), N = ceil(η), λ = log2(ρmax/η)).
template <class F> struct LodResult {
  F lambda;        ///< before the min/max LOD clamp: textureQueryLod reports it
  F clamped;       ///< clamped to [minLod, maxLod]
  F probes{1.0f};  ///< N, 1 without anisotropy
  vec3T<F> major;  ///< derivative along the major axis (normalized units)
  /// Isotropic without bias: floor(λ) from the exponent of ρmax² alone (floor(log2(ρ²) / 2) =
  /// floor(e / 2) for ρ² = 2^e m, m in [1, 2)), so that the level addresses need not wait
  /// for the logarithm; only when every lane's ρmax² is finite.
  std::optional<IntT<F>> floorLambda;
};

/// log2 in SIMD (the library's std::log2 of a Lanes is one call per lane): v = 2^e m with the
/// mantissa m in [sqrt(1/2), sqrt(2)), taken from the bits by one subtraction and shift, and
/// log2(m) = t p(t), t = m - 1, p a polynomial of degree 7 (minimax, fitted by Lawson's
/// algorithm; error below 5e-8, 2e-7 with float rounding) evaluated in Estrin's scheme: no
/// division and a short chain, since the level of detail comes first on a sample's way to its
/// texel reads. Powers of two give their exponent exactly (t = 0). 0 and denormals give -inf,
/// inf and NaN pass through.
template <class F> F log2Lanes(const F& v) {
  using I = IntT<F>;
  constexpr std::int32_t kSqrtHalfBits = 0x3F3504F3;  // sqrt(1/2)
  const I bits = std::bit_cast<I>(v);
  const I e = (bits - kSqrtHalfBits) >> 23;  // arithmetic: exact for every normal v > 0
  const F t = std::bit_cast<F>(bits - (e << 23)) - F(1.0f);
  const F t2 = t * t, t4 = t2 * t2;
  using std::fma;
  const F low = fma(t2, fma(t, F(-0.360087198f), F(0.48093944f)), fma(t, F(-0.721357149f), F(1.44269477f)));
  const F high = fma(t2, fma(t, F(-0.145742708f), F(0.236889667f)), fma(t, F(-0.250069343f), F(0.286707565f)));
  F r = fma(t, fma(t4, high, low), toFloat<F>(e));
  r = select(v >= F(1.17549435e-38f), r, F(-std::numeric_limits<float>::infinity()));
  return select(v < F(std::numeric_limits<float>::infinity()), r, v);  // inf stays inf, NaN stays NaN
}

template <class F>
LodResult<F> computeLod(const SamplerState& s, const Texture& tex, int dims, const SampleRequest<F>& r) {
  LodResult<F> out;
  F bias = F(s.mipLodBias);
  if (r.lodSource == LodSource::Explicit) {
    out.lambda = r.lodOrBias + bias;
  } else {
    bias = bias + r.lodOrBias;
    // Level 0's size from the level table, inline (Texture::width is a call, and these
    // scales come first on the sample's chain from the derivatives to the texel reads).
    const TextureLevelTable& table = tex.levelTable();
    const float w = s.unnormalizedCoordinates ? 1.0f : static_cast<float>(table.width[0]);
    const float h = s.unnormalizedCoordinates ? 1.0f : static_cast<float>(table.height[0]);
    const float d = static_cast<float>(table.depth[0]);
    const auto lengthSquared = [&](const vec3T<F>& g) {
      F sum = g.x * g.x * F(w * w);
      if (dims >= 2) sum = sum + g.y * g.y * F(h * h);
      if (dims >= 3) sum = sum + g.z * g.z * F(d * d);
      return sum;
    };
    const F lengthX = lengthSquared(r.ddx), lengthY = lengthSquared(r.ddy);
    if (s.anisotropyEnable && s.maxAnisotropy > 1.0f) {
      const F rhoX = sqrt(lengthX), rhoY = sqrt(lengthY);
      const F rhoMax = max(rhoX, rhoY), rhoMin = min(rhoX, rhoY);
      const F ratio = select(rhoMin > F(0.0f), rhoMax / rhoMin, F(s.maxAnisotropy));
      F eta = select(rhoMax > F(0.0f), min(ratio, F(s.maxAnisotropy)), F(1.0f));
      eta = select(eta >= F(1.0f), eta, F(1.0f));  // NaN derivatives -> isotropic
      out.probes = ceilLanes(eta);
      const Mask<F> xMajor = rhoX >= rhoY;
      out.major = select(xMajor, r.ddx, r.ddy);
      out.lambda = log2Lanes(rhoMax / eta) + bias;
    } else {
      // Isotropic (η = 1): log2(ρmax) = log2(max(ρx², ρy²)) / 2, without the square root,
      // which sat on the sample's longest chain (derivatives, LOD, level, address, gather).
      const F rhoSquared = max(lengthX, lengthY);
      out.lambda = F(0.5f) * log2Lanes(rhoSquared) + bias;
      if (all(bias == F(0.0f)) && all(rhoSquared < F(std::numeric_limits<float>::infinity()))) {
        out.floorLambda = (((std::bit_cast<IntT<F>>(rhoSquared) >> 23) & 255) - 127) >> 1;
      }
    }
  }
  out.clamped = safeClamp(out.lambda, s.minLod, s.maxLod);
  return out;
}

/// One level filtered at texel-space coordinates (nearest lanes take the texel containing the
/// point, linear lanes the 2^dims taps of the spec's "Texel Filtering").
template <class F, int Dims>
vec4T<F> filterLevel(const SampledTexture& st, const LevelLanes<F>& level, const vec3T<F>& texelCoord,
                     const F& slice, const Mask<F>& linear, const SampleRequest<F>& r) {
  const Texture& tex = *st.texture();
  const SamplerState& s = st.sampler();
  const bool tiled = tex.tiled();
  const int texelSize = static_cast<int>(bytesPerTexel(tex.format()));
  const vec4 borderColor = borderColorValue(s.borderColor);
  const AddressMode modes[3] = {s.addressModeU, s.addressModeV, s.addressModeW};
  const F sizes[3] = {level.width, level.height, level.depth};
  const bool anyLinear = any(linear);
  const bool cube = tex.type() == TextureType::Cube || tex.type() == TextureType::CubeArray;

  F base[3], frac[3];
  for (int k = 0; k < Dims; ++k) {
    // Nearest: i = floor(u); linear: i0 = floor(u - 0.5), weight frac(u - 0.5).
    const F a = select(linear, texelCoord[k] - F(0.5f), texelCoord[k]);
    base[k] = floor(a);
    frac[k] = select(linear, a - base[k], F(0.0f));
  }
  const int offsets[3] = {r.offset.x, r.offset.y, r.offset.z};
  IntT<F> index[3][2];
  Mask<F> border[3][2];
  const int taps = anyLinear ? 2 : 1;
  for (int k = 0; k < Dims; ++k)
    for (int t = 0; t < taps; ++t) {
      border[k][t] = Mask<F>(false);
      // Cube faces clamp to their edges (no seamless filtering across faces).
      const AddressMode mode = cube ? AddressMode::ClampToEdge : modes[k];
      const F i = base[k] + F(static_cast<float>(t + offsets[k]));
      index[k][t] = toInt(wrapTexel(i, sizes[k], mode, border[k][t]));
    }
  const IntT<F> zero(0);
  const IntT<F> layerSlice = toInt(slice);

  const auto tap = [&](int tx, int ty, int tz) {
    const IntT<F>& x = index[0][tx];
    const IntT<F>& y = Dims >= 2 ? index[1][ty] : zero;
    const IntT<F> z = Dims >= 3 ? index[2][tz] : layerSlice;
    Mask<F> outside = border[0][tx];
    if constexpr (Dims >= 2) outside = outside || border[1][ty];
    if constexpr (Dims >= 3) outside = outside || border[2][tz];
    vec4T<F> texel = loadTexels<F>(tex.format(), tex.data(), texelByteOffset(level, tiled, texelSize, x, y, z));
    texel = select(outside, vec4T<F>(vec4T<F>(F(borderColor.x), F(borderColor.y), F(borderColor.z), F(borderColor.w))),
                   texel);
    if (r.compare) {
      // Vulkan "Depth Compare Operation": Dref (clamped to [0, 1] for UNORM depth) op texel.
      const F ref = tex.format() == Format::D16_UNORM ? saturate(r.reference) : r.reference;
      const F passed = select(compareDepth(s.compareOp, ref, texel.x), F(1.0f), F(0.0f));
      texel = {passed, F(0.0f), F(0.0f), F(1.0f)};
    }
    return texel;
  };

  const vec4T<F> first = tap(0, 0, 0);
  if (!anyLinear) return first;
  vec4T<F> sum{F(0.0f)};
  const int ny = Dims >= 2 ? 2 : 1, nz = Dims >= 3 ? 2 : 1;
  for (int tz = 0; tz < nz; ++tz)
    for (int ty = 0; ty < ny; ++ty)
      for (int tx = 0; tx < 2; ++tx) {
        F w = tx ? frac[0] : F(1.0f) - frac[0];
        if (Dims >= 2) w = w * (ty ? frac[1] : F(1.0f) - frac[1]);
        if (Dims >= 3) w = w * (tz ? frac[2] : F(1.0f) - frac[2]);
        const vec4T<F> t = (tx | ty | tz) ? tap(tx, ty, tz) : first;
        sum += t * w;
      }
  // Nearest lanes keep their single texel exactly (no 0 * inf from unused taps).
  return select(linear, sum, first);
}

template <class F, int Dims>
vec4T<F> sampleProbes(const SampledTexture& st, const LevelLanes<F>& level, const SampleRequest<F>& r,
                      const LodResult<F>& lod, const Mask<F>& linear, float maxProbes);

/// One level with N anisotropic probes spread along the major axis: the mean of the probes at
/// u + (i / (N + 1) - 1/2) du, i = 1..N (Vulkan "Texel Anisotropic Filtering").
template <class F, int Dims>
vec4T<F> sampleLevel(const SampledTexture& st, const IntT<F>& levelIndex, const SampleRequest<F>& r,
                     const LodResult<F>& lod, const Mask<F>& linear) {
  const Texture& tex = *st.texture();
  const bool unnormalized = st.sampler().unnormalizedCoordinates;
  const LevelLanes<F> level = gatherLevel<F>(tex.levelTable(), levelIndex);
  const auto toTexels = [&](const vec3T<F>& c) {
    if (unnormalized) return c;
    return vec3T<F>{c.x * level.width, c.y * level.height, c.z * level.depth};
  };
  const float maxProbes = maxLane(lod.probes);
  if (!(maxProbes > 1.0f)) return filterLevel<F, Dims>(st, level, toTexels(r.coord), r.layer, linear, r);
  return sampleProbes<F, Dims>(st, level, r, lod, linear, maxProbes);
}

template <class F, int Dims>
[[gnu::noinline]] vec4T<F> sampleProbes(const SampledTexture& st, const LevelLanes<F>& level, const SampleRequest<F>& r,
                                        const LodResult<F>& lod, const Mask<F>& linear, float maxProbes) {
  const bool unnormalized = st.sampler().unnormalizedCoordinates;
  const auto toTexels = [&](const vec3T<F>& c) {
    if (unnormalized) return c;
    return vec3T<F>{c.x * level.width, c.y * level.height, c.z * level.depth};
  };
  vec4T<F> sum{F(0.0f)};
  const F invN = F(1.0f) / lod.probes, step = F(1.0f) / (lod.probes + F(1.0f));
  const int count = static_cast<int>(std::min(maxProbes, Sampler::kMaxAnisotropy));
  for (int i = 1; i <= count; ++i) {
    const F t = F(static_cast<float>(i)) * step - F(0.5f);
    const vec3T<F> c = r.coord + lod.major * t;
    const vec4T<F> probe = filterLevel<F, Dims>(st, level, toTexels(c), r.layer, linear, r);
    const F weight = select(F(static_cast<float>(i)) <= lod.probes, invN, F(0.0f));
    sum += probe * weight;
  }
  return sum;
}

/// Vulkan "Level-of-Detail Operation" (level selection) and the blend of two levels.
template <class F, int Dims> vec4T<F> sampleWithLod(const SampledTexture& st, const SampleRequest<F>& r, const LodResult<F>& lod) {
  const SamplerState& s = st.sampler();
  const Mask<F> magnified = lod.clamped <= F(0.0f);
  const Mask<F> linear = select(magnified, F(s.magFilter == Filter::Linear ? 1.0f : 0.0f),
                                F(s.minFilter == Filter::Linear ? 1.0f : 0.0f)) > F(0.5f);
  const MipLevels<F> m = selectLevels(s.mipmapMode, st.texture()->levels(), lod.clamped);
  const vec4T<F> hi = sampleLevel<F, Dims>(st, m.hi, r, lod, linear);
  if (!any(m.blend > F(0.0f))) return hi;
  const vec4T<F> lo = sampleLevel<F, Dims>(st, m.lo, r, lod, linear);
  return hi + (lo - hi) * m.blend;
}

/// Array layer of a coordinate: clamp(RNE(a), 0, layers - 1).
template <class F> F arrayLayer(const F& a, int layers) {
  F r = floor(a + F(0.5f));
  const F halfway = r - a;
  const F odd = r - F(2.0f) * floor(r * F(0.5f));
  r = select(halfway == F(0.5f) && odd == F(1.0f), r - F(1.0f), r);
  return safeClamp(r, 0.0f, static_cast<float>(layers - 1));
}

/// Splits p by the texture's type into a request's coordinates and layer; with implicit LOD
/// the derivatives are the quad's coarse ones (one LOD per 2x2 quad, as GPUs compute it).
template <class F>
SampleRequest<F> makeRequest(const SampledTexture& st, const vec4T<F>& p, LodSource source, const F& lodOrBias,
                             const vec4T<F>& dPdx, const vec4T<F>& dPdy) {
  SampleRequest<F> r;
  if (!st.valid()) return r;
  const Texture& tex = *st.texture();
  r.lodSource = source;
  r.lodOrBias = lodOrBias;
  vec4T<F> gx = dPdx, gy = dPdy;
  if (source == LodSource::Implicit) {
    gx = dFdxCoarse(p);
    gy = dFdyCoarse(p);
  }
  switch (tex.type()) {
    case TextureType::Tex1D: r.coord = {p.x, F(0.0f), F(0.0f)}; break;
    case TextureType::Tex1DArray:
      r.coord = {p.x, F(0.0f), F(0.0f)};
      r.layer = arrayLayer(p.y, tex.layers());
      break;
    case TextureType::Tex2D: r.coord = {p.x, p.y, F(0.0f)}; break;
    case TextureType::Tex2DArray:
      r.coord = {p.x, p.y, F(0.0f)};
      r.layer = arrayLayer(p.z, tex.layers());
      break;
    case TextureType::Tex3D: r.coord = p.xyz(); break;
    case TextureType::Cube:
    case TextureType::CubeArray: r.coord = p.xyz(); break;
  }
  r.ddx = {gx.x, filterDims(tex.type()) >= 2 ? gx.y : F(0.0f), filterDims(tex.type()) >= 3 || tex.type() >= TextureType::Cube ? gx.z : F(0.0f)};
  r.ddy = {gy.x, filterDims(tex.type()) >= 2 ? gy.y : F(0.0f), filterDims(tex.type()) >= 3 || tex.type() >= TextureType::Cube ? gy.z : F(0.0f)};
  if (tex.type() == TextureType::Cube || tex.type() == TextureType::CubeArray) {
    r.layer = tex.type() == TextureType::CubeArray ? arrayLayer(p.w, tex.layers() / 6) : F(0.0f);
    cubeToFace(r, source != LodSource::Explicit);
  }
  return r;
}

// The fragment kernel is [[gnu::flatten]]: everything a shader calls is inlined into it
// unless marked noinline. The rare paths (1D, 3D, cube faces, anisotropy, other formats) are
// kept out of line so that the common 2D path stays small and fast to compile.
template <class F, int Dims>
[[gnu::noinline]] vec4T<F> sampleWithLodOutOfLine(const SampledTexture& st, const SampleRequest<F>& r,
                                                  const LodResult<F>& lod) {
  return sampleWithLod<F, Dims>(st, r, lod);
}

template <class F> vec4T<F> sample(const SampledTexture& st, const SampleRequest<F>& r) {
  if (!st.valid()) return vec4T<F>{F(0.0f)};  // an unbound texture reads 0, never a null texture
  const LodResult<F> lod = computeLod(st.sampler(), *st.texture(), filterDims(st.texture()->type()), r);
  const bool plainRequest = !r.compare && r.offset.x == 0 && r.offset.y == 0 && r.offset.z == 0;
  if (plainRequest && fastBilinearRgba8(*st.texture(), st.sampler()))
    return sampleBilinearRgba8<F>(st, r.coord, lod.clamped, lod.floorLambda);
  switch (filterDims(st.texture()->type())) {
    case 1: return sampleWithLodOutOfLine<F, 1>(st, r, lod);
    case 3: return sampleWithLodOutOfLine<F, 3>(st, r, lod);
    default: return sampleWithLod<F, 2>(st, r, lod);
  }
}

}  // namespace detail
}  // namespace softgpu

// The common case of texture sampling on its own short path: a 2D RGBA8 texture (UNORM or
// sRGB) filtered linearly within each level (bilinear or trilinear), wrapped by repeat,
// mirrored repeat or clamp to edge, without comparison, anisotropy, offsets or
// unnormalized coordinates. It computes what the general kernel (texture_sampling.hpp) does
// for these states, with the same taps, weights and order, but without its per-tap masks
// (border texels, nearest lanes), with all the texel reads of both levels issued before any
// is decoded, so that their cache misses overlap, and with UNORM channels scaled to [0, 1]
// once after the sum instead of at every tap (a result differs by rounding only).
#pragma once

#include <algorithm>
#include <bit>
#include <optional>

#include "softgpu/detail/texel_fetch.hpp"
#include "softgpu/detail/texel_wrap.hpp"
#include "softgpu/sampler.hpp"

namespace softgpu::detail {

/// Whether the fast path computes this sampler on this texture (requests with offsets or
/// comparison go the general way).
inline bool fastBilinearRgba8(const Texture& tex, const SamplerState& s) {
  const auto wrapsSimply = [](AddressMode m) {
    return m == AddressMode::Repeat || m == AddressMode::MirroredRepeat || m == AddressMode::ClampToEdge;
  };
  return tex.type() == TextureType::Tex2D &&
         (tex.format() == Format::RGBA8_UNORM || tex.format() == Format::RGBA8_SRGB) &&
         s.magFilter == Filter::Linear && s.minFilter == Filter::Linear && !s.compareEnable &&
         !s.unnormalizedCoordinates && !(s.anisotropyEnable && s.maxAnisotropy > 1.0f) &&
         wrapsSimply(s.addressModeU) && wrapsSimply(s.addressModeV);
}

/// The two texel columns (or rows) of a linear footprint starting at integer-valued i0.
template <class F> struct TapPair {
  IntT<F> first, second;
};

/// Repeat on a power-of-two level in integers: i mod n is a mask of the low bits. For every
/// coordinate a lane's int32 holds (the caller checks) this is the float path's exact result.
template <class F> TapPair<F> repeatPowerOfTwo(const F& i0, const F& n) {
  const IntT<F> i = toInt(i0), low = toInt(n) - 1;
  return {i & low, (i + 1) & low};
}

template <class F> TapPair<F> wrapPair(const F& i0, const F& n, AddressMode mode) {
  Mask<F> noBorder(false);
  const F a = wrapTexel(i0, n, mode, noBorder);
  F b;
  if (mode == AddressMode::Repeat) {
    b = a + F(1.0f);  // (i0 + 1) mod n without a second division
    b = select(b >= n, F(0.0f), b);
  } else {
    b = wrapTexel(i0 + F(1.0f), n, mode, noBorder);
  }
  return {toInt(a), toInt(b)};
}

/// The 2x2 footprint of one level: the four packed texels and the weights along u and v.
template <class F> struct Footprint {
  IntT<F> texel[4];  ///< (0,0), (1,0), (0,1), (1,1)
  F fracU, fracV;
};

/// The footprint of one level at (u, v); `powerOfTwo`: the texture's levels are powers of two
/// on each axis, so repeat may wrap in integers.
template <class F>
Footprint<F> readFootprint(const Texture& tex, const SamplerState& s, const LevelLanes<F>& level, const F& u,
                           const F& v, bool powerOfTwo) {
  Footprint<F> fp;
  const F a = u * level.width - F(0.5f), b = v * level.height - F(0.5f);
  const F baseU = floor(a), baseV = floor(b);
  fp.fracU = a - baseU;
  fp.fracV = b - baseV;
  // |i| < 2^31 so that the conversion to int32 is exact (NaN fails it: the float path).
  const auto inInt32 = [](const F& i) { return all(abs(i) < F(2147483648.0f)); };
  const bool repeatU = s.addressModeU == AddressMode::Repeat && powerOfTwo && inInt32(baseU);
  const bool repeatV = s.addressModeV == AddressMode::Repeat && powerOfTwo && inInt32(baseV);
  const TapPair<F> x = repeatU ? repeatPowerOfTwo(baseU, level.width) : wrapPair(baseU, level.width, s.addressModeU);
  const TapPair<F> y = repeatV ? repeatPowerOfTwo(baseV, level.height) : wrapPair(baseV, level.height, s.addressModeV);
  // Texel index = row part + column part, the bits of the tiled index split by axis. Tiled,
  // y = 4 q + r lies at 16 q blocksPerRow + 4 r = 4 y + q (16 blocksPerRow - 16) and x = 4 p + s
  // at 16 p + s = x + 12 p.
  const IntT<F> base = level.offset >> 2;  // in texels: RGBA8 levels start at multiples of 4 bytes
  IntT<F> row[2], column[2];
  if (tex.tiled()) {
    const IntT<F> rowStep = (level.blocksPerRow - 1) << 4;
    row[0] = base + (y.first << 2) + (y.first >> 2) * rowStep;
    row[1] = base + (y.second << 2) + (y.second >> 2) * rowStep;
    column[0] = x.first + (x.first >> 2) * 12;
    column[1] = x.second + (x.second >> 2) * 12;
  } else {
    row[0] = base + y.first * level.widthInt;
    row[1] = base + y.second * level.widthInt;
    column[0] = x.first;
    column[1] = x.second;
  }
  // Unrolled: g++ leaves the loop of the second level's footprint rolled, with the texels
  // stored to the stack and read back.
#pragma GCC unroll 4
  for (int t = 0; t < 4; ++t) fp.texel[t] = gatherTexelWords<F>(tex.data(), row[t >> 1] + column[t & 1]);
  return fp;
}

/// The channels of packed RGBA8 texels as the filter sums them: each UNORM channel as its
/// bits in place (byte value times 1, 2^8, 2^16; alpha shifted down), which a conversion
/// takes exactly and finishFilter scales to [0, 1] once after filtering, so the filter has
/// one mask and no multiply per channel and tap; sRGB color decoded to [0, 1].
template <class F> vec4T<F> unpackRgba8(const IntT<F>& w, bool srgb) {
  const F alpha = toFloat<F>((w >> 24) & 255);
  if (srgb) return {srgbDecodeLanes<F>(w & 255), srgbDecodeLanes<F>((w >> 8) & 255), srgbDecodeLanes<F>((w >> 16) & 255), alpha};
  return {toFloat<F>(w & 0xFF), toFloat<F>(w & 0xFF00), toFloat<F>(w & 0xFF0000), alpha};
}

/// The bilinear sum of the spec's "Texel Filtering", taps in the general kernel's order, in
/// unpackRgba8's units.
template <class F> vec4T<F> filterFootprint(const Footprint<F>& fp, bool srgb) {
  vec4T<F> sum{F(0.0f)};
#pragma GCC unroll 4
  for (int t = 0; t < 4; ++t) {
    const F wu = (t & 1) ? fp.fracU : F(1.0f) - fp.fracU;
    const F wv = (t >> 1) ? fp.fracV : F(1.0f) - fp.fracV;
    sum += unpackRgba8<F>(fp.texel[t], srgb) * (wu * wv);
  }
  return sum;
}

/// A filtered sum in unpackRgba8's units, scaled to [0, 1].
template <class F> vec4T<F> finishFilter(vec4T<F> sum, bool srgb) {
  constexpr float k = 1.0f / 255.0f;
  if (!srgb) {
    sum.x *= k;
    sum.y *= k / 256.0f;
    sum.z *= k / 65536.0f;
  }
  sum.w *= k;
  return sum;
}

/// selectLevels for mipmapMode Linear with d_hi given as floor(λ) (before the clamps): the
/// clamps of λ to [minLod, maxLod] and of d' to [0, q] commute with floor, so d_hi is floor(λ)
/// clamped to their floors; the blend d' - d_hi (d' from the clamped LOD) is kept in [0, 1]
/// against rounding of the computed λ at integers.
template <class F>
MipLevels<F> selectLevelsFromFloor(const SamplerState& s, int levels, const F& clampedLod, const IntT<F>& floorLambda) {
  const float q = static_cast<float>(levels - 1);
  // floor of a LOD clamped to [0, q] (NaN to 0) by truncation, which equals floor there: no
  // call to floorf (which g++ makes, with the vector registers spilled around it).
  const auto levelBound = [&](float lod) { return lod > 0.0f ? static_cast<std::int32_t>(std::min(lod, q)) : 0; };
  const IntT<F> low(levelBound(s.minLod)), high(levelBound(s.maxLod));
  const IntT<F> hi = min(max(floorLambda, low), high);
  const F blend = safeClamp(safeClamp(clampedLod, 0.0f, q) - toFloat<F>(hi), 0.0f, 1.0f);
  return {hi, min(hi + 1, IntT<F>(levels - 1)), blend};
}

/// texture() with the level (or the two levels) of an already computed LOD; `floorLambda`, when
/// known, is floor(λ) of the unclamped LOD (LodResult::floorLambda).
template <class F>
vec4T<F> sampleBilinearRgba8(const SampledTexture& st, const vec3T<F>& coord, const F& clampedLod,
                             const std::optional<IntT<F>>& floorLambda) {
  const Texture& tex = *st.texture();
  const SamplerState& s = st.sampler();
  const bool srgb = tex.format() == Format::RGBA8_SRGB;
  const MipLevels<F> m = floorLambda && s.mipmapMode == MipmapMode::Linear
                             ? selectLevelsFromFloor(s, tex.levels(), clampedLod, *floorLambda)
                             : selectLevels(s.mipmapMode, tex.levels(), clampedLod);
  // Every level of a power-of-two texture is a power of two (or 1) on each axis: both levels
  // may wrap repeat in integers.
  const bool powerOfTwo = std::has_single_bit(static_cast<unsigned>(tex.levelTable().width[0])) &&
                          std::has_single_bit(static_cast<unsigned>(tex.levelTable().height[0]));
  const Footprint<F> hiTaps =
      readFootprint(tex, s, gatherLevel<F>(tex.levelTable(), m.hi), coord.x, coord.y, powerOfTwo);
  if (!any(m.blend > F(0.0f))) return finishFilter(filterFootprint(hiTaps, srgb), srgb);
  // Both levels' texels are read before either is filtered, so their gathers overlap.
  const Footprint<F> loTaps = readFootprint(tex, s, gatherLevel<F>(tex.levelTable(), m.lo), coord.x, coord.y, powerOfTwo);
  const vec4T<F> hi = filterFootprint(hiTaps, srgb);
  const vec4T<F> lo = filterFootprint(loTaps, srgb);
  return finishFilter(hi + (lo - hi) * m.blend, srgb);
}

}  // namespace softgpu::detail

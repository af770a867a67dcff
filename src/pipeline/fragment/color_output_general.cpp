// The general color output of the fragment kernels (see color_output.hpp): blending, logic
// ops and write masks on RGBA8 in lanes, every other format one lane at a time.
#include <algorithm>
#include <array>
#include <bit>
#include <cstring>

#include "softgpu/detail/blend_equation.hpp"
#include "softgpu/detail/color_output.hpp"

namespace softgpu::detail {
namespace {

/// 8-bit UNORM codes to floats, c / 255 as decodeColor computes it.
Lanes fromUnorm8Lanes(const LaneInts& code) { return stdx::static_simd_cast<Lanes>(code) / 255.0f; }

/// sRGB codes to linear values through the exact table of decodeColor.
Lanes srgbDecodeLanes(const LaneInts& code) {
  return Lanes([&](auto i) { return kSrgbDecode[static_cast<std::size_t>(code[i])]; });
}
/// The texel bits the write mask lets through, as the bytes of one texel (channels are
/// packed from bit 0 in the order R, G, B, A in every color format).
std::array<std::uint8_t, 16> texelWriteMask(Format format, std::uint8_t writeMask) {
  std::array<std::uint8_t, 16> bytes{};
  int offset = 0;
  for (int ch = 0; ch < 4; ++ch) {
    const int bits = channelBits(format, ch);
    if (writeMask & (1 << ch))
      for (int b = offset; b < offset + bits; ++b) bytes[b / 8] |= static_cast<std::uint8_t>(1u << (b % 8));
    offset += bits;
  }
  return bytes;
}

/// The blend inputs of one attachment: fixed-point (UNORM, sRGB) attachments blend source
/// and constant clamped to [0, 1] (the destination already is); float ones unclamped.
template <class F>
BlendInputs<F> blendInputsFor(bool fixedPoint, const vec4T<F>& src, const vec4T<F>& src1, const vec4T<F>& dst,
                              const vec4& constant) {
  if (!fixedPoint) return {src, src1, dst, constant};
  const auto clamp01 = [](const auto& v) {
    using T = std::decay_t<decltype(v.x)>;
    return vec4T<T>{saturate(v.x), saturate(v.y), saturate(v.z), saturate(v.w)};
  };
  return {clamp01(src), clamp01(src1), dst, clamp01(constant)};
}

/// RGBA8 UNORM or sRGB, lane-parallel: whole quads are loaded, blended in lanes, packed and
/// stored.
void writeRgba8LanesGeneral(Image& image, bool srgb, OutputMode mode, const ColorBlendState& blend, int attachment,
                            std::uint8_t writeMask, const vec4T<Lanes>& c, const vec4T<Lanes>& c1,
                            const QuadBatch& batch, const LaneMask& live) {
  const auto encodeRgb = [srgb](const Lanes& v) { return srgb ? srgbEncodeLanes(v) : unorm8Lanes(v); };
  LaneInts stored(0);
  if (mode != OutputMode::Write || writeMask != RGBA) {
    alignas(64) std::uint32_t texels[kLaneCount];
    loadQuads(image, batch, texels);
    stored = std::bit_cast<LaneInts>(texels);
  }
  LaneInts packed;
  if (mode == OutputMode::Blend) {
    const auto channel = [&](int ch) {
      const LaneInts code = (stored >> (8 * ch)) & 255;
      return srgb && ch < 3 ? srgbDecodeLanes(code) : fromUnorm8Lanes(code);
    };
    const vec4T<Lanes> dst{channel(0), channel(1), channel(2), channel(3)};
    const vec4T<Lanes> r =
        blendColor(blend.attachments[attachment], blendInputsFor(true, c, c1, dst, blend.blendConstants));
    packed = encodeRgb(r.x) | (encodeRgb(r.y) << 8) | (encodeRgb(r.z) << 16) | (unorm8Lanes(r.w) << 24);
  } else {
    packed = encodeRgb(c.x) | (encodeRgb(c.y) << 8) | (encodeRgb(c.z) << 16) | (unorm8Lanes(c.w) << 24);
    if (mode == OutputMode::LogicOp) packed = logicOperation(blend.logicOp, packed, stored);
  }
  if (writeMask != RGBA) {
    std::uint32_t bits = 0;
    for (int ch = 0; ch < 4; ++ch)
      if (writeMask & (1 << ch)) bits |= 0xffu << (8 * ch);
    const LaneInts keep(static_cast<std::int32_t>(bits));
    packed = (packed & keep) | (stored & ~keep);
  }
  const auto texels = std::bit_cast<std::array<std::uint32_t, kLaneCount>>(packed);
  storeQuads(image, batch, texels.data(), live);
}

/// Any color format, one lane at a time through encodeColor / decodeColor.
void writeTexelLanes(Image& image, OutputMode mode, const ColorBlendState& blend, int attachment,
                            std::uint8_t writeMask, const vec4T<Lanes>& c, const vec4T<Lanes>& c1,
                            const LaneLayout& layout, const LaneMask& live) {
  const Format format = image.format();
  const FormatClass kind = formatClass(format);
  const bool fixedPoint = kind == FormatClass::Unorm || kind == FormatClass::Srgb;
  const std::size_t size = image.texelSize();
  const std::array<std::uint8_t, 16> keep = texelWriteMask(format, writeMask);
  const bool fullMask = std::all_of(keep.begin(), keep.begin() + static_cast<std::ptrdiff_t>(size),
                                    [](std::uint8_t b) { return b == 0xff; });
  for (int lane = 0; lane < kLaneCount; ++lane) {
    if (!live[lane]) continue;
    std::byte* texel = image.texel(layout.x[lane], layout.y[lane]);
    const vec4 src{c.x[lane], c.y[lane], c.z[lane], c.w[lane]};
    std::uint8_t value[16];
    std::uint8_t old[16];
    std::memcpy(old, texel, size);
    if (mode == OutputMode::Blend) {
      const vec4 src1{c1.x[lane], c1.y[lane], c1.z[lane], c1.w[lane]};
      const vec4 dst = decodeColor(format, texel);
      const vec4 r = blendColor(blend.attachments[attachment],
                                blendInputsFor(fixedPoint, src, src1, dst, blend.blendConstants));
      encodeColor(format, r, reinterpret_cast<std::byte*>(value));
    } else {
      encodeColor(format, src, reinterpret_cast<std::byte*>(value));
      // Bitwise, so byte by byte is channel by channel.
      if (mode == OutputMode::LogicOp)
        for (std::size_t b = 0; b < size; ++b) value[b] = logicOperation<std::uint8_t>(blend.logicOp, value[b], old[b]);
    }
    if (!fullMask)
      for (std::size_t b = 0; b < size; ++b)
        value[b] = static_cast<std::uint8_t>((value[b] & keep[b]) | (old[b] & ~keep[b]));
    std::memcpy(texel, value, size);
  }
}

}  // namespace

void writeColorAttachment(Image& image, OutputMode mode, const ColorBlendState& blend, int attachment,
                          std::uint8_t writeMask, const vec4T<Lanes>& c, const vec4T<Lanes>& c1, const QuadBatch& batch,
                          const LaneLayout& layout, const LaneMask& live) {
  const Format format = image.format();
  if (format == Format::RGBA8_UNORM || format == Format::RGBA8_SRGB)
    writeRgba8LanesGeneral(image, format == Format::RGBA8_SRGB, mode, blend, attachment, writeMask, c, c1, batch, live);
  else
    writeTexelLanes(image, mode, blend, attachment, writeMask, c, c1, layout, live);
}

}  // namespace softgpu::detail

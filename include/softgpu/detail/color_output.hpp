// Color output of a batch's live lanes (Vulkan "Blending", "Logical Operations" and the
// color write mask): per attachment, the fragment's color is blended with, or logic-op'ed
// onto, the stored color, converted to the attachment's format and written under the write
// mask. RGBA8 UNORM and sRGB run lane-parallel on whole quads; other formats per lane.
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cstring>

#include "softgpu/detail/quad_access.hpp"
#include "softgpu/format.hpp"
#include "softgpu/pipeline_state.hpp"
#include "softgpu/shader.hpp"

namespace softgpu::detail {

/// UNORM conversion of lanes as encodeColor does it: NaN and negatives to 0, round to
/// nearest even.
inline LaneInts unorm8Lanes(const Lanes& v) {
  const Lanes clamped = min(select(v > 0.0f, v, Lanes(0.0f)), Lanes(1.0f));
  return stdx::static_simd_cast<LaneInts>(stdx::nearbyint(clamped * 255.0f));
}
/// Linear values to sRGB codes with encodeColor's rule: the code of the value's bucket (by
/// its float bits), then a comparison with each threshold the bucket may hold. Values below
/// 2^-13 (and NaN) give 0, values from 1 up give 255.
inline LaneInts srgbEncodeLanes(const Lanes& v) {
  const Lanes lowest(std::bit_cast<float>(kSrgbFirstBucket << kSrgbBucketShift));
  const Lanes belowOne(std::bit_cast<float>(0x3f7fffffu));
  const Lanes clamped = min(select(v >= lowest, v, lowest), belowOne);
  const LaneInts bucket = (std::bit_cast<LaneInts>(clamped) >> kSrgbBucketShift) - static_cast<int>(kSrgbFirstBucket);
  Lanes code([&](auto i) { return static_cast<float>(kSrgbBucketCode[static_cast<std::size_t>(bucket[i])]); });
  for (int step = 0; step < kSrgbMaxThresholdsPerBucket; ++step) {
    const LaneInts next = stdx::static_simd_cast<LaneInts>(code) + 1;
    const Lanes threshold([&](auto i) { return kSrgbEncodeThreshold[static_cast<std::size_t>(next[i])]; });
    stdx::where(clamped >= threshold, code) += 1.0f;
  }
  return stdx::static_simd_cast<LaneInts>(code);
}

/// What the output stage does with an attachment.
enum class OutputMode : std::uint8_t { Write, Blend, LogicOp };

/// Vulkan: an enabled logic op replaces blending on every attachment; it applies to UNORM
/// and UINT formats, float and sRGB formats take the color unchanged. Integer formats never
/// blend (blendEnable is ignored for them).
inline OutputMode outputModeOf(const ColorBlendState& blend, int attachment, FormatClass kind) {
  if (blend.logicOpEnable)
    return kind == FormatClass::Unorm || kind == FormatClass::Uint ? OutputMode::LogicOp : OutputMode::Write;
  if (blend.attachments[attachment].blendEnable && kind != FormatClass::Uint) return OutputMode::Blend;
  return OutputMode::Write;
}

/// One attachment's color output in the general case (blending, logic ops, a partial write
/// mask, any format), compiled once in the library (src/pipeline/fragment) rather than into
/// every shader's kernels, which inline only the plain RGBA8 write.
void writeColorAttachment(Image& image, OutputMode mode, const ColorBlendState& blend, int attachment,
                          std::uint8_t writeMask, const vec4T<Lanes>& c, const vec4T<Lanes>& c1, const QuadBatch& batch,
                          const LaneLayout& layout, const LaneMask& live);

/// RGBA8 UNORM or sRGB without blending under a full write mask, lane-parallel: the common
/// case, packed and stored whole quads at a time.
inline void writeRgba8Lanes(Image& image, bool srgb, const vec4T<Lanes>& c, const QuadBatch& batch,
                            const LaneMask& live) {
  const auto encodeRgb = [srgb](const Lanes& v) { return srgb ? srgbEncodeLanes(v) : unorm8Lanes(v); };
  const LaneInts packed = encodeRgb(c.x) | (encodeRgb(c.y) << 8) | (encodeRgb(c.z) << 16) | (unorm8Lanes(c.w) << 24);
  storeQuadWords(image, batch, packed, live);
}

/// Writes the fragment outputs of the live lanes to every color attachment. out.color1 is
/// the second source of attachment 0 (pipeline creation allows Src1 factors only there,
/// and only for shaders that declare dualSourceBlend).
template <int Colors>
void writeColorLanes(const AttachmentSet& attachments, const PipelineState& state, const FragmentOutput<Lanes, Colors>& out,
                     const QuadBatch& batch, const LaneLayout& layout, const LaneMask& live) {
  const int count = std::min(attachments.colorCount, Colors);
  for (int a = 0; a < count; ++a) {
    Image* image = attachments.color[a];
    const std::uint8_t mask = state.colorWriteMask[a];
    if (image == nullptr || (mask & RGBA) == 0) continue;
    const Format format = image->format();
    const OutputMode mode = outputModeOf(state.colorBlend, a, formatClass(format));
    if ((format == Format::RGBA8_UNORM || format == Format::RGBA8_SRGB) && mode == OutputMode::Write &&
        (mask & RGBA) == RGBA)
      writeRgba8Lanes(*image, format == Format::RGBA8_SRGB, out.color[a], batch, live);
    else
      writeColorAttachment(*image, mode, state.colorBlend, a, mask & RGBA, out.color[a], out.color1, batch, layout,
                           live);
  }
}

}  // namespace softgpu::detail

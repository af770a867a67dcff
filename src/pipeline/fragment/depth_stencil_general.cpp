// The general depth/stencil test of the fragment kernels: every depth/stencil format, depth
// bounds, stencil test and update, in Vulkan's order (see depth_stencil_test.hpp).
#include <bit>

#include "softgpu/detail/depth_stencil_test.hpp"

namespace softgpu::detail {
namespace {

using LaneIntMask = LaneInts::mask_type;
using LaneDoubles = stdx::rebind_simd_t<double, Lanes>;

/// UNORM depth in stored units, round(d * maxValue) as exact float integers (< 2^24), the
/// same rounding as encodeDepth: clamp to [0, 1] (NaN to 0), exact product in double.
Lanes unormDepthUnits(const Lanes& depth, double maxValue) {
  const Lanes clamped = min(select(depth > 0.0f, depth, Lanes(0.0f)), Lanes(1.0f));
  return stdx::static_simd_cast<Lanes>(stdx::nearbyint(stdx::static_simd_cast<LaneDoubles>(clamped) * maxValue));
}

/// The stencil value `op` makes of `s` (8-bit values in int lanes; VkStencilOp).
LaneInts applyStencilOp(StencilOp op, const LaneInts& s, std::int32_t reference) {
  switch (op) {
    case StencilOp::Keep: return s;
    case StencilOp::Zero: return LaneInts(0);
    case StencilOp::Replace: return LaneInts(reference & 0xff);
    case StencilOp::IncrementAndClamp: return min(s + 1, LaneInts(0xff));
    case StencilOp::DecrementAndClamp: return max(s - 1, LaneInts(0));
    case StencilOp::Invert: return ~s & 0xff;
    case StencilOp::IncrementAndWrap: return (s + 1) & 0xff;
    case StencilOp::DecrementAndWrap: return (s - 1) & 0xff;
  }
  return s;
}

/// A batch's depth/stencil texels: depth in stored units (D32F: the float; D16, D24: the
/// integer as a float, exact) and stencil (0 without a stencil aspect).
struct DepthStencilLanes {
  Lanes depth;
  LaneInts stencil;
};

DepthStencilLanes loadDepthStencil(const Image& image, const QuadBatch& batch) {
  DepthStencilLanes t{Lanes(0.0f), LaneInts(0)};
  switch (image.format()) {
    case Format::D16_UNORM: {
      alignas(64) std::uint16_t texels[kLaneCount];
      loadQuads(image, batch, texels);
      t.depth = stdx::static_simd_cast<Lanes>(LaneInts(texels, stdx::element_aligned));
      break;
    }
    case Format::D24_UNORM_S8_UINT: {
      alignas(64) std::uint32_t texels[kLaneCount];
      loadQuads(image, batch, texels);
      const LaneInts words = std::bit_cast<LaneInts>(texels);
      t.depth = stdx::static_simd_cast<Lanes>(words & 0x00ffffff);
      t.stencil = (words >> 24) & 0xff;
      break;
    }
    case Format::D32_FLOAT_S8_UINT: {
      alignas(64) std::uint64_t texels[kLaneCount];
      loadQuads(image, batch, texels);
      alignas(64) std::uint32_t depthBits[kLaneCount];
      alignas(64) std::int32_t stencil[kLaneCount];
      for (int lane = 0; lane < kLaneCount; ++lane) {
        depthBits[lane] = static_cast<std::uint32_t>(texels[lane]);
        stencil[lane] = static_cast<std::int32_t>((texels[lane] >> 32) & 0xff);
      }
      t.depth = std::bit_cast<Lanes>(depthBits);
      t.stencil = LaneInts(stencil, stdx::vector_aligned);
      break;
    }
    default: {  // D32_FLOAT
      alignas(64) std::uint32_t texels[kLaneCount];
      loadQuads(image, batch, texels);
      t.depth = std::bit_cast<Lanes>(texels);
      break;
    }
  }
  return t;
}

void storeDepthStencil(Image& image, const QuadBatch& batch, const DepthStencilLanes& t, const LaneMask& lanes) {
  switch (image.format()) {
    case Format::D16_UNORM: {
      alignas(64) std::uint16_t texels[kLaneCount];
      stdx::static_simd_cast<LaneInts>(t.depth).copy_to(texels, stdx::element_aligned);
      storeQuads(image, batch, texels, lanes);
      break;
    }
    case Format::D24_UNORM_S8_UINT: {
      const LaneInts words = stdx::static_simd_cast<LaneInts>(t.depth) | (t.stencil << 24);
      const auto texels = std::bit_cast<std::array<std::uint32_t, kLaneCount>>(words);
      storeQuads(image, batch, texels.data(), lanes);
      break;
    }
    case Format::D32_FLOAT_S8_UINT: {
      const auto depthBits = std::bit_cast<std::array<std::uint32_t, kLaneCount>>(t.depth);
      alignas(64) std::int32_t stencil[kLaneCount];
      t.stencil.copy_to(stencil, stdx::vector_aligned);
      alignas(64) std::uint64_t texels[kLaneCount];
      for (int lane = 0; lane < kLaneCount; ++lane)
        texels[lane] = depthBits[lane] | (static_cast<std::uint64_t>(stencil[lane] & 0xff) << 32);
      storeQuads(image, batch, texels, lanes);
      break;
    }
    default: {  // D32_FLOAT
      const auto texels = std::bit_cast<std::array<std::uint32_t, kLaneCount>>(t.depth);
      storeQuads(image, batch, texels.data(), lanes);
      break;
    }
  }
}

}  // namespace

LaneMask depthStencilTestAllLanes(const PipelineState& state, const StencilOpState& face, std::uint32_t reference,
                                  Image& image, const QuadBatch& batch, const Lanes& depth, LaneMask live) {
  const Format format = image.format();
  const DepthState& ds = state.depth;
  const bool stencilOn = state.stencil.testEnable && hasStencil(format);
  DepthStencilLanes stored = loadDepthStencil(image, batch);

  // The fragment's depth converted to the attachment's format before comparing (Vulkan
  // "Depth Comparison"), and the stored depth as a [0, 1] value for the bounds test.
  Lanes fragment = depth, storedValue = stored.depth;
  if (format == Format::D16_UNORM) {
    fragment = unormDepthUnits(depth, 65535.0);
    storedValue = stored.depth / 65535.0f;
  } else if (format == Format::D24_UNORM_S8_UINT) {
    fragment = unormDepthUnits(depth, 16777215.0);
    storedValue = stored.depth / 16777215.0f;
  }
  if (state.depthBounds.testEnable)
    live = live && storedValue >= state.depthBounds.minDepthBounds && storedValue <= state.depthBounds.maxDepthBounds;

  LaneMask stencilPass(true);
  if (stencilOn) {
    const std::int32_t compareMask = static_cast<std::int32_t>(face.compareMask & 0xff);
    const Lanes storedMasked = stdx::static_simd_cast<Lanes>(stored.stencil & compareMask);
    const Lanes referenceMasked(static_cast<float>(reference & static_cast<std::uint32_t>(compareMask)));
    stencilPass = compareDepth(face.compareOp, referenceMasked, storedMasked);  // R op S, exact in float
  }
  const LaneMask depthPass = ds.testEnable ? compareDepth(ds.compareOp, fragment, stored.depth) : LaneMask(true);
  const LaneMask passed = live && stencilPass && depthPass;

  const bool writeDepth = ds.testEnable && ds.writeEnable;
  if (!writeDepth && !stencilOn) return passed;
  if (writeDepth) stored.depth = select(passed, fragment, stored.depth);
  if (stencilOn) {
    const auto ref = static_cast<std::int32_t>(reference & 0xff);
    LaneInts updated = applyStencilOp(face.passOp, stored.stencil, ref);
    stdx::where(toIntMask(!depthPass), updated) = applyStencilOp(face.depthFailOp, stored.stencil, ref);
    stdx::where(toIntMask(!stencilPass), updated) = applyStencilOp(face.failOp, stored.stencil, ref);
    const auto writeMask = static_cast<std::int32_t>(face.writeMask & 0xff);
    stored.stencil = (stored.stencil & ~writeMask) | (updated & writeMask);
  }
  // Lanes whose values did not change are rewritten unchanged: the tile has one owner.
  storeDepthStencil(image, batch, stored, stencilOn ? live : passed);
  return passed;
}


}  // namespace softgpu::detail

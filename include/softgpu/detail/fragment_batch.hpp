// What the rasterizer hands the fragment kernel: up to kQuadsPerBatch 2x2 quads of one
// primitive (or, for some shaders, of several), each with a 4-bit coverage mask, and where
// the attachments of the tile are.
#pragma once

#include <array>
#include <cstdint>

#include "softgpu/image.hpp"
#include "softgpu/math/lanes.hpp"
#include "softgpu/pipeline_state.hpp"

namespace softgpu::detail {

/// Lanes hold whole quads: lane = 4 * quad + 2 * (y & 1) + (x & 1).
inline constexpr int kQuadsPerBatch = kLaneCount / 4;

struct QuadBatch {
  int count = 0;
  std::array<std::int32_t, kQuadsPerBatch> x{}, y{};          ///< top-left pixel of each quad
  std::array<std::uint8_t, kQuadsPerBatch> coverage{};        ///< bit 2 * dy + dx per covered pixel
  /// Multisampled targets only: the quad's coverage bits per sample (coverage = their union).
  /// Only the first `count` quads of the target's samples are set: left uninitialized so that
  /// batches of 1-sample targets cost no more to create.
  std::array<std::array<std::uint8_t, kQuadsPerBatch>, kMaxSamples> sampleCoverage;
};

struct RasterPrimitive;

/// A batch whose quads hold pixels of several primitives of one draw, all of one facing and
/// viewport and none covering a pixel another covers, for shaders that declare
/// independentLanes: lane i belongs to primitives[p] for the p whose bit i is set in
/// lanesOf[p]; lanes no primitive covers take primitive 0's planes.
struct MixedQuadBatch {
  QuadBatch quads;
  int primitiveCount = 0;
  std::array<const RasterPrimitive*, kLaneCount> primitives{};
  std::array<std::uint32_t, kLaneCount> lanesOf{};
};

struct AttachmentSet {
  std::array<Image*, kMaxColorAttachments> color{};
  int colorCount = 0;
  Image* depth = nullptr;
  int samples = 1;  ///< of every attachment
  int height = 0;   ///< of every attachment: the rows of one sample plane
};

/// Fragment counts a backend worker accumulates for one draw. Cache-line aligned: each worker
/// counts into its own array, and two small arrays allocated one after the other would share
/// a line that both workers write at every batch.
struct alignas(64) FragmentCounters {
  std::uint64_t fragmentsShaded = 0;
  std::uint64_t depthTestPasses = 0;
  std::uint64_t hiZRejectedBlocks = 0;
};

}  // namespace softgpu::detail

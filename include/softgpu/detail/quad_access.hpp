// How the fragment stage reaches a batch's pixels: the lane layout of its quads, and loads
// and stores of the texels of whole 2x2 quads in an attachment.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>

#include "softgpu/detail/fragment_batch.hpp"
#include "softgpu/math/lanes.hpp"

namespace softgpu::detail {

/// Pixel coordinates of the lanes of a batch; lanes past batch.count repeat quad 0 so that
/// every lane computes finite values.
struct LaneLayout {
  alignas(64) std::array<std::int32_t, kLaneCount> x{}, y{};
  alignas(64) std::array<bool, kLaneCount> covered{};

  explicit LaneLayout(const QuadBatch& batch) {
    for (int lane = 0; lane < kLaneCount; ++lane) {
      const int quad = lane / 4 < batch.count ? lane / 4 : 0;
      const int corner = lane % 4;
      x[lane] = batch.x[quad] + (corner & 1);
      y[lane] = batch.y[quad] + (corner >> 1);
      covered[lane] = lane / 4 < batch.count && ((batch.coverage[quad] >> corner) & 1);
    }
  }
};

/// Reads the 2x2 texels of every quad of the batch (Texel: an unsigned integer of the
/// texel's size, 32 bits for RGBA8 and D32F) into lane order; lanes past the batch read 0.
/// Images keep a spare row, so a quad's far texels may lie past an edge.
template <class Texel> void loadQuads(const Image& image, const QuadBatch& batch, Texel* out) {
  const std::size_t pitch = image.rowPitch();
  // Bounded explicitly: g++ 12 cannot see that count <= kQuadsPerBatch and warns of overflow.
  const int count = std::clamp(batch.count, 0, kQuadsPerBatch);
  for (int q = 0; q < count; ++q) {
    const std::byte* row = image.texel(batch.x[q], batch.y[q]);
    std::memcpy(out + 4 * q, row, 2 * sizeof(Texel));
    std::memcpy(out + 4 * q + 2, row + pitch, 2 * sizeof(Texel));
  }
  for (int lane = 4 * count; lane < kLaneCount; ++lane) out[lane] = 0;
}

/// Writes the live lanes' texels back to their quads.
template <class Texel>
void storeQuads(Image& image, const QuadBatch& batch, const Texel* values, const LaneMask& live) {
  const std::size_t pitch = image.rowPitch();
  const std::uint64_t bits = laneBits(live);
  for (int q = 0; q < batch.count; ++q) {
    const unsigned quad = (bits >> (4 * q)) & 15u;
    if (quad == 0) continue;
    std::byte* row = image.texel(batch.x[q], batch.y[q]);
    if (quad == 15u) {
      std::memcpy(row, values + 4 * q, 2 * sizeof(Texel));
      std::memcpy(row + pitch, values + 4 * q + 2, 2 * sizeof(Texel));
      continue;
    }
    for (int corner = 0; corner < 4; ++corner)
      if (quad & (1u << corner))
        std::memcpy(row + (corner >> 1) * pitch + (corner & 1) * sizeof(Texel), values + 4 * q + corner, sizeof(Texel));
  }
}

}  // namespace softgpu::detail

// Hidden surface removal (see visibility_buffer.hpp).
#include "visibility_buffer.hpp"

#include <algorithm>
#include <bit>
#include <cstring>
#include <immintrin.h>

#include "block_rows.hpp"
#include "softgpu/detail/fragment_kernel.hpp"

namespace softgpu::detail {

void VisibilityBuffer::begin(const Rect& tile) {
  tile_ = tile;
  stride_ = tile.width + 1;
  const std::size_t size = static_cast<std::size_t>(stride_) * (tile.height + 1);
  if (owners_.size() < size) reserve(std::max(tile.width, tile.height));
  std::fill_n(owners_.begin(), size, 0u);
  run_.clear();
  minX_ = minY_ = 0;
  maxX_ = maxY_ = -1;
}

void VisibilityBuffer::reserve(int tileSize) {
  const std::size_t size = static_cast<std::size_t>(tileSize + 1) * (tileSize + 1);
  owners_.resize(size);
  // Four owners per quad at most: 4 * ceil(w / 2) * ceil(h / 2) <= (w + 1) * (h + 1).
  quads_.resize(size);
  scanned_.resize(size);
  run_.reserve(kMaxRun);
  firstQuad_.reserve(kMaxRun + 2);
}

bool VisibilityBuffer::overwrites(const DrawContext& draw, const AttachmentSet& attachments) {
  return draw.kernels->overwrittenAttachments >= attachments.colorCount;
}

bool VisibilityBuffer::mayDefer(const DrawContext& draw, const AttachmentSet& attachments) {
  return draw.kernels->fragmentVisible != nullptr && overwrites(draw, attachments);
}

std::uint32_t VisibilityBuffer::add(const RasterPrimitive& primitive, const AttachmentSet& attachments,
                                    std::span<FragmentCounters> countersByDraw) {
  if (run_.size() == kMaxRun) resolve(attachments, countersByDraw);
  run_.push_back(&primitive);
  // The run's pixels lie within its primitives' bounds: the resolve scans only those.
  const auto [x0, y0, x1, y1] = boundsInTile(primitive, tile_);
  if (x0 > x1 || y0 > y1) return static_cast<std::uint32_t>(run_.size());
  if (maxX_ < minX_) {
    minX_ = x0, maxX_ = x1, minY_ = y0, maxY_ = y1;
  } else {
    minX_ = std::min(minX_, x0), maxX_ = std::max(maxX_, x1);
    minY_ = std::min(minY_, y0), maxY_ = std::max(maxY_, y1);
  }
  return static_cast<std::uint32_t>(run_.size());
}

void VisibilityBuffer::record(const QuadBatch& batch, std::uint64_t lanes, std::uint32_t owner) {
#if defined(__AVX512F__) && defined(__AVX512VL__)
  const __m128i ids = _mm_set1_epi32(static_cast<int>(owner));
  for (int q = 0; q < batch.count; ++q)
    storeQuadPairs(&ownerAt(batch.x[q], batch.y[q]), stride_ * sizeof(std::uint32_t),
                   static_cast<__mmask8>((lanes >> (4 * q)) & 15u), ids);
#else
  for (int q = 0; q < batch.count; ++q) {
    const unsigned quad = (lanes >> (4 * q)) & 15u;
    if (quad == 0) continue;
    std::uint32_t* top = &ownerAt(batch.x[q], batch.y[q]);
    if (quad == 15u) {
      top[0] = top[1] = top[stride_] = top[stride_ + 1] = owner;
      continue;
    }
    for (int corner = 0; corner < 4; ++corner)
      if (quad & (1u << corner)) top[(corner >> 1) * stride_ + (corner & 1)] = owner;
  }
#endif
}

void VisibilityBuffer::recordBlock(const RasterPrimitive& prim, std::int32_t x, std::int32_t y, std::uint64_t mask,
                                   Image& depth, std::uint32_t owner, FragmentCounters& counters) {
  constexpr int kBlock = 8, kRows = kRowsPerVector;
  static const LaneInts kColumn([](int lane) { return lane % kBlock; });
  static const LaneInts kRow([](int lane) { return lane / kBlock; });
  const DepthState& test = prim.draw->state->depth;
  // The same arithmetic as LaneGeometry, so each pixel gets the depth the kernel would give it.
  const Lanes px = stdx::static_simd_cast<Lanes>(LaneInts(x) + kColumn) + 0.5f;
  const Lanes dx = px - prim.refX;
  for (int v = 0; v < kBlock / kRows; ++v) {
    const std::int32_t row = y + v * kRows;
    const int bits = static_cast<int>((mask >> (v * kLaneCount)) & ((std::uint64_t{1} << kLaneCount) - 1));
    if (bits == 0) continue;
    LaneMask pass = laneMaskFromBits(static_cast<std::uint64_t>(bits));
    if (test.testEnable) {
      const Lanes py = stdx::static_simd_cast<Lanes>(LaneInts(row) + kRow) + 0.5f;
      const Lanes dy = py - prim.refY;
      const Lanes z = clampToDepthRange(prim, evaluatePlane(prim.depth, dx, dy));
      float* row0 = reinterpret_cast<float*>(depth.texel(x, row));
      float* row1 = reinterpret_cast<float*>(depth.texel(x, row + kRows - 1));
      Lanes values = loadRows(row0, row1);
      pass = pass && compareDepth(test.compareOp, z, values);
      if (none(pass)) continue;
      if (test.writeEnable) {
        stdx::where(pass, values) = z;
        storeRows(values, row0, row1);
      }
    }
    counters.depthTestPasses += static_cast<std::uint64_t>(stdx::popcount(pass));
    auto* owners0 = reinterpret_cast<std::int32_t*>(&ownerAt(x, row));
    auto* owners1 = reinterpret_cast<std::int32_t*>(&ownerAt(x, row + kRows - 1));
    LaneInts ids = loadRows(owners0, owners1);
    stdx::where(toIntMask(pass), ids) = static_cast<std::int32_t>(owner);
    storeRows(ids, owners0, owners1);
  }
}

void VisibilityBuffer::resolve(const AttachmentSet& attachments, std::span<FragmentCounters> countersByDraw) {
  if (run_.empty()) return;
  // Quads are aligned to even pixels, as the rasterizers emit them (tiles start at multiples of 8).
  const std::int32_t x0 = minX_ & ~1, y0 = minY_ & ~1;
  // One pass over the run's pixels lists the owned quads and counts them per owner.
  firstQuad_.assign(run_.size() + 2, 0u);
  std::size_t total = 0;
  const auto quad = [&](std::int32_t x, std::int32_t y) {
    const std::uint32_t* top = &ownerAt(x, y);
    const std::uint32_t corner[4] = {top[0], top[1], top[stride_], top[stride_ + 1]};
    const auto add = [&](std::uint32_t owner, std::uint8_t coverage) {
      scanned_[total++] = {owner, x, y, coverage};
      ++firstQuad_[owner + 1];
    };
    if (corner[0] == corner[1] && corner[0] == corner[2] && corner[0] == corner[3]) {
      if (corner[0] != 0) add(corner[0], 15);  // the usual quad: one owner or none
      return;
    }
    std::uint8_t done = 0;
    for (int c = 0; c < 4; ++c) {
      if (corner[c] == 0 || (done >> c) & 1) continue;
      std::uint8_t coverage = 0;
      for (int k = c; k < 4; ++k) coverage |= std::uint8_t(corner[k] == corner[c]) << k;
      done |= coverage;
      add(corner[c], coverage);
    }
  };
  for (std::int32_t y = y0; y <= maxY_; y += 2)
    for (std::int32_t x = x0; x <= maxX_; x += 2) quad(x, y);
  // A counting sort of the listed quads by owner, so each primitive shades its own in batches.
  for (std::size_t i = 1; i < firstQuad_.size(); ++i) firstQuad_[i] += firstQuad_[i - 1];
  for (std::size_t i = 0; i < total; ++i) quads_[firstQuad_[scanned_[i].owner]++] = scanned_[i];
  // firstQuad_[owner] now points past the owner's quads; firstQuad_[owner - 1] at its first.
  for (std::size_t i = 0; i < run_.size(); ++i) {
    const RasterPrimitive& prim = *run_[i];
    const std::uint32_t begin = firstQuad_[i], end = firstQuad_[i + 1];
    FragmentCounters& counters = countersByDraw[prim.draw->drawIndex];
    const FragmentKernel kernel = prim.draw->kernels->fragmentVisible;
    QuadBatch batch;
    for (std::uint32_t q = begin; q < end; ++q) {
      batch.x[batch.count] = quads_[q].x;
      batch.y[batch.count] = quads_[q].y;
      batch.coverage[batch.count] = quads_[q].coverage;
      if (++batch.count == kQuadsPerBatch || q + 1 == end) {
        kernel(prim, batch, attachments, counters);
        batch.count = 0;
      }
    }
  }
  for (std::int32_t y = minY_; y <= maxY_; ++y) std::fill_n(&ownerAt(minX_, y), maxX_ - minX_ + 1, 0u);
  run_.clear();
  minX_ = minY_ = 0;
  maxX_ = maxY_ = -1;
}

}  // namespace softgpu::detail

// Hidden surface removal (see visibility_buffer.hpp).
#include "visibility_buffer.hpp"

#include <algorithm>
#include <bit>

namespace softgpu::detail {

namespace {
/// Deferring costs a second pass over the primitive's pixels; below this many pixels of
/// bounds, its fragments are cheaper shaded at once (they still hide deferred ones).
constexpr std::int64_t kMinDeferredArea = 32;
}  // namespace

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
  run_.reserve(kMaxRun);
  firstQuad_.reserve(kMaxRun + 2);
}

bool VisibilityBuffer::overwrites(const RasterPrimitive& p, const AttachmentSet& attachments) {
  return p.draw->kernels->overwrittenAttachments >= attachments.colorCount;
}

bool VisibilityBuffer::defers(const RasterPrimitive& p, const AttachmentSet& attachments) {
  if (p.draw->kernels->fragmentVisible == nullptr || !overwrites(p, attachments)) return false;
  return std::int64_t(p.maxX - p.minX + 1) * (p.maxY - p.minY + 1) >= kMinDeferredArea;
}

std::uint32_t VisibilityBuffer::add(const RasterPrimitive& primitive, const AttachmentSet& attachments,
                                    std::span<FragmentCounters> countersByDraw) {
  if (run_.size() == kMaxRun) resolve(attachments, countersByDraw);
  run_.push_back(&primitive);
  return static_cast<std::uint32_t>(run_.size());
}

void VisibilityBuffer::record(const QuadBatch& batch, std::uint64_t lanes, std::uint32_t owner) {
  while (lanes) {
    const int lane = std::countr_zero(lanes);
    lanes &= lanes - 1;
    const std::int32_t x = batch.x[lane / 4] + (lane & 1), y = batch.y[lane / 4] + ((lane >> 1) & 1);
    ownerAt(x, y) = owner;
    if (owner == 0) continue;
    if (maxX_ < minX_) {
      minX_ = maxX_ = x;
      minY_ = maxY_ = y;
    } else {
      minX_ = std::min(minX_, x), maxX_ = std::max(maxX_, x);
      minY_ = std::min(minY_, y), maxY_ = std::max(maxY_, y);
    }
  }
}

void VisibilityBuffer::resolve(const AttachmentSet& attachments, std::span<FragmentCounters> countersByDraw) {
  if (run_.empty()) return;
  // Quads are aligned to even pixels, as the rasterizers emit them (tiles start at multiples of 8).
  const std::int32_t x0 = minX_ & ~1, y0 = minY_ & ~1;
  const auto forEachOwnedQuad = [&](auto&& visit) {
    for (std::int32_t y = y0; y <= maxY_; y += 2) {
      for (std::int32_t x = x0; x <= maxX_; x += 2) {
        const std::uint32_t* top = &ownerAt(x, y);
        const std::uint32_t corner[4] = {top[0], top[1], top[stride_], top[stride_ + 1]};
        std::uint8_t done = 0;
        for (int c = 0; c < 4; ++c) {
          if (corner[c] == 0 || (done >> c) & 1) continue;
          std::uint8_t coverage = 0;
          for (int k = c; k < 4; ++k) coverage |= std::uint8_t(corner[k] == corner[c]) << k;
          done |= coverage;
          visit(corner[c], x, y, coverage);
        }
      }
    }
  };
  // A counting sort of the owned quads by owner, so each primitive shades its own in batches.
  firstQuad_.assign(run_.size() + 2, 0u);
  std::size_t total = 0;
  forEachOwnedQuad([&](std::uint32_t owner, std::int32_t, std::int32_t, std::uint8_t) {
    ++firstQuad_[owner + 1];
    ++total;
  });
  for (std::size_t i = 1; i < firstQuad_.size(); ++i) firstQuad_[i] += firstQuad_[i - 1];
  forEachOwnedQuad([&](std::uint32_t owner, std::int32_t x, std::int32_t y, std::uint8_t coverage) {
    quads_[firstQuad_[owner]++] = {x, y, coverage};
  });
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

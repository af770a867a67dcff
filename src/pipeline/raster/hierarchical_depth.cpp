// Hi-Z (see hierarchical_depth.hpp). Block ranges are measured lazily: a block written since
// its last measurement is measured again only when a triangle asks about it.
#include "hierarchical_depth.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "block_rows.hpp"
#include "quad_emitter.hpp"
#include "softgpu/detail/draw_context.hpp"

namespace softgpu::detail {

namespace {

/// The triangle's window depth over a block, as the fragment kernel evaluates it
/// (LaneGeometry), widened by a margin that covers the kernel's float rounding, so that a
/// rejection never depends on it.
struct DepthBounds {
  double lo, hi;
};

DepthBounds blockDepthBounds(const RasterPrimitive& t, std::int32_t x, std::int32_t y) {
  const double x0 = x + 0.5 - t.refX, x1 = x0 + (kBlockSize - 1);
  const double y0 = y + 0.5 - t.refY, y1 = y0 + (kBlockSize - 1);
  const double a = t.depth.a, b = t.depth.b, c = t.depth.c;
  // A plane's extremes over a rectangle lie at its corners.
  const double ax0 = a * x0, ax1 = a * x1, by0 = b * y0, by1 = b * y1;
  double lo = std::min(ax0, ax1) + std::min(by0, by1) + c;
  double hi = std::max(ax0, ax1) + std::max(by0, by1) + c;
  // Each float operation of the kernel errs by half an ulp of its result; 2^-20 of the
  // terms' magnitudes bounds the sum of those errors with room to spare.
  const double margin = (std::max(std::abs(ax0), std::abs(ax1)) + std::max(std::abs(by0), std::abs(by1)) + std::abs(c)) *
                        std::ldexp(1.0, -20);
  const DepthRange& range = depthRangeOf(t);
  lo = std::clamp(lo - margin, double(range.min), double(range.max));
  hi = std::clamp(hi + margin, double(range.min), double(range.max));
  return {lo, hi};
}

}  // namespace

void HierarchicalDepth::begin(const Rect& tile, const Image* depth, bool cleared) {
  tile_ = tile;
  depth_ = depth != nullptr && depth->format() == Format::D32_FLOAT ? depth : nullptr;
  if (!depth_) return;
  blocksX_ = (tile.width + kBlockSize - 1) / kBlockSize;
  const int blocksY = (tile.height + kBlockSize - 1) / kBlockSize;
  Range initial{};
  if (cleared) {
    // Every pixel of the tile holds the stored clear value: the first one's bits.
    float value;
    std::memcpy(&value, depth_->texel(tile.x, tile.y), sizeof value);
    if (!std::isnan(value)) initial = {value, value, true};
  }
  blocks_.assign(static_cast<std::size_t>(blocksX_) * blocksY, initial);
}

bool HierarchicalDepth::appliesTo(const DrawContext& draw) const {
  if (!depth_) return false;
  // Late-tested shaders may write depth, so their fragments' depth is not the plane's.
  if (draw.kernels->fragmentVisible == nullptr || !draw.state->depth.testEnable) return false;
  switch (draw.state->depth.compareOp) {
    case CompareOp::Less: case CompareOp::LessOrEqual: case CompareOp::Greater: case CompareOp::GreaterOrEqual: break;
    default: return false;
  }
  return true;
}

void HierarchicalDepth::measure(Range& range, std::int32_t x, std::int32_t y) const {
  const int columns = std::min(kBlockSize, tile_.x + tile_.width - x);
  const int rows = std::min(kBlockSize, tile_.y + tile_.height - y);
  // The block's rows in lanes: a whole block's straight from the attachment (block_rows.hpp),
  // a partial one's through a buffer in which pixels outside the tile repeat the first one.
  constexpr int kVectors = kBlockSize / kRowsPerVector;
  Lanes v[kVectors];
  if (columns == kBlockSize && rows == kBlockSize) {
    for (int k = 0; k < kVectors; ++k) {
      const std::int32_t row = y + k * kRowsPerVector;
      v[k] = loadRows(reinterpret_cast<const float*>(depth_->texel(x, row)),
                      reinterpret_cast<const float*>(depth_->texel(x, row + kRowsPerVector - 1)));
    }
  } else {
    alignas(64) float texels[kBlockSize * kBlockSize];
    std::fill_n(texels, kBlockSize * kBlockSize, *reinterpret_cast<const float*>(depth_->texel(x, y)));
    for (int r = 0; r < rows; ++r) std::memcpy(texels + r * kBlockSize, depth_->texel(x, y + r), sizeof(float) * columns);
    for (int k = 0; k < kVectors; ++k) v[k] = Lanes(texels + k * kLaneCount, stdx::vector_aligned);
  }
  Lanes nearest = v[0], farthest = v[0];
  auto nan = v[0] != v[0];
  for (int k = 1; k < kVectors; ++k) {
    nan = nan || v[k] != v[k];
    nearest = min(nearest, v[k]);
    farthest = max(farthest, v[k]);
  }
  // A NaN compares false with everything, so no range describes it: never reject.
  if (any(nan)) {
    range = {-INFINITY, INFINITY, true};
    return;
  }
  range = {stdx::hmin(nearest), stdx::hmax(farthest), true};
}

bool HierarchicalDepth::rejects(const RasterPrimitive& t, std::int32_t x, std::int32_t y) {
  Range& range = blocks_[blockIndex(x, y)];
  if (!range.known) measure(range, x, y);
  const DepthBounds d = blockDepthBounds(t, x, y);
  switch (t.draw->state->depth.compareOp) {
    case CompareOp::Less: return d.lo >= range.farthest;
    case CompareOp::LessOrEqual: return d.lo > range.farthest;
    case CompareOp::Greater: return d.hi <= range.nearest;
    case CompareOp::GreaterOrEqual: return d.hi < range.nearest;
    default: return false;
  }
}

}  // namespace softgpu::detail

// Tile bins (src/pipeline/raster/tile_bins.hpp): every tile sees exactly the primitives whose
// pixel bounds touch it, in submission order across chunks, whether they were binned one at a
// time or in batches (where runs of primitives in one tile go in at once), for bounds inside
// one tile, across tile edges, and partly or wholly outside the target.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "pipeline/raster/tile_bins.hpp"

namespace softgpu::detail {
namespace {

constexpr int kWidth = 300, kHeight = 200, kTile = 64;

RasterPrimitive withBounds(int minX, int minY, int maxX, int maxY) {
  RasterPrimitive p;
  p.minX = static_cast<std::int16_t>(minX);
  p.minY = static_cast<std::int16_t>(minY);
  p.maxX = static_cast<std::int16_t>(maxX);
  p.maxY = static_cast<std::int16_t>(maxY);
  return p;
}

/// Small primitives walking along rows (runs in one tile, as a mesh's tiny triangles make),
/// larger ones across tile edges, some past the target's edges (setup bins no empty bounds).
std::vector<RasterPrimitive> primitives(unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<RasterPrimitive> out;
  for (int y = 0; y < kHeight; y += 7)
    for (int x = 0; x < kWidth; x += 3) out.push_back(withBounds(x, y, x + 2, y + 1));
  std::uniform_int_distribution<int> coordinate(-80, 380), size(0, 150);
  for (int i = 0; i < 300; ++i) {
    const int x = coordinate(rng), y = coordinate(rng);
    out.push_back(withBounds(x, y, x + size(rng), y + size(rng) / 3));
  }
  std::shuffle(out.end() - 150, out.end(), rng);
  return out;
}

/// Which primitives each tile lists, by index into `all`, in the order it visits them.
std::vector<std::vector<std::size_t>> binned(const TileBins& bins, const std::vector<RasterPrimitive>& all) {
  std::vector<std::vector<std::size_t>> tiles(static_cast<std::size_t>(bins.tileCount()));
  for (int t = 0; t < bins.tileCount(); ++t)
    bins.forEachPrimitive(t, [&](const RasterPrimitive& p) { tiles[static_cast<std::size_t>(t)].push_back(&p - all.data()); });
  return tiles;
}

/// What a tile must list: the primitives whose bounds meet its square (setup clips bounds to
/// the viewport, so beyond the target only these tests reach), in order.
std::vector<std::vector<std::size_t>> expected(const TileBins& bins, const std::vector<RasterPrimitive>& all) {
  std::vector<std::vector<std::size_t>> tiles(static_cast<std::size_t>(bins.tileCount()));
  for (int t = 0; t < bins.tileCount(); ++t) {
    const Rect r = bins.tileRect(t);
    for (std::size_t i = 0; i < all.size(); ++i) {
      const RasterPrimitive& p = all[i];
      if (p.maxX >= r.x && p.minX < r.x + kTile && p.maxY >= r.y &&
          p.minY < r.y + kTile)
        tiles[static_cast<std::size_t>(t)].push_back(i);
    }
  }
  return tiles;
}

TEST(TileBins, EveryTileListsThePrimitivesTouchingItInOrder) {
  const std::vector<RasterPrimitive> all = primitives(5);
  for (int batch : {1, 3, 8}) {
    SCOPED_TRACE(::testing::Message() << "batches of " << batch);
    TileBins bins;
    bins.configure(kWidth, kHeight, kTile);
    // Three chunks in order, each binned a batch at a time.
    const int first = bins.addChunks(3);
    const std::size_t perChunk = (all.size() + 2) / 3;
    for (int c = 0; c < 3; ++c) {
      const std::size_t begin = std::min(all.size(), c * perChunk), end = std::min(all.size(), begin + perChunk);
      for (std::size_t i = begin; i < end; i += static_cast<std::size_t>(batch)) {
        std::vector<const RasterPrimitive*> group;
        for (std::size_t k = i; k < std::min(end, i + static_cast<std::size_t>(batch)); ++k) group.push_back(&all[k]);
        if (batch == 1) bins.insert(first + c, group[0]);
        else bins.insert(first + c, group.data(), static_cast<int>(group.size()));
      }
    }
    EXPECT_EQ(binned(bins, all), expected(bins, all));
  }
}

}  // namespace
}  // namespace softgpu::detail

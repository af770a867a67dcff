// The bins of sort-middle rendering: the screen split into square tiles, and for each tile
// the setup primitives that touch it, in submission order. The frontend works on chunks of
// primitives in parallel; each chunk has bins of its own, and a tile reads the chunks in
// order, so the order is the submission order whatever thread set up which chunk.
#pragma once

#include <algorithm>
#include <cstdint>
#include <memory>
#include <vector>

#include "runtime/frame_arena.hpp"

#include "softgpu/detail/raster_primitive.hpp"
#include "softgpu/pipeline_state.hpp"

namespace softgpu::detail {

class TileBins {
 public:
  /// Sets the grid for a target size and forgets the chunks (their memory is kept for reuse)
  /// and the record bytes counted.
  void configure(int width, int height, int tileSize);
  /// Forgets the chunks and the record bytes counted, keeping the grid.
  void reset() {
    chunksUsed_ = 0;
    recordBytes_ = 0;
  }
  /// Reserves `count` new chunks after those already used in this pass; returns the first.
  int addChunks(int count);
  /// Storage for the primitives of a chunk, reset with the bins.
  FrameArena& chunkArena(int chunk) { return *arenas_[chunk]; }
  /// Appends the primitive to every tile its pixel bounds touch, in the given chunk.
  void insert(int chunk, const RasterPrimitive* primitive) { insert(chunk, &primitive, 1); }
  /// Appends `count` primitives in their order, as insert does one. Inline: batched setup bins
  /// eight at a time, and most primitives touch one tile, often the one before them did too:
  /// such a run goes into its bin at once.
  void insert(int chunk, const RasterPrimitive* const* primitives, int count) {
    const int shift = tileShift_, lastX = tilesX_ - 1, lastY = tilesY_ - 1, columns = tilesX_;
    Bin* bins = chunks_[chunk].data();
    struct Tiles {
      int x0, x1, y0, y1;
    };
    const auto tilesOf = [&](const RasterPrimitive* p) {
      return Tiles{std::max(0, p->minX >> shift), std::min(lastX, p->maxX >> shift), std::max(0, p->minY >> shift),
                   std::min(lastY, p->maxY >> shift)};
    };
    for (int i = 0; i < count;) {
      const Tiles t = tilesOf(primitives[i]);
      if (t.x0 == t.x1 && t.y0 == t.y1) {
        int end = i + 1;
        for (; end < count; ++end) {
          const Tiles next = tilesOf(primitives[end]);
          if (next.x0 != t.x0 || next.x1 != t.x0 || next.y0 != t.y0 || next.y1 != t.y0) break;
        }
        appendRun(bins[t.y0 * columns + t.x0], primitives + i, end - i);
        i = end;
        continue;
      }
      for (int ty = t.y0; ty <= t.y1; ++ty)
        for (int tx = t.x0; tx <= t.x1; ++tx) append(bins[ty * columns + tx], primitives[i]);
      ++i;
    }
  }

  int tileCount() const { return tilesX_ * tilesY_; }
  /// Counts `bytes` more of setup records in the bins; returns the count since configure().
  std::uint64_t addRecordBytes(std::uint64_t bytes) { return recordBytes_ += bytes; }
  /// Whether no primitive touches the tile.
  bool empty(int tile) const {
    for (int c = 0; c < chunksUsed_; ++c)
      if (!chunks_[c][tile].empty()) return false;
    return true;
  }
  int tileSize() const { return tileSize_; }
  /// Pixel rectangle of a tile, clipped to the target.
  Rect tileRect(int tile) const;

  /// Calls visit(primitive) for the tile's primitives in submission order. The records were
  /// written by the frontend long before and are out of cache; a cursor a few primitives
  /// ahead prefetches them (and the attributes stored after them), hiding the memory latency
  /// that otherwise dominates a bin of small triangles.
  template <class Visit> void forEachPrimitive(int tile, Visit&& visit) const {
    BinCursor ahead{chunks_, chunksUsed_, tile};
    for (int k = 0; k < kPrefetchDistance; ++k) prefetch(ahead.next());
    for (int c = 0; c < chunksUsed_; ++c)
      for (const RasterPrimitive* p : chunks_[c][tile]) {
        prefetch(ahead.next());
        visit(*p);
      }
  }

 private:
  using Bin = std::vector<const RasterPrimitive*>;
  static void append(Bin& bin, const RasterPrimitive* p) {
    bin.push_back(p);
    prefetchNextLine(bin);
  }
  static void appendRun(Bin& bin, const RasterPrimitive* const* run, int count) {
    bin.insert(bin.end(), run, run + count);
    prefetchNextLine(bin);
  }
  /// The bin's storage was last read by the core that rendered the tile: ask for its next
  /// line before the stores reach it (see FrameArena::prefetchForWrite). Only inside the
  /// storage, so as not to take lines of other threads' bins.
  static void prefetchNextLine(const Bin& bin) {
    constexpr std::size_t kPointersPerLine = 64 / sizeof(const RasterPrimitive*);
    if (bin.size() + kPointersPerLine < bin.capacity()) __builtin_prefetch(bin.data() + bin.size() + kPointersPerLine, 1);
  }
  /// Primitives ahead: 16 kept a tiny triangle's first record load from waiting (backend 22.5
  /// -> 21.6 ms for the tiny scene at 1 thread against 4, which session 19 found level with 12
  /// while other costs hid it); the bunny level.
  static constexpr int kPrefetchDistance = 16;
  /// Bytes prefetched per primitive: the record with its varying planes and the start of its
  /// attribute array (a record without varyings has less; what follows is the next record).
  static constexpr int kPrefetchBytes = static_cast<int>(sizeof(RasterPrimitive) + sizeof(VaryingPlanes)) + 64;

  /// Walks a tile's bins across chunks, in submission order.
  struct BinCursor {
    const std::vector<std::vector<Bin>>& chunks;
    int chunksUsed, tile, chunk = 0;
    std::size_t index = 0;
    const RasterPrimitive* next() {
      while (chunk < chunksUsed) {
        const Bin& bin = chunks[chunk][tile];
        if (index < bin.size()) return bin[index++];
        ++chunk;
        index = 0;
      }
      return nullptr;
    }
  };
  static void prefetch(const RasterPrimitive* p) {
    if (p == nullptr) return;
    const char* bytes = reinterpret_cast<const char*>(p);
    for (int offset = 0; offset < kPrefetchBytes; offset += 64) __builtin_prefetch(bytes + offset);
  }

  int width_ = 0, height_ = 0, tileSize_ = 64, tileShift_ = 6;
  int tilesX_ = 0, tilesY_ = 0;
  int chunksUsed_ = 0;
  std::uint64_t recordBytes_ = 0;
  std::vector<std::vector<Bin>> chunks_;  // [chunk][tile]
  std::vector<std::unique_ptr<FrameArena>> arenas_;                      // [chunk]
};

}  // namespace softgpu::detail

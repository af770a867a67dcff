// Tile memory, as GPU tilers have it on chip: while a worker renders a tile, the tile's
// texels of every attachment live in small images of the worker's own (a 64x64 RGBA8 tile is
// 16 KiB, so color and depth stay in the core's cache), not in the attachments. A tile
// begins with the pass's load ops (the clear written into tile memory, or the attachment's
// texels copied in) and ends by writing the tile back once, with streaming stores for large
// attachments. In place, the clear of each 256-byte tile row would first read the line from
// memory (a write miss reads before it writes), at the latency of a miss per row and page.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "softgpu/command_buffer.hpp"
#include "softgpu/detail/fragment_batch.hpp"
#include "softgpu/image.hpp"

namespace softgpu::detail {

class TileMemory {
 public:
  /// Makes the tile images of a pass's attachments, before its tiles begin.
  void prepare(const AttachmentSet& target, int tileSize);
  /// Loads `tile` of the target's attachments into tile memory: aspects the pass clears are
  /// cleared there, the others copied in. Returns the attachments the tile's kernels use,
  /// addressed in the target's pixel coordinates.
  const AttachmentSet& begin(const AttachmentSet& target, const Rect& tile, int tileSize, const ClearValues& clear,
                             const StoreOps& store);
  /// Writes the tile back to the target's attachments whose store op is Store.
  void end();

  /// A tile that nothing is drawn to, without tile memory: what the pass clears and stores is
  /// cleared in the attachments themselves (streaming stores for large ones), the rest keeps
  /// its texels.
  static void clearInPlace(const AttachmentSet& target, const Rect& tile, const ClearValues& clear,
                           const StoreOps& store);

 private:
  /// A tile image shaped like `attachment` (format, samples) and not yet taken by this tile
  /// (`taken`: bits of pool_), from the pool or new: passes with other formats (a G-buffer,
  /// then a lighting pass) reuse the images of earlier ones, so frames allocate nothing.
  Image& acquire(const Image& attachment, int tileSize, std::uint64_t& taken);

  AttachmentSet target_, tile_;
  StoreOps store_;
  Rect rect_{};
  std::vector<std::unique_ptr<Image>> pool_;
};

}  // namespace softgpu::detail

// The backend of one tile: the pass's load ops into the worker's tile memory, every binned
// primitive in submission order rasterized into quads and shaded there, then the tile
// written back. One worker owns a tile, so no pixel is touched twice at once and the result
// is the same for any number of workers.
#pragma once

#include <span>

#include "softgpu/command_buffer.hpp"
#include "softgpu/detail/fragment_batch.hpp"
#include "quad_emitter.hpp"
#include "tile_bins.hpp"

namespace softgpu::detail {

/// `target`: the pass's attachments; `countersByDraw` is indexed by DrawContext::drawIndex;
/// `state` is the worker's, reused from tile to tile (its tile memory prepared for `target`).
void renderTile(const TileBins& bins, int tile, const AttachmentSet& target, const ClearValues& clear,
                const StoreOps& store, std::span<FragmentCounters> countersByDraw, TileState& state);

}  // namespace softgpu::detail

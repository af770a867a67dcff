// The backend of one tile: clear, then every binned primitive in submission order
// rasterized into quads and shaded. One worker owns a tile, so no pixel is touched twice
// at once and the result is the same for any number of workers.
#pragma once

#include <span>

#include "softgpu/command_buffer.hpp"
#include "softgpu/detail/fragment_batch.hpp"
#include "quad_emitter.hpp"
#include "tile_bins.hpp"

namespace softgpu::detail {

/// `countersByDraw` is indexed by DrawContext::drawIndex; `state` is the worker's, reused
/// from tile to tile.
void renderTile(const TileBins& bins, int tile, const AttachmentSet& attachments, const ClearValues& clear,
                std::span<FragmentCounters> countersByDraw, TileState& state);

}  // namespace softgpu::detail

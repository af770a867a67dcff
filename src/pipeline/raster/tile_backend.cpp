// The per-tile backend (see tile_backend.hpp).
#include "tile_backend.hpp"

#include "rasterizers.hpp"

namespace softgpu::detail {

void renderTile(const TileBins& bins, int tile, const AttachmentSet& target, const ClearValues& clear,
                const StoreOps& store, std::span<FragmentCounters> countersByDraw, TileState& state) {
  const Rect rect = bins.tileRect(tile);
  if (bins.empty(tile)) {
    // Nothing to draw: no tile memory, only the pass's clears (the rest keeps its texels).
    TileMemory::clearInPlace(target, rect, clear, store);
    return;
  }
  const AttachmentSet& attachments = state.memory.begin(target, rect, bins.tileSize(), clear, store);
  // Hi-Z keeps per-pixel depth ranges: off for multisampled targets.
  state.hiZ.begin(rect, attachments.samples > 1 ? nullptr : attachments.depth, clear.depth.has_value());
  state.visibility.begin(rect);

  bins.forEachPrimitive(tile, [&](const RasterPrimitive& prim) {
    FragmentCounters& counters = countersByDraw[prim.draw->drawIndex];
    std::uint32_t owner = 0;
    if (state.hiddenSurfaceRemoval && VisibilityBuffer::defers(prim, attachments)) {
      owner = state.visibility.add(prim, attachments, countersByDraw);
    } else if (!VisibilityBuffer::overwrites(prim, attachments)) {
      // It reads what earlier fragments left (blending, write masks): they must be shaded first.
      state.visibility.resolve(attachments, countersByDraw);
    }
    QuadEmitter emitter(prim, attachments, counters, state, owner);
    switch (prim.kind) {
      case PrimitiveKind::Triangle: rasterizeTriangle(prim, rect, emitter); break;
      case PrimitiveKind::Line: rasterizeLine(prim, rect, emitter); break;
      case PrimitiveKind::Point: rasterizePoint(prim, rect, emitter); break;
    }
  });
  state.visibility.resolve(attachments, countersByDraw);
  state.memory.end();
}

}  // namespace softgpu::detail

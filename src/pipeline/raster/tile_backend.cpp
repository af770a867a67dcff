// The per-tile backend (see tile_backend.hpp).
#include "tile_backend.hpp"

#include "mixed_quad_emitter.hpp"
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

  DrawInTile draw;
  MixedQuadEmitter mixed(attachments, state);
  bins.forEachPrimitive(tile, [&](const RasterPrimitive& prim) {
    if (prim.draw != draw.draw) draw.select(*prim.draw, attachments, state);
    FragmentCounters& counters = countersByDraw[prim.draw->drawIndex];
    if (mixed.accepts(prim, draw)) {
      mixed.emit(prim, setUpQuadWindowInTile(prim, rect), draw, counters);
      return;
    }
    mixed.flush();  // what follows sees the batch's fragments
    std::uint32_t owner = 0;
    if (draw.mayDefer && VisibilityBuffer::largeEnough(prim)) {
      owner = state.visibility.add(prim, attachments, countersByDraw);
    } else if (!draw.overwrites) {
      // It reads what earlier fragments left (blending, write masks): they must be shaded first.
      state.visibility.resolve(attachments, countersByDraw);
    }
    QuadEmitter emitter(prim, draw, attachments, counters, state, owner);
    switch (prim.kind) {
      case PrimitiveKind::Triangle: rasterizeTriangle(prim, rect, emitter); break;
      case PrimitiveKind::Line: rasterizeLine(prim, rect, emitter); break;
      case PrimitiveKind::Point: rasterizePoint(prim, rect, emitter); break;
    }
  });
  mixed.flush();
  state.visibility.resolve(attachments, countersByDraw);
  state.memory.end();
}

}  // namespace softgpu::detail

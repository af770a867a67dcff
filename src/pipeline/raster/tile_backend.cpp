// The per-tile backend (see tile_backend.hpp).
#include "tile_backend.hpp"

#include <algorithm>
#include <cstring>

#include "rasterizers.hpp"

namespace softgpu::detail {

namespace {

void clearRect(Image& image, const Rect& r, const vec4& value) {
  const std::size_t bpp = bytesPerTexel(image.format());
  std::byte texel[16];
  encodeColor(image.format(), value, texel);
  // Fill the first row texel by texel, then copy that row: one memcpy per row (of every
  // sample plane).
  std::byte* first = image.texel(r.x, r.y);
  for (int x = 0; x < r.width; ++x) std::memcpy(first + x * bpp, texel, bpp);
  for (int s = 0; s < image.samples(); ++s)
    for (int y = r.y; y < r.y + r.height; ++y)
      if (s > 0 || y > r.y) std::memcpy(image.texel(r.x, y, s), first, r.width * bpp);
}

/// Clears the depth and/or stencil aspect of a depth attachment's rectangle (Vulkan clears
/// each aspect by its own load op, so one may be cleared while the other is loaded).
void clearDepthStencilRect(Image& image, const Rect& r, const ClearValues& clear) {
  const Format f = image.format();
  const bool depth = clear.depth.has_value(), stencil = clear.stencil.has_value() && hasStencil(f);
  if (!depth && !stencil) return;
  const float depthValue = clear.depth.value_or(0.0f);
  const auto stencilValue = static_cast<std::uint8_t>(clear.stencil.value_or(0));
  if (depth && (stencil || !hasStencil(f))) {  // whole texels: one memcpy per row
    std::byte texel[16]{};
    encodeDepth(f, depthValue, texel);
    encodeStencil(f, stencilValue, texel);
    const std::size_t bpp = bytesPerTexel(f);
    std::byte* first = image.texel(r.x, r.y);
    for (int x = 0; x < r.width; ++x) std::memcpy(first + x * bpp, texel, bpp);
    for (int s = 0; s < image.samples(); ++s)  // every sample plane
      for (int y = r.y; y < r.y + r.height; ++y)
        if (s > 0 || y > r.y) std::memcpy(image.texel(r.x, y, s), first, r.width * bpp);
    return;
  }
  for (int s = 0; s < image.samples(); ++s)
    for (int y = r.y; y < r.y + r.height; ++y)
      for (int x = r.x; x < r.x + r.width; ++x) {
        if (depth) encodeDepth(f, depthValue, image.texel(x, y, s));
        if (stencil) encodeStencil(f, stencilValue, image.texel(x, y, s));
      }
}

}  // namespace

void renderTile(const TileBins& bins, int tile, const AttachmentSet& attachments, const ClearValues& clear,
                std::span<FragmentCounters> countersByDraw, TileState& state) {
  const Rect rect = bins.tileRect(tile);
  for (int a = 0; a < attachments.colorCount; ++a)
    if (clear.color[a] && attachments.color[a]) clearRect(*attachments.color[a], rect, *clear.color[a]);
  if (attachments.depth) clearDepthStencilRect(*attachments.depth, rect, clear);
  // Hi-Z keeps per-pixel depth ranges: off for multisampled targets.
  state.hiZ.begin(rect, attachments.samples > 1 ? nullptr : attachments.depth);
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
}

}  // namespace softgpu::detail

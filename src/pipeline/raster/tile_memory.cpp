// Tile memory (see tile_memory.hpp).
#include "tile_memory.hpp"

#include <cstring>

#include "runtime/streaming_copy.hpp"

namespace softgpu::detail {

namespace {

/// Attachments at least this large are written back with streaming stores: they do not fit
/// in cache, so a regular store would first read each line only to overwrite it.
constexpr std::size_t kStreamingBytes = std::size_t{4} << 20;

/// Copies the texels of rectangle r (every sample plane) from one image to another; both
/// address r in the same pixel coordinates.
void copyRect(const Image& from, Image& to, const Rect& r, bool streaming) {
  const std::size_t bytes = static_cast<std::size_t>(r.width) * from.texelSize();
  for (int s = 0; s < from.samples(); ++s)
    for (int y = r.y; y < r.y + r.height; ++y) {
      if (streaming) streamingCopy(to.texel(r.x, y, s), from.texel(r.x, y, s), bytes);
      else std::memcpy(to.texel(r.x, y, s), from.texel(r.x, y, s), bytes);
    }
}

/// Whether stores to the image should bypass the cache.
bool streams(const Image& image) { return image.bytes().size() >= kStreamingBytes; }

/// Sets every texel of rectangle r (every sample plane) to the encoded `texel`: the first row
/// texel by texel, then copies of that row.
void fillRect(Image& image, const Rect& r, const std::byte* texel, bool streaming = false) {
  const std::size_t bpp = image.texelSize();
  std::byte* first = image.texel(r.x, r.y);
  for (int x = 0; x < r.width; ++x) std::memcpy(first + x * bpp, texel, bpp);
  for (int s = 0; s < image.samples(); ++s)
    for (int y = r.y; y < r.y + r.height; ++y) {
      if (s == 0 && y == r.y) continue;
      if (streaming) streamingCopy(image.texel(r.x, y, s), first, r.width * bpp);
      else std::memcpy(image.texel(r.x, y, s), first, r.width * bpp);
    }
}

void clearRect(Image& image, const Rect& r, const vec4& value, bool streaming = false) {
  std::byte texel[16];
  encodeColor(image.format(), value, texel);
  fillRect(image, r, texel, streaming);
}

/// Clears the depth and/or stencil aspect of a depth attachment's rectangle (Vulkan clears
/// each aspect by its own load op, so one may be cleared while the other is loaded).
void clearDepthStencilRect(Image& image, const Rect& r, const ClearValues& clear, bool streaming = false) {
  const Format f = image.format();
  const bool depth = clear.depth.has_value(), stencil = clear.stencil.has_value() && hasStencil(f);
  if (!depth && !stencil) return;
  const float depthValue = clear.depth.value_or(0.0f);
  const auto stencilValue = static_cast<std::uint8_t>(clear.stencil.value_or(0));
  if (depth && (stencil || !hasStencil(f))) {  // whole texels
    std::byte texel[16]{};
    encodeDepth(f, depthValue, texel);
    encodeStencil(f, stencilValue, texel);
    fillRect(image, r, texel, streaming);
    return;
  }
  for (int s = 0; s < image.samples(); ++s)
    for (int y = r.y; y < r.y + r.height; ++y)
      for (int x = r.x; x < r.x + r.width; ++x) {
        if (depth) encodeDepth(f, depthValue, image.texel(x, y, s));
        if (stencil) encodeStencil(f, stencilValue, image.texel(x, y, s));
      }
}

/// Whether the pass's load ops leave some aspect of the depth attachment as it was.
bool loadsDepthAttachment(const Image& depth, const ClearValues& clear) {
  return !clear.depth.has_value() || (hasStencil(depth.format()) && !clear.stencil.has_value());
}

}  // namespace

Image& TileMemory::acquire(const Image& attachment, int tileSize, std::uint64_t& taken) {
  for (std::size_t i = 0; i < pool_.size(); ++i) {
    Image& image = *pool_[i];
    if (!((taken >> i) & 1u) && image.format() == attachment.format() && image.samples() == attachment.samples() &&
        image.width() == tileSize) {
      taken |= std::uint64_t{1} << i;
      return image;
    }
  }
  pool_.push_back(std::make_unique<Image>(attachment.format(), tileSize, tileSize, attachment.samples()));
  taken |= std::uint64_t{1} << (pool_.size() - 1);
  return *pool_.back();
}

void TileMemory::prepare(const AttachmentSet& target, int tileSize) {
  // A pass takes at most kMaxColorAttachments + 1 images, so 64 bits of `taken` always cover
  // the images it could need; a pool grown past them by many formats starts over.
  if (pool_.size() > 64 - (kMaxColorAttachments + 1)) pool_.clear();
  std::uint64_t taken = 0;
  for (int a = 0; a < target.colorCount; ++a)
    if (target.color[a]) acquire(*target.color[a], tileSize, taken);
  if (target.depth) acquire(*target.depth, tileSize, taken);
}

const AttachmentSet& TileMemory::begin(const AttachmentSet& target, const Rect& tile, int tileSize,
                                       const ClearValues& clear, const StoreOps& store) {
  target_ = target;
  store_ = store;
  tile_ = target;
  rect_ = tile;
  tile_.height = tileSize;  // the rows of one sample plane of a tile image
  std::uint64_t taken = 0;
  for (int a = 0; a < target.colorCount; ++a) {
    if (!target.color[a]) continue;
    Image& image = acquire(*target.color[a], tileSize, taken);
    image.setOrigin(tile.x, tile.y);
    if (clear.color[a]) clearRect(image, tile, *clear.color[a]);
    else copyRect(*target.color[a], image, tile, false);
    tile_.color[a] = &image;
  }
  if (target.depth) {
    Image& image = acquire(*target.depth, tileSize, taken);
    image.setOrigin(tile.x, tile.y);
    if (loadsDepthAttachment(*target.depth, clear)) copyRect(*target.depth, image, tile, false);
    clearDepthStencilRect(image, tile, clear);
    tile_.depth = &image;
  }
  return tile_;
}

void TileMemory::end() {
  bool streamed = false;
  const auto store = [&](const Image& image, Image& attachment) {
    const bool streaming = streams(attachment);
    copyRect(image, attachment, rect_, streaming);
    streamed |= streaming;
  };
  for (int a = 0; a < target_.colorCount; ++a)
    if (target_.color[a] && store_.color[a] == StoreOp::Store) store(*tile_.color[a], *target_.color[a]);
  if (target_.depth && store_.depth == StoreOp::Store) store(*tile_.depth, *target_.depth);
  if (streamed) finishStreamingStores();
}

void TileMemory::clearInPlace(const AttachmentSet& target, const Rect& tile, const ClearValues& clear,
                              const StoreOps& store) {
  bool streamed = false;
  for (int a = 0; a < target.colorCount; ++a) {
    if (!target.color[a] || !clear.color[a] || store.color[a] != StoreOp::Store) continue;
    const bool streaming = streams(*target.color[a]);
    clearRect(*target.color[a], tile, *clear.color[a], streaming);
    streamed |= streaming;
  }
  if (target.depth && store.depth == StoreOp::Store) {
    const bool streaming = streams(*target.depth);
    clearDepthStencilRect(*target.depth, tile, clear, streaming);
    streamed |= streaming;
  }
  if (streamed) finishStreamingStores();
}

}  // namespace softgpu::detail

// Texture storage: validation of the description, the tiled (4x4 block) or linear layout of
// each level, upload and readback of linear rows (see include/softgpu/texture.hpp).
#include "softgpu/texture.hpp"

#include <algorithm>
#include <bit>
#include <cstring>
#include <string>

#include "softgpu/error.hpp"

namespace softgpu {

namespace {

std::string sizeText(const TextureDesc& d) {
  return std::to_string(d.width) + "x" + std::to_string(d.height) + "x" + std::to_string(d.depth) + ", " +
         std::to_string(d.layers) + " layer(s)";
}

bool validType(TextureType t) { return static_cast<unsigned>(t) <= static_cast<unsigned>(TextureType::CubeArray); }

void validate(const TextureDesc& d) {
  if (!validType(d.type)) throw ApiError("Texture: unknown texture type " + std::to_string(int(d.type)));
  if (d.layout != TextureLayout::Tiled && d.layout != TextureLayout::Linear)
    throw ApiError("Texture: unknown layout " + std::to_string(int(d.layout)));
  (void)bytesPerTexel(d.format);  // throws for an unknown format
  const bool is3D = d.type == TextureType::Tex3D;
  const int maxDim = is3D ? Texture::kMax3DDimension : Texture::kMaxDimension;
  if (d.width < 1 || d.height < 1 || d.depth < 1 || d.width > maxDim || d.height > maxDim || d.depth > maxDim ||
      d.layers < 1 || d.layers > Texture::kMaxLayers)
    throw ApiError("Texture: size " + sizeText(d) + " is outside 1.." + std::to_string(maxDim) + " (layers 1.." +
                   std::to_string(Texture::kMaxLayers) + ")");
  const bool oneD = d.type == TextureType::Tex1D || d.type == TextureType::Tex1DArray;
  if (oneD && d.height != 1) throw ApiError("Texture: a 1D texture has height 1, not " + std::to_string(d.height));
  if (!is3D && d.depth != 1) throw ApiError("Texture: only 3D textures have a depth (got " + std::to_string(d.depth) + ")");
  const bool array = d.type == TextureType::Tex1DArray || d.type == TextureType::Tex2DArray;
  if ((d.type == TextureType::Tex1D || d.type == TextureType::Tex2D || is3D) && d.layers != 1)
    throw ApiError("Texture: a non-array texture has 1 layer, not " + std::to_string(d.layers));
  if (d.type == TextureType::Cube && d.layers != 6) throw ApiError("Texture: a cube has 6 layers, not " + std::to_string(d.layers));
  if (d.type == TextureType::CubeArray && d.layers % 6 != 0)
    throw ApiError("Texture: a cube array has a multiple of 6 layers, not " + std::to_string(d.layers));
  if ((d.type == TextureType::Cube || d.type == TextureType::CubeArray) && d.width != d.height)
    throw ApiError("Texture: cube faces are square, not " + sizeText(d));
  if (is3D && isDepthFormat(d.format)) throw ApiError("Texture: depth formats cannot be 3D textures");
  (void)array;
  const int full = Texture::fullMipCount(d.width, d.height, d.depth);
  if (d.levels < 0 || d.levels > full)
    throw ApiError("Texture: " + std::to_string(d.levels) + " mip levels for " + sizeText(d) + " (at most " +
                   std::to_string(full) + ", 0 = all)");
}

int mipSize(int base, int level) { return std::max(1, base >> level); }

}  // namespace

int Texture::fullMipCount(int width, int height, int depth) {
  const unsigned largest = static_cast<unsigned>(std::max({width, height, depth, 1}));
  return static_cast<int>(std::bit_width(largest));
}

Texture::Texture(const TextureDesc& desc) : desc_(desc) {
  validate(desc_);
  if (desc_.levels == 0) desc_.levels = fullMipCount(desc_.width, desc_.height, desc_.depth);
  texelSize_ = bytesPerTexel(desc_.format);
  std::size_t total = 0;
  for (int level = 0; level < desc_.levels; ++level) {
    const std::size_t w = width(level), h = height(level);
    const std::size_t texels = tiled() ? ((w + 3) / 4) * ((h + 3) / 4) * 16 : w * h;
    const std::size_t stride = texels * texelSize_;
    const std::size_t slices = static_cast<std::size_t>(depth(level)) * desc_.layers;
    levelOffset_.push_back(total);
    sliceStride_.push_back(stride);
    total += stride * slices;
    if (total > kMaxBytes)
      throw ApiError("Texture: " + sizeText(desc_) + " of " + std::string(formatName(desc_.format)) +
                     " needs more than " + std::to_string(kMaxBytes >> 20) + " MiB");
  }
  for (int level = 0; level < desc_.levels; ++level) {
    table_.offset[level] = static_cast<std::int32_t>(levelOffset_[level]);
    table_.width[level] = width(level);
    table_.height[level] = height(level);
    table_.depth[level] = depth(level);
    table_.blocksPerRow[level] = (width(level) + 3) / 4;
    table_.sliceStride[level] = static_cast<std::int32_t>(sliceStride_[level]);
  }
  // A spare texel past the end: lanes of the kernels may load a whole 32-bit word.
  data_.assign(total + 16, std::byte{0});
}

int Texture::width(int level) const { return mipSize(desc_.width, level); }
int Texture::height(int level) const { return mipSize(desc_.height, level); }
int Texture::depth(int level) const { return desc_.type == TextureType::Tex3D ? mipSize(desc_.depth, level) : 1; }

TextureLevelView Texture::levelView(int level) const {
  TextureLevelView v;
  v.base = data_.data() + levelOffset_[level];
  v.width = width(level);
  v.height = height(level);
  v.depth = depth(level);
  v.blocksPerRow = (v.width + 3) / 4;
  v.texelSize = static_cast<int>(texelSize_);
  v.tiled = tiled();
  v.sliceStride = sliceStride_[level];
  return v;
}

void Texture::checkLevelLayer(int level, int layer, const char* what) const {
  if (data_.empty()) throw ApiError(std::string("Texture::") + what + ": empty texture");
  if (level < 0 || level >= desc_.levels)
    throw ApiError(std::string("Texture::") + what + ": level " + std::to_string(level) + " outside 0.." +
                   std::to_string(desc_.levels - 1));
  if (layer < 0 || layer >= desc_.layers)
    throw ApiError(std::string("Texture::") + what + ": layer " + std::to_string(layer) + " outside 0.." +
                   std::to_string(desc_.layers - 1));
}

const std::byte* Texture::texelPointer(int level, int slice, int x, int y) const {
  const TextureLevelView v = levelView(level);
  return v.base + slice * v.sliceStride + v.texelIndex(x, y) * texelSize_;
}
std::byte* Texture::texelPointer(int level, int slice, int x, int y) {
  return const_cast<std::byte*>(std::as_const(*this).texelPointer(level, slice, x, y));
}

void Texture::upload(int level, int layer, std::span<const std::byte> texels) {
  checkLevelLayer(level, layer, "upload");
  const int w = width(level), h = height(level), d = depth(level);
  const std::size_t row = static_cast<std::size_t>(w) * texelSize_;
  const std::size_t expected = row * h * d;
  if (texels.size() != expected)
    throw ApiError("Texture::upload: " + std::to_string(texels.size()) + " bytes for level " + std::to_string(level) +
                   " (" + std::to_string(w) + "x" + std::to_string(h) + "x" + std::to_string(d) + " of " +
                   std::string(formatName(desc_.format)) + " = " + std::to_string(expected) + " bytes)");
  const std::byte* src = texels.data();
  for (int z = 0; z < d; ++z) {
    const int slice = layer * d + z;
    for (int y = 0; y < h; ++y, src += row) {
      if (!tiled()) {
        std::memcpy(texelPointer(level, slice, 0, y), src, row);
        continue;
      }
      for (int x = 0; x < w; x += 4)  // a block row of up to 4 texels is contiguous
        std::memcpy(texelPointer(level, slice, x, y), src + x * texelSize_, std::min(4, w - x) * texelSize_);
    }
  }
}

void Texture::upload(int level, int layer, const Image& image) {
  checkLevelLayer(level, layer, "upload");
  if (image.format() != desc_.format || image.width() != width(level) || image.height() != height(level) ||
      depth(level) != 1)
    throw ApiError("Texture::upload: image " + std::to_string(image.width()) + "x" + std::to_string(image.height()) +
                   " " + std::string(formatName(image.format())) + " does not match level " + std::to_string(level) +
                   " (" + std::to_string(width(level)) + "x" + std::to_string(height(level)) + " " +
                   std::string(formatName(desc_.format)) + ")");
  upload(level, layer, image.bytes());
}

std::vector<std::byte> Texture::readback(int level, int layer) const {
  checkLevelLayer(level, layer, "readback");
  const int w = width(level), h = height(level), d = depth(level);
  const std::size_t row = static_cast<std::size_t>(w) * texelSize_;
  std::vector<std::byte> out(row * h * d);
  std::byte* dst = out.data();
  for (int z = 0; z < d; ++z)
    for (int y = 0; y < h; ++y, dst += row)
      for (int x = 0; x < w; x += 4) {
        const int run = tiled() ? std::min(4, w - x) : w;
        std::memcpy(dst + x * texelSize_, texelPointer(level, layer * d + z, x, y), run * texelSize_);
        if (!tiled()) break;
      }
  return out;
}

vec4 Texture::readTexel(int level, int layer, int x, int y, int z) const {
  checkLevelLayer(level, layer, "readTexel");
  if (x < 0 || y < 0 || z < 0 || x >= width(level) || y >= height(level) || z >= depth(level))
    throw ApiError("Texture::readTexel: texel (" + std::to_string(x) + ", " + std::to_string(y) + ", " +
                   std::to_string(z) + ") outside level " + std::to_string(level));
  return decodeColor(desc_.format, texelPointer(level, layer * depth(level) + z, x, y));
}

}  // namespace softgpu

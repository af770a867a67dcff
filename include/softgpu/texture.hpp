// Textures: sampled images of the types of Vulkan's VkImageViewType (1D, 2D, 3D, cube and
// their arrays) with mip chains, in a tiled layout behind the API. The application uploads
// and reads back linear rows per level and layer; shaders read them through the functions of
// texture_functions.hpp. Row 0 of a level is texel row 0 (t = 0, the top of an uploaded Image).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "softgpu/detail/huge_page_allocator.hpp"
#include "softgpu/format.hpp"
#include "softgpu/image.hpp"
#include "softgpu/math/vec.hpp"

namespace softgpu {

/// The view types of Vulkan (VkImageViewType). Cube faces are layers in Vulkan's face order
/// +X, -X, +Y, -Y, +Z, -Z; a cube array has 6 layers per cube.
enum class TextureType : std::uint8_t { Tex1D, Tex1DArray, Tex2D, Tex2DArray, Tex3D, Cube, CubeArray };

/// How the texels of a level are ordered in memory. Tiled (the default) stores 4x4 blocks of
/// texels contiguously (one 64-byte cache line for RGBA8), so that a bilinear footprint and a
/// quad's neighbours stay in a few lines whichever direction the texture is walked; Linear is
/// row by row, kept for comparison (docs/performance.md).
enum class TextureLayout : std::uint8_t { Tiled, Linear };

struct TextureDesc {
  TextureType type = TextureType::Tex2D;
  Format format = Format::RGBA8_UNORM;
  int width = 1;
  int height = 1;   ///< 1 for 1D types
  int depth = 1;    ///< 3D only
  /// Array layers: for arrays the layer count, for CubeArray the number of cubes times 6,
  /// Cube has 6; 1 otherwise.
  int layers = 1;
  /// Mip levels; 0 means the full chain down to 1x1(x1): 1 + floor(log2(max dimension)).
  int levels = 1;
  TextureLayout layout = TextureLayout::Tiled;
};

/// The texels of one level as the sampling kernels address them.
struct TextureLevelView {
  const std::byte* base = nullptr;  ///< first texel of layer (or 3D slice) 0
  int width = 1, height = 1, depth = 1;
  int blocksPerRow = 1;             ///< tiled: 4x4 blocks per row of blocks
  int texelSize = 4;
  bool tiled = true;
  std::size_t sliceStride = 0;      ///< bytes from one layer or 3D slice to the next

  /// Index of texel (x, y) within a slice: 4x4 blocks row by row, texels row by row inside a
  /// block; or plain rows for the linear layout.
  std::size_t texelIndex(int x, int y) const {
    if (!tiled) return static_cast<std::size_t>(y) * width + x;
    return (static_cast<std::size_t>(y >> 2) * blocksPerRow + (x >> 2)) * 16 + ((y & 3) << 2) + (x & 3);
  }
};

/// Per-level addressing numbers in arrays indexed by level, so that SIMD lanes at different
/// levels can look theirs up (gather) in the sampling kernels. Offsets are in bytes.
struct TextureLevelTable {
  static constexpr int kMaxLevels = 16;
  std::array<std::int32_t, kMaxLevels> offset{}, width{}, height{}, depth{}, blocksPerRow{}, sliceStride{};
};

class Texture {
 public:
  /// Largest 1D/2D/cube width or height, 3D dimension and array layer count.
  static constexpr int kMaxDimension = 16384;
  static constexpr int kMax3DDimension = 2048;
  static constexpr int kMaxLayers = 2048;
  /// Largest total storage (all levels and layers); a larger texture is refused rather than
  /// allocated. It keeps every byte offset in 32 bits for the SIMD kernels.
  static constexpr std::size_t kMaxBytes = (std::size_t(1) << 31) - 64;

  Texture() = default;
  /// Validates the description (ApiError for bad sizes, level counts, depth formats on 3D,
  /// non-square cubes, ...) and allocates zeroed texels.
  explicit Texture(const TextureDesc& desc);

  const TextureDesc& desc() const { return desc_; }
  TextureType type() const { return desc_.type; }
  Format format() const { return desc_.format; }
  int levels() const { return desc_.levels; }
  int layers() const { return desc_.layers; }
  /// Size of a level: max(1, base >> level) per dimension (height 1 for 1D, depth 1 unless 3D).
  int width(int level = 0) const;
  int height(int level = 0) const;
  int depth(int level = 0) const;

  /// Full mip chain length for a base size: 1 + floor(log2(max(w, h, d))).
  static int fullMipCount(int width, int height, int depth = 1);

  /// Uploads tightly packed texels in the texture's format, rows top (t = 0) first, for one
  /// level and one layer (3D: all slices of the level, slice 0 first). The size must match.
  void upload(int level, int layer, std::span<const std::byte> texels);
  /// Uploads an image of the same format and the level's size.
  void upload(int level, int layer, const Image& image);
  /// Texels of one level and layer (3D: all slices), tightly packed rows, as upload takes them.
  std::vector<std::byte> readback(int level, int layer) const;
  /// One texel decoded to linear RGBA (z is the 3D slice, ignored otherwise).
  vec4 readTexel(int level, int layer, int x, int y, int z = 0) const;

  /// Fills levels 1.. from level 0 with a box filter, per layer: 2x2(x2) averages, and the
  /// 3-tap weights of an exact box for odd sizes, so every source texel weighs the same. sRGB
  /// texels are decoded to linear, filtered and re-encoded; depth formats filter as depth.
  void generateMipmaps();

  /// The kernel view of a level; layer/slice addressing through sliceStride.
  TextureLevelView levelView(int level) const;
  bool tiled() const { return desc_.layout == TextureLayout::Tiled; }
  const TextureLevelTable& levelTable() const { return table_; }
  /// Start of the texel storage (level offsets in levelTable() are relative to it).
  const std::byte* data() const { return data_.data(); }

 private:
  std::byte* texelPointer(int level, int slice, int x, int y);
  const std::byte* texelPointer(int level, int slice, int x, int y) const;
  void checkLevelLayer(int level, int layer, const char* what) const;

  TextureDesc desc_;
  std::size_t texelSize_ = 4;
  std::vector<std::size_t> levelOffset_;   // bytes, per level
  std::vector<std::size_t> sliceStride_;   // bytes, per level
  TextureLevelTable table_;
  std::vector<std::byte, detail::HugePageAllocator<std::byte>> data_;
};

}  // namespace softgpu

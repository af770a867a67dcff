// Image files to and from softgpu::Image: reading PNG, JPEG, TGA, BMP, Radiance HDR (through
// stb_image) and OpenEXR (through the OpenEXR library), writing PNG (8 or 16 bits per channel,
// through libpng) and OpenEXR (half or float channels). Files and images both have row 0 at
// the top. Every failure throws IoError naming the file; no input file can crash the reader,
// and no header can make it allocate more than ImageLoadOptions::maxBytes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string_view>
#include <vector>

#include "softgpu/image.hpp"
#include "softgpu/io/io_error.hpp"

namespace softgpu {

/// What a file's bytes are, found from its first bytes when reading (not from its name).
enum class ImageFileFormat : std::uint8_t { Png, Jpeg, Tga, Bmp, Hdr, Exr };

std::string_view imageFileFormatName(ImageFileFormat format);

struct ImageLoadOptions {
  /// The color values of an 8- or 16-bit file (PNG, JPEG, TGA, BMP) are sRGB-encoded, as in most
  /// such files of colors (textures, photos): 8-bit files then load as RGBA8_SRGB (decoded to
  /// linear when read or sampled) and 16-bit PNGs decode RGB to linear floats. Off: RGBA8_UNORM
  /// and the stored values as they are (for data such as normal maps). HDR and EXR files hold
  /// linear values and ignore this.
  bool srgb = false;
  /// Upper bound on the decoded pixels (the resulting Image) and on the file's size, checked
  /// against the file's header before anything is decoded or allocated. Width and height are
  /// also bounded by Image::kMaxDimension.
  std::size_t maxBytes = std::size_t{1} << 30;
};

/// Reads an image file. Formats and the Image they give:
///   PNG, JPEG, TGA, BMP with 8 bits per channel -> RGBA8_UNORM (RGBA8_SRGB with options.srgb);
///   PNG with 16 bits per channel -> RGBA32_FLOAT, each value v / 65535 (sRGB-decoded with srgb);
///   Radiance HDR (.hdr, RGBE) and OpenEXR (R, G, B, A channels of any pixel type; a Y-only
///   file fills R, G, B with Y) -> RGBA32_FLOAT.
/// Gray and gray-alpha files expand to RGB; files without alpha get alpha 1 (255).
/// The format is recognised by the file's content. GIF, PSD, PIC and PNM, which stb_image also
/// knows, are refused as unsupported, as are multi-part EXRs' other parts (the first part is
/// read) and deep EXRs. Throws IoError (file, reason) when the file is missing or unreadable,
/// truncated or corrupt, of an unsupported format, or larger than the limits.
Image loadImage(const std::filesystem::path& path, const ImageLoadOptions& options = {});

/// As loadImage, from a file's bytes in memory; `name` is what errors call the file.
Image decodeImage(std::span<const std::byte> bytes, const std::filesystem::path& name,
                  const ImageLoadOptions& options = {});

/// Formats that can be written.
enum class ImageOutputFormat : std::uint8_t { Png, Exr };

/// Channel precision of an EXR file (half is what most EXR tools default to).
enum class ExrPixelType : std::uint8_t { Half, Float };

struct ImageSaveOptions {
  /// PNG bits per channel, 8 or 16.
  int pngBits = 8;
  /// Keep alpha (RGBA); off writes RGB only (PNG) or R, G, B channels (EXR).
  bool alpha = true;
  ExrPixelType exrPixelType = ExrPixelType::Float;
};

/// The output format a file name asks for: ".png" or ".exr" (any letter case). Throws IoError
/// naming the file and the known extensions for any other extension (or none).
ImageOutputFormat imageOutputFormatFor(const std::filesystem::path& path);

/// Encodes an image into a file's bytes, in memory.
/// PNG: channel values as readRGBA8 gives them (UNORM bytes; sRGB formats keep their encoded
///   bytes; float formats clamped to [0, 1] and written as they are, no transfer function), at
///   16 bits each 8-bit value v becomes v * 257 (exact) and a float f round(f * 65535).
///   Single-channel images (R32_FLOAT, depth) are written as gray.
/// EXR: linear values (sRGB formats are decoded), ZIP-compressed scan lines; RGBA formats as R,
///   G, B (, A) channels, single-channel images (R32_FLOAT, depth) as one Y channel.
/// Throws IoError (named by `name`) for an empty image or bad options (pngBits not 8 or 16).
std::vector<std::byte> encodeImage(const Image& image, ImageOutputFormat format, const std::filesystem::path& name,
                                   const ImageSaveOptions& options = {});

/// Writes an image file in the format its extension names (imageOutputFormatFor), through an
/// AtomicFile: the file appears complete or not at all. Throws IoError.
void saveImage(const Image& image, const std::filesystem::path& path, const ImageSaveOptions& options = {});

}  // namespace softgpu

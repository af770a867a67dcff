// Magic numbers from each format's specification: PNG (ISO/IEC 15948, 5.2 "PNG signature"),
// JPEG (SOI marker FF D8 FF), BMP ("BM"), Radiance HDR ("#?RADIANCE" or "#?RGBE" first line),
// OpenEXR (magic number 20000630 as 4 little-endian bytes). TGA has no magic number: a file
// none of the others claims is taken for TGA when its 18-byte header is plausible.
#include "image_format_detection.hpp"

#include <algorithm>
#include <array>
#include <cstdint>

namespace softgpu::io {
namespace {

bool startsWith(std::span<const std::byte> bytes, std::string_view magic) {
  if (bytes.size() < magic.size()) return false;
  return std::equal(magic.begin(), magic.end(), bytes.begin(),
                    [](char m, std::byte b) { return static_cast<std::byte>(m) == b; });
}

std::uint8_t byteAt(std::span<const std::byte> bytes, std::size_t i) { return static_cast<std::uint8_t>(bytes[i]); }

/// The TGA header's color map type, image type and pixel depth hold one of the few values the
/// format defines (Truevision TGA 2.0 specification, "Header").
bool plausibleTgaHeader(std::span<const std::byte> bytes) {
  constexpr std::size_t kHeaderSize = 18;
  if (bytes.size() < kHeaderSize) return false;
  const std::uint8_t colorMapType = byteAt(bytes, 1), imageType = byteAt(bytes, 2), bits = byteAt(bytes, 16);
  constexpr std::array kImageTypes{1, 2, 3, 9, 10, 11};
  constexpr std::array kBits{8, 15, 16, 24, 32};
  return colorMapType <= 1 && std::find(kImageTypes.begin(), kImageTypes.end(), imageType) != kImageTypes.end() &&
         std::find(kBits.begin(), kBits.end(), bits) != kBits.end();
}

}  // namespace

DetectedFormat detectImageFileFormat(std::span<const std::byte> bytes) {
  using namespace std::string_view_literals;
  if (startsWith(bytes, "\x89PNG\r\n\x1a\n"sv)) return {ImageFileFormat::Png, {}};
  if (startsWith(bytes, "\xff\xd8\xff"sv)) return {ImageFileFormat::Jpeg, {}};
  if (startsWith(bytes, "BM"sv)) return {ImageFileFormat::Bmp, {}};
  if (startsWith(bytes, "#?RADIANCE"sv) || startsWith(bytes, "#?RGBE"sv)) return {ImageFileFormat::Hdr, {}};
  if (startsWith(bytes, "\x76\x2f\x31\x01"sv)) return {ImageFileFormat::Exr, {}};
  // Formats stb_image would also decode, refused so that what we read is what we test.
  if (startsWith(bytes, "GIF8"sv)) return {{}, "GIF"};
  if (startsWith(bytes, "8BPS"sv)) return {{}, "PSD"};
  if (startsWith(bytes, "\x53\x80\xf6\x34"sv)) return {{}, "Softimage PIC"};
  if (startsWith(bytes, "P5"sv) || startsWith(bytes, "P6"sv)) return {{}, "PNM"};
  if (plausibleTgaHeader(bytes)) return {ImageFileFormat::Tga, {}};
  return {};
}

}  // namespace softgpu::io

// libpng reports errors by longjmp to the setjmp in writePngRows, so that function keeps no
// object with a destructor between setjmp and the return: the rows are built before it, and
// our write callback never lets a C++ exception cross libpng's C frames (it records the
// failure and calls png_error instead).
#include "png_encoder.hpp"

#include <png.h>

#include <algorithm>
#include <cmath>
#include <csetjmp>
#include <cstdint>
#include <cstdio>
#include <string>

namespace softgpu::io {
namespace {

struct PngOutput {
  std::vector<std::byte>* bytes;
  bool outOfMemory = false;
  char message[256] = {};
};

void appendBytes(png_structp png, png_bytep data, png_size_t size) {
  auto& out = *static_cast<PngOutput*>(png_get_io_ptr(png));
  try {
    const auto* first = reinterpret_cast<const std::byte*>(data);
    out.bytes->insert(out.bytes->end(), first, first + size);
  } catch (...) {
    out.outOfMemory = true;
    png_error(png, "out of memory");
  }
}

void flushNothing(png_structp) {}

void recordError(png_structp png, png_const_charp message) {
  auto& out = *static_cast<PngOutput*>(png_get_error_ptr(png));
  std::snprintf(out.message, sizeof out.message, "%s", message);
  png_longjmp(png, 1);
}

void ignoreWarning(png_structp, png_const_charp) {}

/// Returns false (with output.message set) when libpng failed.
bool writePngRows(PngOutput& output, int width, int height, int bits, int colorType, png_bytep* rows) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &output, recordError, ignoreWarning);
  if (!png) {
    std::snprintf(output.message, sizeof output.message, "cannot create the libpng writer");
    return false;
  }
  png_infop info = png_create_info_struct(png);
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, info ? &info : nullptr);
    if (!info) std::snprintf(output.message, sizeof output.message, "cannot create the libpng info");
    return false;
  }
  png_set_write_fn(png, &output, appendBytes, flushNothing);
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), bits, colorType,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  png_write_image(png, rows);
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

std::uint16_t sample16(const Image& image, int x, int y, int channel) {
  if (image.format() == Format::RGBA8_UNORM || image.format() == Format::RGBA8_SRGB)
    return static_cast<std::uint16_t>(std::to_integer<unsigned>(image.texel(x, y)[channel]) * 257u);
  const float v = isDepthFormat(image.format()) ? image.readDepth(x, y) : image.readColor(x, y)[channel];
  return static_cast<std::uint16_t>(std::lrint(std::isnan(v) ? 0.0f : std::clamp(v, 0.0f, 1.0f) * 65535.0f));
}

std::uint8_t sample8(const Image& image, int x, int y, int channel) {
  if (image.format() == Format::RGBA8_UNORM || image.format() == Format::RGBA8_SRGB)
    return std::to_integer<std::uint8_t>(image.texel(x, y)[channel]);
  const float v = isDepthFormat(image.format()) ? image.readDepth(x, y) : image.readColor(x, y)[channel];
  return static_cast<std::uint8_t>(std::lrint(std::isnan(v) ? 0.0f : std::clamp(v, 0.0f, 1.0f) * 255.0f));
}

}  // namespace

std::vector<std::byte> encodePng(const Image& image, const std::filesystem::path& name,
                                 const ImageSaveOptions& options) {
  if (options.pngBits != 8 && options.pngBits != 16)
    throw IoError(name, "PNG bits per channel must be 8 or 16, not " + std::to_string(options.pngBits));
  const bool gray = image.format() == Format::R32_FLOAT || isDepthFormat(image.format());
  const int channels = gray ? 1 : options.alpha ? 4 : 3;
  const int colorType = gray ? PNG_COLOR_TYPE_GRAY : options.alpha ? PNG_COLOR_TYPE_RGB_ALPHA : PNG_COLOR_TYPE_RGB;
  const int width = image.width(), height = image.height();
  const std::size_t sampleBytes = options.pngBits / 8;
  const std::size_t rowBytes = static_cast<std::size_t>(width) * channels * sampleBytes;

  // 16-bit samples are stored big-endian (PNG specification, 7.1 "Integers and byte order").
  std::vector<std::byte> pixels(rowBytes * height);
  std::vector<png_bytep> rows(height);
  for (int y = 0; y < height; ++y) {
    std::byte* row = pixels.data() + rowBytes * y;
    rows[y] = reinterpret_cast<png_bytep>(row);
    for (int x = 0; x < width; ++x)
      for (int c = 0; c < channels; ++c) {
        const std::size_t at = (static_cast<std::size_t>(x) * channels + c) * sampleBytes;
        if (options.pngBits == 8) {
          row[at] = std::byte{sample8(image, x, y, c)};
        } else {
          const std::uint16_t v = sample16(image, x, y, c);
          row[at] = std::byte(v >> 8);
          row[at + 1] = std::byte(v & 0xff);
        }
      }
  }

  std::vector<std::byte> png;
  PngOutput output{&png};
  if (!writePngRows(output, width, height, options.pngBits, colorType, rows.data()))
    throw IoError(name, std::string("cannot encode the PNG file: ") + output.message);
  return png;
}

}  // namespace softgpu::io

// Image files: reading a whole file into memory (bounded), recognising its format and handing
// it to the decoder for that format; choosing the output format by extension and writing.
#include "softgpu/io/image_file.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>

#include "exr_codec.hpp"
#include "image_format_detection.hpp"
#include "jpeg_decoder.hpp"
#include "png_encoder.hpp"
#include "softgpu/io/atomic_file.hpp"
#include "stb_image_decoder.hpp"

namespace softgpu {
namespace {

namespace fs = std::filesystem;

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

std::vector<std::byte> readWholeFile(const fs::path& path, std::size_t maxBytes) {
  std::error_code error;
  const fs::file_status status = fs::status(path, error);
  if (error) throw IoError(path, "cannot read: " + error.message());
  if (fs::is_directory(status)) throw IoError(path, "cannot read: it is a directory");
  const std::unique_ptr<std::FILE, FileCloser> file(std::fopen(path.c_str(), "rb"));
  if (!file) throw IoError(path, std::string("cannot read: ") + std::strerror(errno));
  // Read in chunks rather than trusting a size from stat: pipes and special files have none.
  std::vector<std::byte> bytes;
  constexpr std::size_t kChunk = std::size_t{1} << 20;
  while (true) {
    const std::size_t old = bytes.size();
    bytes.resize(old + kChunk);
    const std::size_t got = std::fread(bytes.data() + old, 1, kChunk, file.get());
    bytes.resize(old + got);
    if (bytes.size() > maxBytes)
      throw IoError(path, "the file is larger than the limit of " + std::to_string(maxBytes) + " bytes");
    if (got < kChunk) break;
  }
  if (std::ferror(file.get())) throw IoError(path, std::string("cannot read: ") + std::strerror(errno));
  return bytes;
}

std::string lowercase(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(), [](unsigned char c) { return std::tolower(c); });
  return text;
}

}  // namespace

std::string_view imageFileFormatName(ImageFileFormat format) {
  switch (format) {
    case ImageFileFormat::Png: return "PNG";
    case ImageFileFormat::Jpeg: return "JPEG";
    case ImageFileFormat::Tga: return "TGA";
    case ImageFileFormat::Bmp: return "BMP";
    case ImageFileFormat::Hdr: return "Radiance HDR";
    case ImageFileFormat::Exr: return "OpenEXR";
  }
  return "unknown";
}

Image decodeImage(std::span<const std::byte> bytes, const fs::path& name, const ImageLoadOptions& options) {
  if (bytes.empty()) throw IoError(name, "the file is empty");
  if (bytes.size() > options.maxBytes)
    throw IoError(name, "the file is larger than the limit of " + std::to_string(options.maxBytes) + " bytes");
  const io::DetectedFormat detected = io::detectImageFileFormat(bytes);
  if (!detected.format) {
    if (!detected.unsupportedName.empty())
      throw IoError(name, "unsupported image format " + std::string(detected.unsupportedName) +
                              " (supported: PNG, JPEG, TGA, BMP, Radiance HDR, OpenEXR)");
    throw IoError(name, "not an image file of a supported format (PNG, JPEG, TGA, BMP, Radiance HDR, OpenEXR)");
  }
  if (*detected.format == ImageFileFormat::Exr) return io::decodeExr(bytes, name, options);
  if (*detected.format == ImageFileFormat::Jpeg) return io::decodeJpeg(bytes, name, options);
  return io::decodeWithStb(bytes, *detected.format, name, options);
}

Image loadImage(const fs::path& path, const ImageLoadOptions& options) {
  const std::vector<std::byte> bytes = readWholeFile(path, options.maxBytes);
  return decodeImage(bytes, path, options);
}

ImageOutputFormat imageOutputFormatFor(const fs::path& path) {
  const std::string extension = lowercase(path.extension().string());
  if (extension == ".png") return ImageOutputFormat::Png;
  if (extension == ".exr") return ImageOutputFormat::Exr;
  throw IoError(path, extension.empty() ? "no file extension to choose the image format by (known: .png, .exr)"
                                        : "unknown image file extension " + path.extension().string() +
                                              " (known: .png, .exr)");
}

std::vector<std::byte> encodeImage(const Image& image, ImageOutputFormat format, const fs::path& name,
                                   const ImageSaveOptions& options) {
  if (image.width() < 1 || image.height() < 1) throw IoError(name, "cannot write an empty image");
  if (format == ImageOutputFormat::Exr) return io::encodeExr(image, name, options);
  return io::encodePng(image, name, options);
}

void saveImage(const Image& image, const fs::path& path, const ImageSaveOptions& options) {
  // Encoded before the file is created, so that an encoding error leaves nothing behind.
  const std::vector<std::byte> bytes = encodeImage(image, imageOutputFormatFor(path), path, options);
  AtomicFile file(path);
  file.write(bytes);
  file.commit();
}

}  // namespace softgpu

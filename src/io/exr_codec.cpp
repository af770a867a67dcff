// OpenEXR files through the library's own streams (Imf::IStream / Imf::OStream over memory):
// the reader sees only the bytes we hand it, and the writer's output goes to an AtomicFile.
// The library converts any channel type (half, float, uint) to the float slices we give it and
// fills channels the file lacks with the slice's fill value.
#include "exr_codec.hpp"

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfIO.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/Iex.h>
#include <Imath/half.h>

#include <algorithm>
#include <climits>
#include <cstdint>
#include <cstring>
#include <exception>
#include <mutex>
#include <string>

#include "image_size_limits.hpp"
#include "softgpu/format.hpp"

namespace softgpu::io {
namespace {

constexpr int kChannels = 4;

/// The library's own bound, checked while it reads a header and before it allocates the line
/// offset table or a tile buffer (it is process-wide: no header of any size gets past it).
void limitOpenExrSizes() {
  static std::once_flag once;
  std::call_once(once, [] {
    Imf::Header::setMaxImageSize(Image::kMaxDimension, Image::kMaxDimension);
    Imf::Header::setMaxTileSize(Image::kMaxDimension, Image::kMaxDimension);
  });
}

class MemoryInputStream final : public Imf::IStream {
 public:
  MemoryInputStream(std::span<const std::byte> bytes, const std::string& name)
      : Imf::IStream(name.c_str()), bytes_(bytes) {}

  bool read(char c[], int n) override {
    if (n < 0 || static_cast<std::uint64_t>(n) > bytes_.size() - position_)
      throw Iex::InputExc("unexpected end of file");
    std::memcpy(c, bytes_.data() + position_, static_cast<std::size_t>(n));
    position_ += static_cast<std::uint64_t>(n);
    return position_ < bytes_.size();
  }
  std::uint64_t tellg() override { return position_; }
  void seekg(std::uint64_t position) override {
    if (position > bytes_.size()) throw Iex::InputExc("seek beyond the end of the file");
    position_ = position;
  }

 private:
  std::span<const std::byte> bytes_;
  std::uint64_t position_ = 0;
};

class MemoryOutputStream final : public Imf::OStream {
 public:
  explicit MemoryOutputStream(const std::string& name) : Imf::OStream(name.c_str()) {}

  void write(const char c[], int n) override {
    if (n < 0) throw Iex::ArgExc("negative write size");
    const std::size_t end = static_cast<std::size_t>(position_) + static_cast<std::size_t>(n);
    if (end > bytes_.size()) bytes_.resize(end);
    std::memcpy(bytes_.data() + position_, c, static_cast<std::size_t>(n));
    position_ = end;
  }
  std::uint64_t tellp() override { return position_; }
  void seekp(std::uint64_t position) override { position_ = position; }

  std::vector<std::byte> take() { return std::move(bytes_); }

 private:
  std::vector<std::byte> bytes_;
  std::uint64_t position_ = 0;
};

/// Throws IoError unless the file's channels include something we can show: R, G, B or Y,
/// all of them full resolution.
void checkChannels(const Imf::ChannelList& channels, const std::filesystem::path& name, bool& luminanceOnly) {
  bool color = false, luminance = false;
  std::string names;
  for (auto it = channels.begin(); it != channels.end(); ++it) {
    const std::string channel = it.name();
    if (!names.empty()) names += ", ";
    names += channel;
    const bool used = channel == "R" || channel == "G" || channel == "B" || channel == "A" || channel == "Y";
    if (used && (it.channel().xSampling != 1 || it.channel().ySampling != 1))
      throw IoError(name, "the OpenEXR channel " + channel + " is subsampled, which is not supported");
    color |= channel == "R" || channel == "G" || channel == "B";
    luminance |= channel == "Y";
  }
  if (!color && !luminance)
    throw IoError(name, "the OpenEXR file has no R, G, B or Y channel (it has: " + (names.empty() ? "none" : names) + ")");
  luminanceOnly = !color;
}

/// Walks the header(s) (OpenEXR file layout: magic, version, then per header attributes of
/// name NUL, type NUL, int32 size, value, ended by a NUL byte; multi-part files have several
/// headers ended by an empty one) and refuses an attribute whose size exceeds what is left of
/// the file. OpenEXR allocates an attribute's stated size before reading it, so without this
/// a 100-byte file could make it allocate 2 GB (found by tests/fuzz/fuzz_exr).
void checkExrHeaderSizes(std::span<const std::byte> bytes, const std::filesystem::path& name) {
  constexpr std::size_t kMaxNameLength = 255;      // with the "long names" flag; 31 without
  constexpr std::uint32_t kMultiPartFlag = 0x1000;  // version field bit 12
  const auto truncated = [&] { return IoError(name, "the OpenEXR header ends early (truncated or corrupt)"); };
  if (bytes.size() < 8) throw truncated();
  std::uint32_t version = 0;
  std::memcpy(&version, bytes.data() + 4, 4);  // little-endian, as on this host
  const bool multiPart = (version & kMultiPartFlag) != 0;
  std::size_t pos = 8;
  const auto readName = [&] {
    std::size_t length = 0;
    while (pos < bytes.size() && bytes[pos] != std::byte{0}) {
      ++pos;
      if (++length > kMaxNameLength) throw IoError(name, "corrupt OpenEXR header: an attribute name or type is too long");
    }
    if (pos >= bytes.size()) throw truncated();
    ++pos;  // the NUL
    return length;
  };
  for (;;) {                           // headers
    if (readName() == 0) {             // an empty header: the end of a multi-part file's headers
      if (!multiPart || pos == 9) throw IoError(name, "corrupt OpenEXR header: no attributes");
      return;
    }
    for (;;) {                         // attributes after the first name
      readName();                      // type
      if (bytes.size() - pos < 4) throw truncated();
      std::int32_t size = 0;
      std::memcpy(&size, bytes.data() + pos, 4);
      pos += 4;
      if (size < 0 || static_cast<std::uint64_t>(size) > bytes.size() - pos)
        throw IoError(name, "corrupt OpenEXR header: an attribute of " + std::to_string(size) + " bytes, with " +
                                std::to_string(bytes.size() - pos) + " bytes left in the file");
      pos += static_cast<std::size_t>(size);
      if (readName() == 0) break;      // the NUL that ends this header
    }
    if (!multiPart) return;
  }
}

Image readExr(std::span<const std::byte> bytes, const std::filesystem::path& name, const ImageLoadOptions& options) {
  checkExrHeaderSizes(bytes, name);
  MemoryInputStream stream(bytes, name.string());
  Imf::InputFile file(stream, 0);
  const Imf::Header& header = file.header();
  const Imath::Box2i window = header.dataWindow();
  const std::int64_t width = std::int64_t{window.max.x} - window.min.x + 1;
  const std::int64_t height = std::int64_t{window.max.y} - window.min.y + 1;
  checkImageSize(name, width, height, bytesPerTexel(Format::RGBA32_FLOAT), options.maxBytes);
  bool luminanceOnly = false;
  checkChannels(header.channels(), name, luminanceOnly);

  Image image(Format::RGBA32_FLOAT, static_cast<int>(width), static_cast<int>(height));
  // RGBA32_FLOAT texels are four packed floats, rows packed (Image::bytes()).
  auto* base = reinterpret_cast<char*>(image.texel(0, 0));
  const std::size_t xStride = kChannels * sizeof(float);
  const std::size_t yStride = image.rowPitch();
  Imf::FrameBuffer frame;
  const auto slice = [&](int channel, double fill) {
    return Imf::Slice::Make(Imf::FLOAT, base + channel * sizeof(float), window, xStride, yStride, 1, 1, fill);
  };
  if (luminanceOnly) {
    frame.insert("Y", slice(0, 0.0));
  } else {
    frame.insert("R", slice(0, 0.0));
    frame.insert("G", slice(1, 0.0));
    frame.insert("B", slice(2, 0.0));
  }
  frame.insert("A", slice(3, 1.0));
  file.setFrameBuffer(frame);
  file.readPixels(window.min.y, window.max.y);
  if (luminanceOnly)
    for (int y = 0; y < image.height(); ++y)
      for (int x = 0; x < image.width(); ++x) {
        float* texel = reinterpret_cast<float*>(image.texel(x, y));
        texel[1] = texel[2] = texel[0];
      }
  return image;
}

}  // namespace

Image decodeExr(std::span<const std::byte> bytes, const std::filesystem::path& name, const ImageLoadOptions& options) {
  limitOpenExrSizes();
  try {
    return readExr(bytes, name, options);
  } catch (const IoError&) {
    throw;
  } catch (const std::exception& e) {
    // Iex exceptions (corrupt or truncated data, unsupported features such as deep images).
    throw IoError(name, std::string("cannot read the OpenEXR file: ") + e.what());
  }
}

std::vector<std::byte> encodeExr(const Image& image, const std::filesystem::path& name,
                                 const ImageSaveOptions& options) {
  const int width = image.width(), height = image.height();
  const bool single = image.format() == Format::R32_FLOAT || isDepthFormat(image.format());
  const int channels = single ? 1 : options.alpha ? 4 : 3;
  // The linear values, row by row, `channels` floats per pixel.
  std::vector<float> values(static_cast<std::size_t>(width) * height * channels);
  std::size_t i = 0;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      if (isDepthFormat(image.format())) {
        values[i++] = image.readDepth(x, y);
        continue;
      }
      const vec4 c = image.readColor(x, y);
      for (int ch = 0; ch < channels; ++ch) values[i++] = c[ch];
    }

  // The library writes a channel from a slice of the same pixel type, so half channels need halves.
  const bool half = options.exrPixelType == ExrPixelType::Half;
  const Imf::PixelType fileType = half ? Imf::HALF : Imf::FLOAT;
  std::vector<Imath::half> halves;
  if (half) halves.assign(values.begin(), values.end());
  char* base = half ? reinterpret_cast<char*>(halves.data()) : reinterpret_cast<char*>(values.data());
  const std::size_t valueSize = half ? sizeof(Imath::half) : sizeof(float);
  try {
    Imf::Header header(width, height);
    header.compression() = Imf::ZIP_COMPRESSION;
    Imf::FrameBuffer frame;
    static constexpr const char* kRgba[] = {"R", "G", "B", "A"};
    const std::size_t xStride = channels * valueSize;
    const std::size_t yStride = xStride * width;
    for (int ch = 0; ch < channels; ++ch) {
      const char* channel = single ? "Y" : kRgba[ch];
      header.channels().insert(channel, Imf::Channel(fileType));
      frame.insert(channel, Imf::Slice(fileType, base + ch * valueSize, xStride, yStride));
    }
    MemoryOutputStream stream(name.string());
    {
      Imf::OutputFile file(stream, header, 0);
      file.setFrameBuffer(frame);
      file.writePixels(height);
    }  // the destructor completes the file (line offset table)
    return stream.take();
  } catch (const std::exception& e) {
    throw IoError(name, std::string("cannot encode the OpenEXR file: ") + e.what());
  }
}

}  // namespace softgpu::io

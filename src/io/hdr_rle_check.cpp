// The layout walked here is the Radiance picture format (Ward, "The RADIANCE Picture File
// Format"): a header of text lines ending in an empty line, a resolution line ("-Y H +X W"),
// then per scan line either flat RGBE pixels or the "new" run-length encoding: 2, 2, width
// (big-endian 16 bits), then for each of the 4 components runs (count > 128: count - 128
// copies of one byte) and dumps (count <= 128: count literal bytes). Decoders, stb_image
// among them, take widths outside [8, 32767] and scan lines not starting 2, 2 as flat.
#include "hdr_rle_check.hpp"

#include <cstdint>
#include <string>

#include "softgpu/io/io_error.hpp"

namespace softgpu::io {
namespace {

class Reader {
 public:
  Reader(std::span<const std::byte> bytes, const std::filesystem::path& name) : bytes_(bytes), name_(name) {}

  std::uint8_t next() {
    if (position_ >= bytes_.size()) throw IoError(name_, "the Radiance HDR file ends early (truncated)");
    return std::to_integer<std::uint8_t>(bytes_[position_++]);
  }
  void skip(std::size_t n) {
    if (n > bytes_.size() - position_) throw IoError(name_, "the Radiance HDR file ends early (truncated)");
    position_ += n;
  }
  /// Skips one text line; returns whether it was empty as stb_image's header parser sees it:
  /// no characters, or a NUL first (it reads the line into a C string). At the end of the
  /// file: atEnd, as stb reports that.
  bool skipLine(bool& atEnd) {
    std::size_t length = 0;
    bool nulFirst = false;
    while (position_ < bytes_.size()) {
      const std::byte c = bytes_[position_++];
      if (c == std::byte{'\n'}) return length == 0 || nulFirst;
      if (length == 0) nulFirst = c == std::byte{0};
      ++length;
    }
    atEnd = true;
    return length == 0 || nulFirst;
  }

 private:
  std::span<const std::byte> bytes_;
  const std::filesystem::path& name_;
  std::size_t position_ = 0;
};

}  // namespace

void checkHdrRunLengths(std::span<const std::byte> bytes, int width, int height, const std::filesystem::path& name) {
  constexpr int kMinRleWidth = 8, kMaxRleWidth = 32767;
  if (width < kMinRleWidth || width > kMaxRleWidth) return;  // flat pixels: nothing can loop
  Reader in(bytes, name);
  bool atEnd = false;
  in.skipLine(atEnd);  // "#?RADIANCE"
  while (!atEnd && !in.skipLine(atEnd)) {
  }
  in.skipLine(atEnd);  // the resolution line
  if (atEnd) return;   // no pixel data: stb reports that
  for (int y = 0; y < height; ++y) {
    const std::uint8_t c1 = in.next(), c2 = in.next(), high = in.next();
    if (c1 != 2 || c2 != 2 || (high & 0x80)) return;  // flat from here on
    if (((high << 8) | in.next()) != width) return;   // stb refuses this scan line length
    for (int component = 0; component < 4; ++component) {
      for (int x = 0; x < width;) {
        int count = in.next();
        const bool run = count > 128;
        if (run) count -= 128;
        if (count == 0)
          throw IoError(name, "corrupt Radiance HDR data: a run length of zero in scan line " + std::to_string(y));
        if (count > width - x) return;  // stb refuses this too
        in.skip(run ? 1 : static_cast<std::size_t>(count));
        x += count;
      }
    }
  }
}

}  // namespace softgpu::io

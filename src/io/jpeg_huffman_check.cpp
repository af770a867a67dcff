// JPEG structure (ITU-T T.81, annex B): after SOI, marker segments FF xx with a big-endian
// length that counts itself; SOS is followed by entropy-coded data in which FF is always
// followed by 00 (a stuffed byte), a restart marker D0-D7 or the next marker. A DHT segment
// (B.2.4.2) holds tables of: class/id byte, 16 counts of codes per length, then the values.
// We follow the segments as stb_image does: it skips stray bytes until an FF between
// segments, takes fill bytes FF FF as one, and stops at EOI.
#include "jpeg_huffman_check.hpp"

#include <cstdint>
#include <string>

#include "softgpu/io/io_error.hpp"

namespace softgpu::io {
namespace {

constexpr std::uint8_t kDht = 0xC4, kSos = 0xDA, kEoi = 0xD9, kSoi = 0xD8, kTem = 0x01;
constexpr int kMaxCodes = 256;

bool isRestart(std::uint8_t m) { return m >= 0xD0 && m <= 0xD7; }

}  // namespace

void checkJpegHuffmanTables(std::span<const std::byte> bytes, const std::filesystem::path& name) {
  const std::size_t size = bytes.size();
  // Bytes past the end read as 0, as stb_image reads them.
  const auto at = [&](std::size_t i) -> std::uint8_t { return i < size ? std::to_integer<std::uint8_t>(bytes[i]) : 0; };
  std::size_t pos = 2;  // after SOI
  while (pos < size) {
    while (pos < size && at(pos) != 0xFF) ++pos;  // stray bytes between segments
    while (pos < size && at(pos) == 0xFF) ++pos;  // the marker's FF and fill bytes
    if (pos >= size) return;
    const std::uint8_t marker = at(pos++);
    if (marker == kEoi) return;
    if (marker == 0x00 || marker == kSoi || marker == kTem || isRestart(marker)) continue;  // no length
    const std::size_t segment = pos;
    const int length = (at(pos) << 8) | at(pos + 1);
    if (length < 2)
      throw IoError(name, "corrupt JPEG: a segment length of " + std::to_string(length) + " (at byte " +
                              std::to_string(segment) + ")");
    if (marker == kDht) {
      std::size_t table = segment + 2;
      for (int left = length - 2; left > 0;) {
        int codes = 0;
        for (int i = 0; i < 16; ++i) codes += at(table + 1 + i);
        if (codes > kMaxCodes)
          throw IoError(name, "corrupt JPEG: a Huffman table of " + std::to_string(codes) + " codes (at most " +
                                  std::to_string(kMaxCodes) + ")");
        table += 17 + static_cast<std::size_t>(codes);
        left -= 17 + codes;
      }
    }
    pos = segment + static_cast<std::size_t>(length);
    if (marker != kSos) continue;
    // Entropy-coded data up to the next marker that is not a stuffed byte or a restart.
    while (pos < size) {
      if (at(pos) != 0xFF) {
        ++pos;
        continue;
      }
      std::size_t next = pos + 1;
      while (next < size && at(next) == 0xFF) ++next;
      if (next < size && (at(next) == 0x00 || isRestart(at(next)))) {
        pos = next + 1;
        continue;
      }
      break;  // the marker at pos: the outer loop reads it
    }
  }
}

}  // namespace softgpu::io

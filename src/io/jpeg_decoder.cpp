// libjpeg reports a fatal error by calling error_exit, which must not return: ours longjmps
// back to the phase that called into the library. A C++ exception cannot be thrown through
// the library's C frames, and a longjmp must not skip a non-trivial destructor, so each phase
// (header, pixels) is a function of its own whose locals are all trivial, with the setjmp in
// it; the Image and the library's state live in decodeJpeg, outside the jumps.
//
// Warnings (emit_message at level -1) are how libjpeg reports damaged entropy-coded data: it
// fills in what is missing and decodes on. Those that mean missing or wrong pixels end the
// decode as errors; the harmless ones (bytes between markers, an unknown JFIF revision, a bad
// ICC marker) are let through, as every viewer does.
#include "jpeg_decoder.hpp"

// jpeglib.h needs size_t and FILE declared before it.
#include <cstddef>
#include <cstdio>

#include <jpeglib.h>
// After jpeglib.h: its message codes depend on the library version jconfig.h gives.
#include <jerror.h>

#include <algorithm>
#include <climits>
#include <csetjmp>
#include <cstdint>
#include <string>

#include "image_size_limits.hpp"
#include "softgpu/format.hpp"

namespace softgpu::io {
namespace {

constexpr int kChannels = 4;
// Progressive files hold one scan per refinement, normally about ten; a file of thousands of
// tiny scans costs the decoder a pass over the whole image each (a known denial of service).
constexpr int kMaxScans = 1000;

/// libjpeg's error manager first (the library sees only that part), then our state.
struct JpegErrors {
  jpeg_error_mgr manager{};
  std::jmp_buf jump{};
  char message[JMSG_LENGTH_MAX]{};
  bool truncated = false;
};

JpegErrors& errorsOf(j_common_ptr info) { return *reinterpret_cast<JpegErrors*>(info->err); }

[[noreturn]] void jumpWithMessage(j_common_ptr info) {
  JpegErrors& errors = errorsOf(info);
  (*info->err->format_message)(info, errors.message);
  std::longjmp(errors.jump, 1);
}

void onError(j_common_ptr info) { jumpWithMessage(info); }

bool damagesPixels(int code) {
  switch (code) {
    case JWRN_ARITH_BAD_CODE:
    case JWRN_BOGUS_PROGRESSION:
    case JWRN_HIT_MARKER:
    case JWRN_HUFF_BAD_CODE:
    case JWRN_JPEG_EOF:
    case JWRN_MUST_RESYNC: return true;
    default: return false;
  }
}

void onMessage(j_common_ptr info, int level) {
  if (level >= 0) return;  // trace output
  const int code = info->err->msg_code;
  if (code == JWRN_JPEG_EOF) errorsOf(info).truncated = true;
  if (damagesPixels(code)) jumpWithMessage(info);
}

void onProgress(j_common_ptr info) {
  const auto* decompress = reinterpret_cast<j_decompress_ptr>(info);
  if (decompress->input_scan_number > kMaxScans) {
    JpegErrors& errors = errorsOf(info);
    std::snprintf(errors.message, sizeof errors.message, "more than %d scans", kMaxScans);
    std::longjmp(errors.jump, 1);
  }
}

/// libjpeg's decompressor, destroyed however decodeJpeg leaves.
struct Decompressor {
  jpeg_decompress_struct info{};
  JpegErrors errors;
  jpeg_progress_mgr progress{};

  Decompressor() {
    info.err = jpeg_std_error(&errors.manager);
    errors.manager.error_exit = onError;
    errors.manager.emit_message = onMessage;
    progress.progress_monitor = onProgress;
    jpeg_create_decompress(&info);  // cannot fail: the allocation of its first pool is tiny
    info.progress = &progress;
  }
  ~Decompressor() { jpeg_destroy_decompress(&info); }
  Decompressor(const Decompressor&) = delete;
  Decompressor& operator=(const Decompressor&) = delete;
};

/// Reads the markers up to the first scan and chooses the output color space. False when
/// libjpeg failed (errors.message says why).
bool readHeader(jpeg_decompress_struct& info, JpegErrors& errors, const unsigned char* data, unsigned long size,
                long memoryLimit) {
  if (setjmp(errors.jump)) return false;
  info.mem->max_memory_to_use = memoryLimit;
  jpeg_mem_src(&info, data, size);
  jpeg_read_header(&info, TRUE);
  // CMYK and YCCK stay 4 channels (libjpeg converts YCCK to CMYK); the rest expand to RGBA.
  const bool cmyk = info.jpeg_color_space == JCS_CMYK || info.jpeg_color_space == JCS_YCCK;
  info.out_color_space = cmyk ? JCS_CMYK : JCS_EXT_RGBA;
  return true;
}

/// Decodes every scan line into `pixels` (rows `pitch` bytes apart, the header's size).
bool readPixels(jpeg_decompress_struct& info, JpegErrors& errors, std::byte* pixels, std::size_t pitch) {
  if (setjmp(errors.jump)) return false;
  jpeg_start_decompress(&info);
  while (info.output_scanline < info.output_height) {
    JSAMPROW row = reinterpret_cast<JSAMPROW>(pixels + pitch * info.output_scanline);
    jpeg_read_scanlines(&info, &row, 1);
  }
  jpeg_finish_decompress(&info);
  return true;
}

/// CMYK as stored to RGBA: an Adobe file (APP14) stores the inks inverted, 255 = none, so red
/// is C'K'/255; a file without one stores them as they are, red = (255-C)(255-K)/255.
void cmykToRgba(Image& image, bool inverted) {
  for (int y = 0; y < image.height(); ++y) {
    auto* texel = reinterpret_cast<std::uint8_t*>(image.texel(0, y));
    for (int x = 0; x < image.width(); ++x, texel += kChannels) {
      const auto ink = [&](int c) { return inverted ? texel[c] : 255 - texel[c]; };
      const int k = ink(3);
      for (int c = 0; c < 3; ++c) texel[c] = static_cast<std::uint8_t>((ink(c) * k + 127) / 255);
      texel[3] = 255;
    }
  }
}

}  // namespace

Image decodeJpeg(std::span<const std::byte> bytes, const std::filesystem::path& name, const ImageLoadOptions& options) {
  if (bytes.size() > ULONG_MAX) throw IoError(name, "the JPEG file is larger than libjpeg reads");
  Decompressor decompressor;
  const auto failure = [&](const std::string& what) {
    const std::string reason = decompressor.errors.truncated ? "the file ends early (truncated)"
                                                             : std::string(decompressor.errors.message);
    return IoError(name, what + ": " + reason);
  };
  // Coefficient buffers of a progressive file take up to 2 bytes per sample of 4 components:
  // twice the decoded RGBA8 image, which maxBytes bounds.
  const std::size_t limit = std::min<std::size_t>(options.maxBytes, LONG_MAX / 4) * 2 + (std::size_t{8} << 20);
  if (!readHeader(decompressor.info, decompressor.errors, reinterpret_cast<const unsigned char*>(bytes.data()),
                  static_cast<unsigned long>(bytes.size()), static_cast<long>(limit)))
    throw failure("cannot read the JPEG header");

  const Format target = options.srgb ? Format::RGBA8_SRGB : Format::RGBA8_UNORM;
  checkImageSize(name, decompressor.info.image_width, decompressor.info.image_height, bytesPerTexel(target),
                 options.maxBytes);
  Image image(target, static_cast<int>(decompressor.info.image_width), static_cast<int>(decompressor.info.image_height));
  if (!readPixels(decompressor.info, decompressor.errors, image.texel(0, 0), image.rowPitch()))
    throw failure("cannot decode the JPEG data");
  if (decompressor.info.out_color_space == JCS_CMYK) cmykToRgba(image, decompressor.info.saw_Adobe_marker);
  return image;
}

}  // namespace softgpu::io

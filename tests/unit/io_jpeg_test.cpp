// JPEG files through the public API (decodeImage), made by libjpeg's own encoder so that every
// kind the decoder claims is covered: baseline, progressive, arithmetic-coded, grayscale and
// Adobe CMYK; and damaged ones (a bad Huffman table, a scan cut by a marker, a file cut short,
// thousands of scans), which must be IoErrors that say what is wrong.
#include <gtest/gtest.h>

// jpeglib.h needs size_t and FILE declared before it.
#include <cstddef>
#include <cstdio>

#include <jpeglib.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "softgpu/io/image_file.hpp"

namespace softgpu {
namespace {

struct JpegSettings {
  int components = 3;
  J_COLOR_SPACE colorSpace = JCS_RGB;
  int quality = 100;
  bool progressive = false;
  bool arithmetic = false;
  std::vector<jpeg_scan_info> scans{};  // a custom scan script when not empty
};

/// `pixels` holds width * height * components samples, row 0 first.
std::vector<std::byte> encodeJpeg(int width, int height, const std::vector<std::uint8_t>& pixels,
                                  const JpegSettings& settings = {}) {
  jpeg_compress_struct info{};
  jpeg_error_mgr errors{};
  info.err = jpeg_std_error(&errors);  // the encoder's errors end the test program: valid input here
  jpeg_create_compress(&info);
  unsigned char* buffer = nullptr;
  unsigned long size = 0;
  jpeg_mem_dest(&info, &buffer, &size);
  info.image_width = static_cast<JDIMENSION>(width);
  info.image_height = static_cast<JDIMENSION>(height);
  info.input_components = settings.components;
  info.in_color_space = settings.colorSpace;
  jpeg_set_defaults(&info);
  jpeg_set_quality(&info, settings.quality, TRUE);
  // No chroma subsampling: the test's tolerance is for quantisation, not for halved chroma.
  for (int c = 0; c < info.num_components; ++c) info.comp_info[c].h_samp_factor = info.comp_info[c].v_samp_factor = 1;
  if (settings.progressive) jpeg_simple_progression(&info);
  if (!settings.scans.empty()) {
    info.scan_info = settings.scans.data();
    info.num_scans = static_cast<int>(settings.scans.size());
  }
  info.arith_code = settings.arithmetic ? TRUE : FALSE;
  jpeg_start_compress(&info, TRUE);
  const std::size_t pitch = static_cast<std::size_t>(width) * settings.components;
  while (info.next_scanline < info.image_height) {
    auto* row = const_cast<JSAMPROW>(pixels.data() + pitch * info.next_scanline);
    jpeg_write_scanlines(&info, &row, 1);
  }
  jpeg_finish_compress(&info);
  jpeg_destroy_compress(&info);
  std::vector<std::byte> bytes(reinterpret_cast<std::byte*>(buffer), reinterpret_cast<std::byte*>(buffer) + size);
  std::free(buffer);
  return bytes;
}

/// Smooth gradients, which JPEG at quality 100 keeps within a few steps.
std::vector<std::uint8_t> gradient(int width, int height, int components) {
  std::vector<std::uint8_t> pixels(static_cast<std::size_t>(width) * height * components);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      for (int c = 0; c < components; ++c)
        pixels[(static_cast<std::size_t>(y) * width + x) * components + c] =
            static_cast<std::uint8_t>(c == 0 ? x * 16 : c == 1 ? y * 16 : 128 + 8 * c);
  return pixels;
}

std::vector<std::uint8_t> rgbaOf(const Image& image) {
  const auto bytes = image.bytes();
  std::vector<std::uint8_t> rgba(bytes.size());
  std::transform(bytes.begin(), bytes.end(), rgba.begin(), [](std::byte b) { return std::to_integer<std::uint8_t>(b); });
  return rgba;
}

std::size_t offsetOf(const std::vector<std::byte>& bytes, std::uint8_t marker) {
  for (std::size_t i = 0; i + 1 < bytes.size(); ++i)
    if (bytes[i] == std::byte{0xFF} && bytes[i + 1] == std::byte{marker}) return i;
  ADD_FAILURE() << "no marker " << int{marker};
  return 0;
}

std::string decodeError(const std::vector<std::byte>& bytes, const ImageLoadOptions& options = {}) {
  try {
    (void)decodeImage(bytes, "test.jpg", options);
  } catch (const IoError& e) {
    EXPECT_EQ(e.file(), "test.jpg");
    return e.reason();
  }
  ADD_FAILURE() << "no IoError";
  return {};
}

constexpr int kSize = 16;
constexpr int kTolerance = 4;  // steps of 255 that quantisation and YCbCr rounding may move a value

void expectNear(const Image& image, const std::vector<std::uint8_t>& expectedRgb) {
  ASSERT_EQ(image.width(), kSize);
  ASSERT_EQ(image.height(), kSize);
  const std::vector<std::uint8_t> rgba = rgbaOf(image);
  for (int i = 0; i < kSize * kSize; ++i) {
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(rgba[i * 4 + c], expectedRgb[i * 3 + c], kTolerance) << i << "," << c;
    EXPECT_EQ(rgba[i * 4 + 3], 255) << i;
  }
}

TEST(Jpeg, ReadsBaselineProgressiveAndArithmeticCodedFiles) {
  const std::vector<std::uint8_t> rgb = gradient(kSize, kSize, 3);
  for (const JpegSettings& settings : {JpegSettings{}, JpegSettings{.progressive = true},
                                       JpegSettings{.arithmetic = true}}) {
    SCOPED_TRACE(settings.progressive ? "progressive" : settings.arithmetic ? "arithmetic" : "baseline");
    const Image image = decodeImage(encodeJpeg(kSize, kSize, rgb, settings), "a.jpg");
    EXPECT_EQ(image.format(), Format::RGBA8_UNORM);
    expectNear(image, rgb);
  }
  EXPECT_EQ(decodeImage(encodeJpeg(kSize, kSize, rgb), "a.jpg", {.srgb = true}).format(), Format::RGBA8_SRGB);
}

TEST(Jpeg, ReadsGrayscaleAsEqualRgb) {
  const std::vector<std::uint8_t> gray = gradient(kSize, kSize, 1);
  std::vector<std::uint8_t> rgb;
  for (std::uint8_t v : gray) rgb.insert(rgb.end(), {v, v, v});
  expectNear(decodeImage(encodeJpeg(kSize, kSize, gray, {.components = 1, .colorSpace = JCS_GRAYSCALE}), "g.jpg"),
             rgb);
}

TEST(Jpeg, ReadsAdobeCmykAsRgb) {
  // libjpeg writes CMYK with an Adobe APP14 marker and stores the samples as given; Adobe's
  // convention is inverted inks (255 = no ink), so red = C'K'/255.
  const std::vector<std::uint8_t> cmyk = gradient(kSize, kSize, 4);
  std::vector<std::uint8_t> rgb;
  for (std::size_t i = 0; i < cmyk.size(); i += 4)
    for (int c = 0; c < 3; ++c) rgb.push_back(static_cast<std::uint8_t>((cmyk[i + c] * cmyk[i + 3] + 127) / 255));
  const std::vector<std::byte> jpeg = encodeJpeg(kSize, kSize, cmyk, {.components = 4, .colorSpace = JCS_CMYK});
  ASSERT_NE(offsetOf(jpeg, 0xEE), 0u);  // APP14 "Adobe"
  expectNear(decodeImage(jpeg, "cmyk.jpg"), rgb);
}

TEST(Jpeg, HuffmanTableOfMoreThan256CodesIsAnError) {
  std::vector<std::byte> jpeg = encodeJpeg(kSize, kSize, gradient(kSize, kSize, 3));
  const std::size_t counts = offsetOf(jpeg, 0xC4) + 5;  // marker, length, class/id
  for (int i = 0; i < 16; ++i) jpeg[counts + i] = std::byte{200};  // 3200 codes
  EXPECT_NE(decodeError(jpeg).find("Huffman table"), std::string::npos) << decodeError(jpeg);
}

TEST(Jpeg, ScanCutByAMarkerIsAnError) {
  // libjpeg would fill the rest of the scan with gray and decode on.
  std::vector<std::byte> jpeg = encodeJpeg(kSize, kSize, gradient(kSize, kSize, 3));
  const std::size_t scan = offsetOf(jpeg, 0xDA);
  const std::size_t middle = scan + (jpeg.size() - scan) / 2;
  jpeg.resize(middle);
  jpeg.insert(jpeg.end(), {std::byte{0xFF}, std::byte{0xD9}});
  EXPECT_NE(decodeError(jpeg).find("Corrupt JPEG data"), std::string::npos) << decodeError(jpeg);
}

TEST(Jpeg, FileCutShortSaysTruncated) {
  const std::vector<std::byte> jpeg = encodeJpeg(kSize, kSize, gradient(kSize, kSize, 3));
  for (const std::size_t keep : {std::size_t{3}, std::size_t{40}, jpeg.size() / 2, jpeg.size() - 2}) {
    SCOPED_TRACE(keep);
    const std::vector<std::byte> cut(jpeg.begin(), jpeg.begin() + static_cast<std::ptrdiff_t>(keep));
    EXPECT_NE(decodeError(cut).find("truncated"), std::string::npos) << decodeError(cut);
  }
}

TEST(Jpeg, ThousandsOfScansAreAnError) {
  // A progressive file whose first scan (DC, Ah = Al = 0: a valid repeat) comes 1,200 times.
  const jpeg_scan_info dc{1, {0}, 0, 0, 0, 0}, ac{1, {0}, 1, 63, 0, 0};
  const std::vector<std::byte> jpeg = encodeJpeg(
      kSize, kSize, gradient(kSize, kSize, 1),
      {.components = 1, .colorSpace = JCS_GRAYSCALE, .progressive = true, .scans = {dc, ac}});
  const std::size_t first = offsetOf(jpeg, 0xDA);
  std::size_t second = first + 2;
  while (!(jpeg[second] == std::byte{0xFF} && jpeg[second + 1] != std::byte{0x00})) ++second;
  std::vector<std::byte> repeated(jpeg.begin(), jpeg.begin() + static_cast<std::ptrdiff_t>(second));
  for (int i = 0; i < 1200; ++i)
    repeated.insert(repeated.end(), jpeg.begin() + static_cast<std::ptrdiff_t>(first),
                    jpeg.begin() + static_cast<std::ptrdiff_t>(second));
  repeated.insert(repeated.end(), jpeg.begin() + static_cast<std::ptrdiff_t>(second), jpeg.end());
  EXPECT_NO_THROW(decodeImage(jpeg, "few.jpg"));
  EXPECT_NE(decodeError(repeated).find("more than 1000 scans"), std::string::npos) << decodeError(repeated);
}

TEST(Jpeg, SizeBeyondTheLimitIsRefusedBeforeDecoding) {
  // 64x64 RGBA8 decodes to 16,384 bytes; the file itself is smaller than the limit.
  const std::vector<std::byte> jpeg = encodeJpeg(64, 64, gradient(64, 64, 3));
  ASSERT_LT(jpeg.size(), 10000u);
  EXPECT_NE(decodeError(jpeg, {.maxBytes = 10000}).find("beyond the limit of 10000 bytes"), std::string::npos);
}

}  // namespace
}  // namespace softgpu

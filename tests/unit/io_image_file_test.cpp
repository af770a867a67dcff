// Image files through the public API (softgpu/io/image_file.hpp): write-then-read round trips
// (PNG 8/16, EXR half/float), each read format from a file stb_image_write makes, and broken
// files (truncated, garbage, wrong magic, absurd sizes), which must give IoError, never a crash.
#include "softgpu/io/image_file.hpp"

#include <gtest/gtest.h>
#include <stb/stb_image_write.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "softgpu/format.hpp"

namespace softgpu {
namespace {

namespace fs = std::filesystem;

class ImageFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir = fs::temp_directory_path() /
          ("softgpu_io_" + std::string(info->name()) + "_" + std::to_string(static_cast<long>(::getpid())));
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  void TearDown() override { fs::remove_all(dir); }

  fs::path writeBytes(const std::string& name, const std::vector<std::byte>& bytes) const {
    const fs::path path = dir / name;
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    return path;
  }

  std::vector<std::string> listing() const {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir)) names.push_back(entry.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }

  fs::path dir;
};

/// A 5x3 RGBA8 pattern whose every byte differs from its neighbours', so that swapped
/// channels, flipped rows or shifted columns all show.
std::vector<std::uint8_t> pattern8(int width, int height) {
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(width) * height * 4);
  for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<std::uint8_t>((i * 37 + 11) % 256);
  return bytes;
}

Image imageFromBytes(Format format, int width, int height, const std::vector<std::uint8_t>& rgba) {
  Image image(format, width, height);
  for (int y = 0; y < height; ++y)
    std::memcpy(image.texel(0, y), rgba.data() + static_cast<std::size_t>(y) * width * 4,
                static_cast<std::size_t>(width) * 4);
  return image;
}

std::vector<std::uint8_t> bytesOf(const Image& image) { return image.readRGBA8(); }

void appendTo(void* context, void* data, int size) {
  auto& out = *static_cast<std::vector<std::byte>*>(context);
  const auto* bytes = static_cast<const std::byte*>(data);
  out.insert(out.end(), bytes, bytes + size);
}

/// Expects IoError naming `file` whose reason contains `reason`.
template <class F> void expectIoError(F&& f, const fs::path& file, const std::string& reason) {
  try {
    f();
    ADD_FAILURE() << "no IoError for " << file;
  } catch (const IoError& e) {
    EXPECT_EQ(e.file(), file);
    EXPECT_NE(e.reason().find(reason), std::string::npos) << "reason: " << e.reason() << ", expected: " << reason;
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
  }
}

// --- round trips ---------------------------------------------------------------------------

TEST_F(ImageFileTest, Png8RoundTripKeepsEveryByte) {
  const std::vector<std::uint8_t> rgba = pattern8(5, 3);
  const fs::path path = dir / "a.png";
  saveImage(imageFromBytes(Format::RGBA8_UNORM, 5, 3, rgba), path);
  const Image loaded = loadImage(path);
  EXPECT_EQ(loaded.format(), Format::RGBA8_UNORM);
  ASSERT_EQ(loaded.width(), 5);
  ASSERT_EQ(loaded.height(), 3);
  EXPECT_EQ(bytesOf(loaded), rgba);
  EXPECT_EQ(listing(), std::vector<std::string>{"a.png"});  // no temporary file left
}

TEST_F(ImageFileTest, Png8WithoutAlphaReadsOpaque) {
  std::vector<std::uint8_t> rgba = pattern8(4, 2);
  const fs::path path = dir / "rgb.png";
  saveImage(imageFromBytes(Format::RGBA8_UNORM, 4, 2, rgba), path, {.alpha = false});
  for (std::size_t i = 3; i < rgba.size(); i += 4) rgba[i] = 255;
  EXPECT_EQ(bytesOf(loadImage(path)), rgba);
}

TEST_F(ImageFileTest, SrgbOptionGivesTheSrgbFormatWithTheSameBytes) {
  const std::vector<std::uint8_t> rgba = pattern8(3, 3);
  const fs::path path = dir / "srgb.png";
  saveImage(imageFromBytes(Format::RGBA8_SRGB, 3, 3, rgba), path);
  const Image loaded = loadImage(path, {.srgb = true});
  EXPECT_EQ(loaded.format(), Format::RGBA8_SRGB);
  EXPECT_EQ(bytesOf(loaded), rgba);
}

TEST_F(ImageFileTest, Png16RoundTripIsExact) {
  // Every value k / 65535 survives float -> 16 bits -> float exactly (k and the division are exact).
  Image image(Format::RGBA32_FLOAT, 7, 3);
  std::vector<vec4> expected;
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 7; ++x) {
      const int k = (y * 7 + x) * 3121;
      const vec4 v{static_cast<float>(k % 65536) / 65535.0f, static_cast<float>((k * 7) % 65536) / 65535.0f,
                   static_cast<float>(65535 - k % 65536) / 65535.0f, static_cast<float>((k + 1) % 65536) / 65535.0f};
      encodeColor(Format::RGBA32_FLOAT, v, image.texel(x, y));
      expected.push_back(v);
    }
  const fs::path path = dir / "deep.png";
  saveImage(image, path, {.pngBits = 16});
  const Image loaded = loadImage(path);
  EXPECT_EQ(loaded.format(), Format::RGBA32_FLOAT);
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 7; ++x)
      for (int c = 0; c < 4; ++c) EXPECT_EQ(loaded.readColor(x, y)[c], expected[y * 7 + x][c]) << x << "," << y;
}

TEST_F(ImageFileTest, Png16FromBytesScalesBy257AndSrgbDecodes) {
  const std::vector<std::uint8_t> rgba = pattern8(3, 2);
  const fs::path path = dir / "from8.png";
  saveImage(imageFromBytes(Format::RGBA8_UNORM, 3, 2, rgba), path, {.pngBits = 16});
  const Image raw = loadImage(path);
  const Image decoded = loadImage(path, {.srgb = true});
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 3; ++x)
      for (int c = 0; c < 4; ++c) {
        const float stored = static_cast<float>(rgba[(y * 3 + x) * 4 + c] * 257) / 65535.0f;
        EXPECT_EQ(raw.readColor(x, y)[c], stored);
        EXPECT_EQ(decoded.readColor(x, y)[c], c < 3 ? srgbToLinear(stored) : stored);  // alpha stays linear
      }
}

TEST_F(ImageFileTest, PngOfASingleChannelImageIsGray) {
  Image image(Format::R32_FLOAT, 2, 2);
  const float values[4] = {0.0f, 1.0f, 0.2f, 0.6f};
  for (int i = 0; i < 4; ++i) encodeColor(Format::R32_FLOAT, {values[i], 0, 0, 1}, image.texel(i % 2, i / 2));
  const fs::path path = dir / "gray.png";
  saveImage(image, path);
  const Image loaded = loadImage(path);
  for (int i = 0; i < 4; ++i) {
    const vec4 c = loaded.readColor(i % 2, i / 2);
    const float expected = std::lrint(values[i] * 255.0f) / 255.0f;
    EXPECT_EQ(c.x, expected);
    EXPECT_EQ(c.y, expected);
    EXPECT_EQ(c.z, expected);
    EXPECT_EQ(c.w, 1.0f);
  }
}

Image floatPattern(int width, int height) {
  Image image(Format::RGBA32_FLOAT, width, height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      // Quarters and small integers: exact in half as well as in float, beyond [0, 1] and negative.
      encodeColor(Format::RGBA32_FLOAT,
                  {static_cast<float>(x) * 0.25f - 1.0f, static_cast<float>(y) * 3.5f, 1000.0f + x, 0.5f},
                  image.texel(x, y));
  return image;
}

TEST_F(ImageFileTest, ExrFloatRoundTripIsExact) {
  Image image = floatPattern(6, 4);
  encodeColor(Format::RGBA32_FLOAT, {1.0f / 3.0f, 1e-30f, 123456.789f, 0.1f}, image.texel(5, 3));
  const fs::path path = dir / "a.exr";
  saveImage(image, path);
  const Image loaded = loadImage(path);
  EXPECT_EQ(loaded.format(), Format::RGBA32_FLOAT);
  ASSERT_EQ(loaded.width(), 6);
  ASSERT_EQ(loaded.height(), 4);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 6; ++x)
      for (int c = 0; c < 4; ++c) EXPECT_EQ(loaded.readColor(x, y)[c], image.readColor(x, y)[c]) << x << "," << y;
}

TEST_F(ImageFileTest, ExrHalfRoundTripOfHalfValuesIsExact) {
  const Image image = floatPattern(5, 5);
  const fs::path path = dir / "half.exr";
  saveImage(image, path, {.exrPixelType = ExrPixelType::Half});
  const fs::path floatPath = dir / "float.exr";
  saveImage(image, floatPath, {.exrPixelType = ExrPixelType::Float});
  const Image loaded = loadImage(path);
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 5; ++x)
      for (int c = 0; c < 4; ++c) EXPECT_EQ(loaded.readColor(x, y)[c], image.readColor(x, y)[c]);
  // Half channels hold two bytes a value, float four: the half file must be the smaller.
  EXPECT_LT(fs::file_size(path), fs::file_size(floatPath));
}

TEST_F(ImageFileTest, ExrWithoutAlphaReadsOpaqueAndSrgbImagesAreDecoded) {
  const std::vector<std::uint8_t> rgba = pattern8(3, 2);
  const Image srgb = imageFromBytes(Format::RGBA8_SRGB, 3, 2, rgba);
  const fs::path path = dir / "rgb.exr";
  saveImage(srgb, path, {.alpha = false});
  const Image loaded = loadImage(path);
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 3; ++x) {
      const vec4 expected = srgb.readColor(x, y);
      for (int c = 0; c < 3; ++c) EXPECT_EQ(loaded.readColor(x, y)[c], expected[c]);
      EXPECT_EQ(loaded.readColor(x, y).w, 1.0f);
    }
}

TEST_F(ImageFileTest, ExrOfASingleChannelImageIsLuminance) {
  Image image(Format::D32_FLOAT, 3, 1);
  for (int x = 0; x < 3; ++x) encodeDepth(Format::D32_FLOAT, 0.125f * static_cast<float>(x + 1), image.texel(x, 0));
  const fs::path path = dir / "depth.exr";
  saveImage(image, path);
  const Image loaded = loadImage(path);
  for (int x = 0; x < 3; ++x) {
    const vec4 c = loaded.readColor(x, 0);
    EXPECT_EQ(c.x, 0.125f * static_cast<float>(x + 1));
    EXPECT_EQ(c.y, c.x);
    EXPECT_EQ(c.z, c.x);
    EXPECT_EQ(c.w, 1.0f);
  }
}

// --- each read format from a file stb_image_write makes ----------------------------------

TEST_F(ImageFileTest, ReadsPngTgaAndBmpWrittenByStb) {
  const int w = 5, h = 3;
  const std::vector<std::uint8_t> rgba = pattern8(w, h);
  std::vector<std::uint8_t> rgb;
  for (std::size_t i = 0; i < rgba.size(); ++i)
    if (i % 4 != 3) rgb.push_back(rgba[i]);
  std::vector<std::uint8_t> opaque = rgba;
  for (std::size_t i = 3; i < opaque.size(); i += 4) opaque[i] = 255;

  const fs::path png = dir / "stb.png", tga = dir / "stb.tga", tgaRle = dir / "rle.tga", bmp = dir / "stb.bmp";
  ASSERT_TRUE(stbi_write_png(png.c_str(), w, h, 4, rgba.data(), w * 4));
  ASSERT_TRUE(stbi_write_tga(tga.c_str(), w, h, 4, rgba.data()));
  ASSERT_TRUE(stbi_write_bmp(bmp.c_str(), w, h, 3, rgb.data()));
  EXPECT_EQ(bytesOf(loadImage(png)), rgba);
  EXPECT_EQ(bytesOf(loadImage(tga)), rgba);
  EXPECT_EQ(bytesOf(loadImage(bmp)), opaque);
  // stb_image_write's TGA is run-length encoded by default; write an uncompressed one too.
  stbi_write_tga_with_rle = 0;
  const bool written = stbi_write_tga(tgaRle.c_str(), w, h, 4, rgba.data());
  stbi_write_tga_with_rle = 1;
  ASSERT_TRUE(written);
  EXPECT_EQ(bytesOf(loadImage(tgaRle)), rgba);
}

TEST_F(ImageFileTest, ReadsGrayPngAsRgb) {
  const std::uint8_t gray[6] = {0, 50, 100, 150, 200, 250};
  const fs::path path = dir / "gray.png";
  ASSERT_TRUE(stbi_write_png(path.c_str(), 3, 2, 1, gray, 3));
  const std::vector<std::uint8_t> loaded = bytesOf(loadImage(path));
  for (int i = 0; i < 6; ++i) EXPECT_EQ(loaded[i * 4 + 0], gray[i]) << i;
  for (int i = 0; i < 6; ++i) EXPECT_EQ(loaded[i * 4 + 2], gray[i]) << i;
  for (int i = 0; i < 6; ++i) EXPECT_EQ(loaded[i * 4 + 3], 255) << i;
}

TEST_F(ImageFileTest, ReadsJpegWithinItsLossyTolerance) {
  // Smooth gradients at quality 100: the JPEG's DCT quantisation and YCbCr rounding move each
  // value by a few steps at most; 8 of 255 leaves room for decoders' different upsampling.
  const int w = 16, h = 16;
  std::vector<std::uint8_t> rgb(w * h * 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      rgb[(y * w + x) * 3 + 0] = static_cast<std::uint8_t>(x * 16);
      rgb[(y * w + x) * 3 + 1] = static_cast<std::uint8_t>(y * 16);
      rgb[(y * w + x) * 3 + 2] = 128;
    }
  const fs::path path = dir / "a.jpg";
  ASSERT_TRUE(stbi_write_jpg(path.c_str(), w, h, 3, rgb.data(), 100));
  const Image loaded = loadImage(path);
  ASSERT_EQ(loaded.width(), w);
  ASSERT_EQ(loaded.height(), h);
  const std::vector<std::uint8_t> rgba = bytesOf(loaded);
  for (int i = 0; i < w * h; ++i) {
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(rgba[i * 4 + c], rgb[i * 3 + c], 8) << i << "," << c;
    EXPECT_EQ(rgba[i * 4 + 3], 255);
  }
}

TEST_F(ImageFileTest, ReadsRadianceHdrWithinRgbePrecision) {
  // RGBE keeps 8 mantissa bits per channel below a shared exponent: each value within 1/256 of
  // the largest channel of its pixel (Ward, "Real Pixels", Graphics Gems II).
  const int w = 4, h = 2;
  std::vector<float> rgb(w * h * 3);
  for (std::size_t i = 0; i < rgb.size(); ++i) rgb[i] = 0.25f + static_cast<float>(i) * 1.75f;
  const fs::path path = dir / "a.hdr";
  ASSERT_TRUE(stbi_write_hdr(path.c_str(), w, h, 3, rgb.data()));
  const Image loaded = loadImage(path, {.srgb = true});  // ignored: HDR values are linear
  EXPECT_EQ(loaded.format(), Format::RGBA32_FLOAT);
  for (int i = 0; i < w * h; ++i) {
    const float largest = std::max({rgb[i * 3], rgb[i * 3 + 1], rgb[i * 3 + 2]});
    const vec4 c = loaded.readColor(i % w, i / w);
    for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(c[ch], rgb[i * 3 + ch], largest / 256.0f) << i;
    EXPECT_EQ(c.w, 1.0f);
  }
}

TEST_F(ImageFileTest, DecodesFromMemoryAsFromAFile) {
  const std::vector<std::uint8_t> rgba = pattern8(4, 4);
  const std::vector<std::byte> png =
      encodeImage(imageFromBytes(Format::RGBA8_UNORM, 4, 4, rgba), ImageOutputFormat::Png, "memory.png");
  EXPECT_EQ(bytesOf(decodeImage(png, "memory.png")), rgba);
}

// --- broken files --------------------------------------------------------------------------

TEST_F(ImageFileTest, MissingFileAndDirectoryAreErrors) {
  expectIoError([&] { loadImage(dir / "none.png"); }, dir / "none.png", "cannot read");
  expectIoError([&] { loadImage(dir); }, dir, "directory");
  const fs::path empty = writeBytes("empty.png", {});
  expectIoError([&] { loadImage(empty); }, empty, "empty");
}

TEST_F(ImageFileTest, TruncatedFilesOfEveryFormatAreErrors) {
  const Image image = floatPattern(32, 32);
  std::vector<std::pair<std::string, std::vector<std::byte>>> files{
      {"a.png", encodeImage(image, ImageOutputFormat::Png, "a.png")},
      {"a16.png", encodeImage(image, ImageOutputFormat::Png, "a16.png", {.pngBits = 16})},
      {"a.exr", encodeImage(image, ImageOutputFormat::Exr, "a.exr")}};
  const std::vector<std::uint8_t> rgba = image.readRGBA8();
  std::vector<std::byte> jpeg, bmp;
  ASSERT_TRUE(stbi_write_jpg_to_func(appendTo, &jpeg, 32, 32, 4, rgba.data(), 90));
  ASSERT_TRUE(stbi_write_bmp_to_func(appendTo, &bmp, 32, 32, 4, rgba.data()));
  std::vector<std::byte> tga, tgaRle, hdr;
  stbi_write_tga_with_rle = 0;
  const bool tgaWritten = stbi_write_tga_to_func(appendTo, &tga, 32, 32, 4, rgba.data());
  stbi_write_tga_with_rle = 1;
  ASSERT_TRUE(tgaWritten);
  ASSERT_TRUE(stbi_write_tga_to_func(appendTo, &tgaRle, 32, 32, 4, rgba.data()));
  std::vector<float> rgbFloats(32 * 32 * 3);
  for (std::size_t i = 0; i < rgbFloats.size(); ++i) rgbFloats[i] = static_cast<float>(i % 97) * 0.37f;
  ASSERT_TRUE(stbi_write_hdr_to_func(appendTo, &hdr, 32, 32, 3, rgbFloats.data()));
  files.emplace_back("a.jpg", jpeg);
  files.emplace_back("a.bmp", bmp);
  files.emplace_back("a.tga", tga);
  files.emplace_back("rle.tga", tgaRle);
  files.emplace_back("a.hdr", hdr);
  for (const auto& [name, bytes] : files) {
    SCOPED_TRACE(name);
    EXPECT_NO_THROW(decodeImage(bytes, name));
    // Cut in the header, just after it, and in the middle of the pixel data.
    for (const std::size_t keep : {std::size_t{4}, std::size_t{20}, std::size_t{60}, bytes.size() / 2}) {
      const std::vector<std::byte> cut(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(keep));
      const fs::path path = writeBytes("cut_" + name, cut);
      SCOPED_TRACE(keep);
      expectIoError([&] { loadImage(path); }, path, "");
    }
  }
}

TEST_F(ImageFileTest, GarbageAndWrongMagicAreErrors) {
  std::vector<std::byte> garbage(1000);
  for (std::size_t i = 0; i < garbage.size(); ++i) garbage[i] = static_cast<std::byte>((i * 7919 + 13) % 251);
  const fs::path path = writeBytes("garbage.png", garbage);
  expectIoError([&] { loadImage(path); }, path, "not an image file");

  std::vector<std::byte> png = encodeImage(floatPattern(4, 4), ImageOutputFormat::Png, "x.png");
  png[1] = std::byte{'Q'};  // "\x89QNG...": no longer the PNG signature
  const fs::path wrongMagic = writeBytes("wrong_magic.png", png);
  expectIoError([&] { loadImage(wrongMagic); }, wrongMagic, "not an image file");

  // A PNG signature followed by garbage: recognised as PNG, refused by the decoder.
  std::vector<std::byte> fakePng = encodeImage(floatPattern(4, 4), ImageOutputFormat::Png, "x.png");
  std::copy(garbage.begin(), garbage.begin() + 40, fakePng.begin() + 8);
  const fs::path fake = writeBytes("fake.png", fakePng);
  expectIoError([&] { loadImage(fake); }, fake, "PNG");

  std::vector<std::byte> gif(64, std::byte{0});
  std::memcpy(gif.data(), "GIF89a", 6);
  const fs::path gifPath = writeBytes("a.gif", gif);
  expectIoError([&] { loadImage(gifPath); }, gifPath, "unsupported image format GIF");
}

TEST_F(ImageFileTest, HdrRunLengthOfZeroIsAnError) {
  // stb_image would loop forever on it; the loader's own pass over the scan lines refuses it.
  std::vector<float> rgb(16 * 2 * 3, 0.5f);
  std::vector<std::byte> hdr;
  ASSERT_TRUE(stbi_write_hdr_to_func(appendTo, &hdr, 16, 2, 3, rgb.data()));
  const std::string resolution = "-Y 2 +X 16\n";
  const auto found = std::search(hdr.begin(), hdr.end(), resolution.begin(), resolution.end(),
                                 [](std::byte b, char c) { return b == static_cast<std::byte>(c); });
  ASSERT_NE(found, hdr.end());
  const std::size_t scanLine = static_cast<std::size_t>(found - hdr.begin()) + resolution.size();
  ASSERT_EQ(hdr[scanLine], std::byte{2});  // the run-length encoded scan line's 2, 2, width
  EXPECT_NO_THROW(decodeImage(hdr, "ok.hdr"));
  hdr[scanLine + 4] = std::byte{0};  // the first count
  expectIoError([&] { decodeImage(hdr, "zero.hdr"); }, "zero.hdr", "run length of zero");
}

TEST_F(ImageFileTest, PngChunkClaimingMoreThanTheFileIsAnErrorNotAnAllocation) {
  // stb_image would grow its IDAT buffer to the claimed length (here 1.6 GB) before reading
  // (found by fuzz_stb_image under its 2 GB limit); the walk over the chunks refuses it first.
  std::vector<std::uint8_t> rgba(4 * 4 * 4, 200);
  std::vector<std::byte> png;
  ASSERT_TRUE(stbi_write_png_to_func(appendTo, &png, 4, 4, 4, rgba.data(), 16));
  EXPECT_NO_THROW(decodeImage(png, "ok.png"));
  const std::string idat = "IDAT";
  const auto found = std::search(png.begin(), png.end(), idat.begin(), idat.end(),
                                 [](std::byte b, char c) { return b == static_cast<std::byte>(c); });
  ASSERT_NE(found, png.end());
  const std::size_t length = static_cast<std::size_t>(found - png.begin()) - 4;
  // The big-endian length in front of the type: 0x60000000.
  png[length] = std::byte{0x60};
  png[length + 1] = png[length + 2] = png[length + 3] = std::byte{0};
  expectIoError([&] { decodeImage(png, "huge.png"); }, "huge.png", "IDAT chunk");
}

TEST_F(ImageFileTest, HdrHeaderEndedByALineStartingWithNulIsCheckedToo) {
  // stb_image ends the header at a line whose first byte is NUL (it compares C strings), not
  // only at an empty line; the check must find the same scan lines, or a truncated run-length
  // scan line (EOF counts read as 0) loops forever in stb (found by fuzz_stb_image).
  const std::string text = std::string("#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n") + '\0' + " stray\n-Y 2 +X 9\n";
  std::vector<std::byte> hdr;
  for (char c : text) hdr.push_back(static_cast<std::byte>(c));
  for (int b : {2, 2, 0, 9}) hdr.push_back(static_cast<std::byte>(b));  // a scan line's start, then the end
  expectIoError([&] { decodeImage(hdr, "nul.hdr"); }, "nul.hdr", "truncated");
}

TEST_F(ImageFileTest, ExrAttributeLargerThanTheFileIsRefused) {
  // OpenEXR would allocate the size an attribute states before reading it.
  std::vector<std::byte> exr = encodeImage(floatPattern(2, 2), ImageOutputFormat::Exr, "x.exr");
  const std::string attribute("pixelAspectRatio\0float\0", 23);
  const auto found = std::search(exr.begin(), exr.end(), attribute.begin(), attribute.end(),
                                 [](std::byte b, char c) { return b == static_cast<std::byte>(c); });
  ASSERT_NE(found, exr.end());
  const std::int32_t huge = 0x7fffffff;
  std::memcpy(exr.data() + (found - exr.begin()) + attribute.size(), &huge, 4);
  expectIoError([&] { decodeImage(exr, "attr.exr"); }, "attr.exr", "an attribute of 2147483647 bytes");
}

/// Puts a big-endian 32-bit value at `at` (PNG's IHDR width and height).
void putBigEndian(std::vector<std::byte>& bytes, std::size_t at, std::uint32_t value) {
  for (int i = 0; i < 4; ++i) bytes[at + i] = static_cast<std::byte>(value >> (24 - 8 * i));
}

TEST_F(ImageFileTest, HeadersClaimingAbsurdSizesAreRefusedBeforeDecoding) {
  // IHDR's width and height are the 4-byte fields right after the signature (8), the chunk
  // length (4) and type (4): PNG specification 11.2.2.
  std::vector<std::byte> png = encodeImage(floatPattern(4, 4), ImageOutputFormat::Png, "x.png");
  putBigEndian(png, 16, 100000);
  putBigEndian(png, 20, 100000);
  const fs::path huge = writeBytes("huge.png", png);
  expectIoError([&] { loadImage(huge); }, huge, "100000x100000 beyond the limit of 16384");

  // Within the side limit but over the byte limit the caller sets.
  std::vector<std::byte> wide = encodeImage(floatPattern(4, 4), ImageOutputFormat::Png, "x.png");
  putBigEndian(wide, 16, 16000);
  putBigEndian(wide, 20, 16000);
  expectIoError([&] { decodeImage(wide, "wide.png", {.maxBytes = 1 << 20}); }, "wide.png",
                "16000x16000 (1024000000 bytes decoded) beyond the limit of 1048576 bytes");

  // EXR: the dataWindow attribute (name, type "box2i", size 16, then xMin yMin xMax yMax as
  // little-endian int32: OpenEXR file layout, "Header").
  std::vector<std::byte> exr = encodeImage(floatPattern(4, 4), ImageOutputFormat::Exr, "x.exr");
  const std::string attribute("dataWindow\0box2i\0", 17);
  const auto found = std::search(exr.begin(), exr.end(), attribute.begin(), attribute.end(),
                                 [](std::byte b, char c) { return b == static_cast<std::byte>(c); });
  ASSERT_NE(found, exr.end());
  const std::size_t box = static_cast<std::size_t>(found - exr.begin()) + attribute.size() + 4;
  for (const int at : {8, 12}) {
    const std::int32_t big = 99999;
    std::memcpy(exr.data() + box + at, &big, 4);
  }
  const fs::path hugeExr = writeBytes("huge.exr", exr);
  expectIoError([&] { loadImage(hugeExr); }, hugeExr, "OpenEXR");
}

TEST_F(ImageFileTest, FilesLargerThanTheLimitAreRefused) {
  const std::vector<std::byte> png = encodeImage(floatPattern(16, 16), ImageOutputFormat::Png, "x.png");
  const fs::path path = writeBytes("big.png", png);
  expectIoError([&] { loadImage(path, {.maxBytes = 10}); }, path, "larger than the limit of 10 bytes");
}

// --- writing --------------------------------------------------------------------------------

TEST_F(ImageFileTest, UnknownOutputExtensionsAreErrors) {
  const Image image = floatPattern(2, 2);
  expectIoError([&] { saveImage(image, dir / "a.jpg"); }, dir / "a.jpg", "unknown image file extension .jpg");
  expectIoError([&] { saveImage(image, dir / "noext"); }, dir / "noext", "no file extension");
  EXPECT_EQ(imageOutputFormatFor("A.PNG"), ImageOutputFormat::Png);
  EXPECT_EQ(imageOutputFormatFor("b.Exr"), ImageOutputFormat::Exr);
  EXPECT_TRUE(listing().empty());
}

TEST_F(ImageFileTest, BadPngBitsAreAnError) {
  expectIoError([&] { saveImage(floatPattern(2, 2), dir / "a.png", {.pngBits = 12}); }, dir / "a.png",
                "8 or 16");
  EXPECT_TRUE(listing().empty());
}

TEST_F(ImageFileTest, UnwritablePathsLeaveNoFile) {
  const Image image = floatPattern(2, 2);
  expectIoError([&] { saveImage(image, dir / "nodir" / "a.png"); }, dir / "nodir" / "a.png", "cannot write");
  // A directory in the way: the temporary file is written, the rename fails and it is removed.
  fs::create_directory(dir / "taken.exr");
  expectIoError([&] { saveImage(image, dir / "taken.exr"); }, dir / "taken.exr", "cannot write");
  EXPECT_EQ(listing(), std::vector<std::string>{"taken.exr"});
  EXPECT_TRUE(fs::is_empty(dir / "taken.exr"));
}

TEST_F(ImageFileTest, EmptyImageIsAnError) {
  expectIoError([&] { saveImage(Image{}, dir / "a.png"); }, dir / "a.png", "empty image");
  EXPECT_TRUE(listing().empty());
}

}  // namespace
}  // namespace softgpu

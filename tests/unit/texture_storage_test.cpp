// Textures: validation, upload and readback in both layouts, mip chain sizes, and mip
// generation (box filter, odd sizes, sRGB filtered in linear) against closed form.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "softgpu/error.hpp"
#include "softgpu/texture.hpp"

namespace softgpu {
namespace {

std::vector<std::byte> randomBytes(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<std::byte> b(n);
  for (auto& x : b) x = static_cast<std::byte>(rng() & 255u);
  return b;
}

TEST(TextureStorage, RejectsBadDescriptions) {
  EXPECT_THROW(Texture({.width = 0}), ApiError);
  EXPECT_THROW(Texture({.width = Texture::kMaxDimension + 1}), ApiError);
  EXPECT_THROW(Texture({.type = TextureType::Tex1D, .width = 4, .height = 2}), ApiError);
  EXPECT_THROW(Texture({.type = TextureType::Tex2D, .width = 4, .height = 4, .layers = 2}), ApiError);
  EXPECT_THROW(Texture({.type = TextureType::Cube, .width = 4, .height = 8, .layers = 6}), ApiError);
  EXPECT_THROW(Texture({.type = TextureType::Cube, .width = 4, .height = 4, .layers = 5}), ApiError);
  EXPECT_THROW(Texture({.type = TextureType::Tex2D, .width = 8, .height = 8, .levels = 5}), ApiError);
  EXPECT_THROW(Texture({.type = TextureType::Tex3D, .format = Format::D32_FLOAT, .width = 4, .height = 4, .depth = 4}),
               ApiError);
  EXPECT_THROW(Texture({.type = static_cast<TextureType>(42)}), ApiError);
  EXPECT_THROW(Texture({.format = static_cast<Format>(200)}), ApiError);
  // 16384^2 RGBA32F is 4 GiB: refused, not allocated.
  EXPECT_THROW(Texture({.format = Format::RGBA32_FLOAT, .width = 16384, .height = 16384}), ApiError);
}

TEST(TextureStorage, FullMipChainLengths) {
  EXPECT_EQ(Texture::fullMipCount(1, 1), 1);
  EXPECT_EQ(Texture::fullMipCount(256, 256), 9);
  EXPECT_EQ(Texture::fullMipCount(255, 3), 8);
  EXPECT_EQ(Texture::fullMipCount(5, 7, 33), 6);
  const Texture t({.width = 13, .height = 6, .levels = 0});
  EXPECT_EQ(t.levels(), 4);
  EXPECT_EQ(t.width(1), 6);
  EXPECT_EQ(t.height(1), 3);
  EXPECT_EQ(t.width(3), 1);
  EXPECT_EQ(t.height(3), 1);
}

TEST(TextureStorage, UploadReadbackRoundTripsInBothLayouts) {
  for (TextureLayout layout : {TextureLayout::Tiled, TextureLayout::Linear}) {
    Texture t({.type = TextureType::Tex2DArray, .format = Format::RGBA8_UNORM, .width = 13, .height = 7, .layers = 3,
               .levels = 0, .layout = layout});
    for (int level = 0; level < t.levels(); ++level)
      for (int layer = 0; layer < 3; ++layer) {
        const auto bytes = randomBytes(std::size_t(t.width(level)) * t.height(level) * 4, level * 7 + layer);
        t.upload(level, layer, bytes);
        EXPECT_EQ(t.readback(level, layer), bytes) << "level " << level << " layer " << layer;
        // Texel (x, y) is the upload's row y, column x.
        const int x = t.width(level) - 1, y = t.height(level) - 1;
        const std::size_t at = (std::size_t(y) * t.width(level) + x) * 4;
        EXPECT_FLOAT_EQ(t.readTexel(level, layer, x, y).x, std::to_integer<int>(bytes[at]) / 255.0f);
      }
  }
  Texture t3({.type = TextureType::Tex3D, .format = Format::R32_FLOAT, .width = 5, .height = 3, .depth = 4});
  const auto bytes = randomBytes(5 * 3 * 4 * 4, 3);
  t3.upload(0, 0, bytes);
  EXPECT_EQ(t3.readback(0, 0), bytes);
}

TEST(TextureStorage, UploadChecksSizesAndIndices) {
  Texture t({.width = 4, .height = 4, .levels = 2});
  EXPECT_THROW(t.upload(0, 0, randomBytes(10, 1)), ApiError);
  EXPECT_THROW(t.upload(2, 0, randomBytes(4, 1)), ApiError);
  EXPECT_THROW(t.upload(0, 1, randomBytes(64, 1)), ApiError);
  EXPECT_THROW((void)t.readback(-1, 0), ApiError);
  EXPECT_THROW(t.upload(0, 0, Image(Format::RGBA8_SRGB, 4, 4)), ApiError);
  EXPECT_THROW((void)t.readTexel(0, 0, 4, 0), ApiError);
}

// The exact box filter: for an odd size n, destination texel i weighs source texels 2i,
// 2i+1, 2i+2 by (m - i)/n, m/n, (i + 1)/n with m = floor(n / 2).
TEST(TextureMipmaps, OddSizesUseTheThreeTapBox) {
  const int w = 5, h = 3;
  Texture t({.format = Format::RGBA32_FLOAT, .width = w, .height = h, .levels = 0});
  std::vector<vec4> texels(w * h);
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> d(0.0f, 1.0f);
  for (auto& v : texels) v = {d(rng), d(rng), d(rng), d(rng)};
  t.upload(0, 0, std::as_bytes(std::span(texels)));
  t.generateMipmaps();
  ASSERT_EQ(t.width(1), 2);
  ASSERT_EQ(t.height(1), 1);
  const float wx[2][3] = {{2 / 5.0f, 2 / 5.0f, 1 / 5.0f}, {1 / 5.0f, 2 / 5.0f, 2 / 5.0f}};
  const float wy[3] = {1 / 3.0f, 1 / 3.0f, 1 / 3.0f};
  for (int i = 0; i < 2; ++i) {
    vec4 expected{0.0f};
    for (int b = 0; b < 3; ++b)
      for (int a = 0; a < 3; ++a) expected += texels[b * w + 2 * i + a] * (wx[i][a] * wy[b]);
    const vec4 got = t.readTexel(1, 0, i, 0);
    for (int c = 0; c < 4; ++c) EXPECT_NEAR(got[c], expected[c], 1e-6f) << "texel " << i << " channel " << c;
  }
  // Every level-0 texel counts equally: the 1x1 level is the plain mean (a box is a box).
  vec4 mean{0.0f};
  for (const vec4& v : texels) mean += v * (1.0f / texels.size());
  const vec4 last = t.readTexel(t.levels() - 1, 0, 0, 0);
  for (int c = 0; c < 4; ++c) EXPECT_NEAR(last[c], mean[c], 1e-5f);
}

TEST(TextureMipmaps, SrgbIsFilteredInLinear) {
  Texture t({.format = Format::RGBA8_SRGB, .width = 2, .height = 2, .levels = 2});
  // Black and white texels: linear mean 0.5 encodes as sRGB 188, not the byte mean 128.
  const std::uint8_t texels[16] = {0, 0, 0, 255, 255, 255, 255, 255, 0, 0, 0, 255, 255, 255, 255, 255};
  t.upload(0, 0, std::as_bytes(std::span(texels)));
  t.generateMipmaps();
  const auto top = t.readback(1, 0);
  const int expected = static_cast<int>(std::lrint(255.0f * (1.055f * std::pow(0.5f, 1.0f / 2.4f) - 0.055f)));
  EXPECT_EQ(std::to_integer<int>(top[0]), expected);
  EXPECT_EQ(expected, 188);
  EXPECT_EQ(std::to_integer<int>(top[3]), 255);
}

TEST(TextureMipmaps, EvenSizesAverageTwoByTwoPerLayerAndCubeFace) {
  Texture t({.type = TextureType::Cube, .format = Format::R32_FLOAT, .width = 4, .height = 4, .layers = 6, .levels = 0});
  for (int face = 0; face < 6; ++face) {
    std::vector<float> v(16);
    for (int i = 0; i < 16; ++i) v[i] = float(face * 100 + i);
    t.upload(0, face, std::as_bytes(std::span(v)));
  }
  t.generateMipmaps();
  for (int face = 0; face < 6; ++face) {
    EXPECT_FLOAT_EQ(t.readTexel(1, face, 1, 0).x, face * 100 + (2 + 3 + 6 + 7) / 4.0f);
    EXPECT_FLOAT_EQ(t.readTexel(2, face, 0, 0).x, face * 100 + 7.5f);
  }
}

TEST(TextureMipmaps, ThreeDimensionalLevelsAverageEightTexels) {
  Texture t({.type = TextureType::Tex3D, .format = Format::R32_FLOAT, .width = 2, .height = 2, .depth = 2, .levels = 0});
  const float v[8] = {1, 2, 3, 4, 5, 6, 7, 8};
  t.upload(0, 0, std::as_bytes(std::span(v)));
  t.generateMipmaps();
  EXPECT_FLOAT_EQ(t.readTexel(1, 0, 0, 0, 0).x, 4.5f);
}

}  // namespace
}  // namespace softgpu

// Texture filtering through the shader functions (texture_functions.hpp), for one fragment
// (F = float) and for SIMD lanes, against closed forms written here from the Vulkan spec:
// bilinear and trilinear weights, every address mode at and around the edges, border colors,
// sRGB decoded before filtering, unnormalized coordinates, texelFetch, textureGather,
// textureOffset, textureSize, cube face selection, arrays and 3D.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <random>

#include "softgpu/softgpu.hpp"

namespace softgpu {
namespace {

std::vector<vec4> randomTexels(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> d(0.0f, 1.0f);
  std::vector<vec4> t(n);
  for (auto& v : t) v = {d(rng), d(rng), d(rng), d(rng)};
  return t;
}

Texture floatTexture(int w, int h, const std::vector<vec4>& texels, int levels = 1,
                     TextureLayout layout = TextureLayout::Tiled) {
  Texture t({.format = Format::RGBA32_FLOAT, .width = w, .height = h, .levels = levels, .layout = layout});
  t.upload(0, 0, std::as_bytes(std::span(texels)));
  if (levels != 1) t.generateMipmaps();
  return t;
}

SamplerState clampLinear(Filter f = Filter::Linear) {
  SamplerState s;
  s.magFilter = s.minFilter = f;
  s.addressModeU = s.addressModeV = s.addressModeW = AddressMode::ClampToEdge;
  return s;
}

void expectNear(const vec4& got, const vec4& want, float tol, const std::string& what) {
  for (int c = 0; c < 4; ++c) EXPECT_NEAR(got[c], want[c], tol) << what << " channel " << c;
}

/// The spec's bilinear filter of a level with clamp-to-edge, written out: i0 = floor(u - 0.5),
/// alpha = frac(u - 0.5), the 4 texels weighted (1-a)(1-b), a(1-b), (1-a)b, ab.
vec4 bilinearReference(const Texture& t, int level, float u, float v) {
  const float x = u * t.width(level) - 0.5f, y = v * t.height(level) - 0.5f;
  const int i0 = static_cast<int>(std::floor(x)), j0 = static_cast<int>(std::floor(y));
  const float a = x - i0, b = y - j0;
  const auto texel = [&](int i, int j) {
    return t.readTexel(level, 0, std::clamp(i, 0, t.width(level) - 1), std::clamp(j, 0, t.height(level) - 1));
  };
  return texel(i0, j0) * ((1 - a) * (1 - b)) + texel(i0 + 1, j0) * (a * (1 - b)) + texel(i0, j0 + 1) * ((1 - a) * b) +
         texel(i0 + 1, j0 + 1) * (a * b);
}

/// Lanes holding `v(lane)`.
template <class Fn> Lanes lanesOf(Fn v) {
  alignas(64) std::array<float, kLaneCount> a;
  for (int i = 0; i < kLaneCount; ++i) a[i] = v(i);
  return Lanes(a.data(), stdx::vector_aligned);
}
vec4 laneOfVec(const vec4T<Lanes>& v, int i) { return {v.x[i], v.y[i], v.z[i], v.w[i]}; }

TEST(TextureFilter, BilinearMatchesTheClosedFormInBothLayouts) {
  const auto texels = randomTexels(7 * 5, 1);
  for (TextureLayout layout : {TextureLayout::Tiled, TextureLayout::Linear}) {
    const Texture t = floatTexture(7, 5, texels, 1, layout);
    const SampledTexture s(t, Sampler(clampLinear()));
    const float points[][2] = {{0.5f, 0.5f}, {0.13f, 0.77f}, {0.99f, 0.01f}, {0.3f, 0.9f}, {0.0f, 1.0f}};
    for (const auto& p : points)
      expectNear(texture(s, vec2{p[0], p[1]}), bilinearReference(t, 0, p[0], p[1]), 1e-6f,
                 "at " + std::to_string(p[0]) + "," + std::to_string(p[1]));
    // Lanes: each lane at its own point, the same values.
    const Lanes u = lanesOf([](int i) { return 0.05f + 0.057f * i; }), v = lanesOf([](int i) { return 0.9f - 0.05f * i; });
    const vec4T<Lanes> got = textureLod(s, vec2T<Lanes>{u, v}, Lanes(0.0f));
    for (int i = 0; i < kLaneCount; ++i)
      expectNear(laneOfVec(got, i), bilinearReference(t, 0, u[i], v[i]), 1e-6f, "lane " + std::to_string(i));
  }
}

TEST(TextureFilter, TrilinearBlendsTwoLevelsByTheLodFraction) {
  const Texture t = floatTexture(16, 16, randomTexels(256, 2), 0);
  SamplerState st = clampLinear();
  st.mipmapMode = MipmapMode::Linear;
  const SampledTexture s(t, Sampler(st));
  const float u = 0.37f, v = 0.61f;
  for (float lod : {0.0f, 0.25f, 1.5f, 2.75f}) {
    const int lo = static_cast<int>(std::floor(lod));
    const float d = lod - lo;
    const vec4 want = bilinearReference(t, lo, u, v) * (1 - d) + bilinearReference(t, lo + 1, u, v) * d;
    expectNear(textureLod(s, vec2{u, v}, lod), want, 1e-5f, "lod " + std::to_string(lod));
  }
  // Beyond the last level: clamped to it. A bias adds to the explicit LOD.
  expectNear(textureLod(s, vec2{u, v}, 9.0f), t.readTexel(4, 0, 0, 0), 1e-6f, "lod 9");
  st.mipLodBias = 1.0f;
  const SampledTexture biased(t, Sampler(st));
  expectNear(textureLod(biased, vec2{u, v}, 0.5f), textureLod(s, vec2{u, v}, 1.5f), 1e-6f, "bias");
  // maxLod / minLod clamp.
  st.mipLodBias = 0.0f;
  st.maxLod = 1.0f;
  expectNear(textureLod(SampledTexture(t, Sampler(st)), vec2{u, v}, 3.0f), bilinearReference(t, 1, u, v), 1e-5f, "maxLod");
  st.maxLod = 1000.0f;
  st.minLod = 2.0f;
  expectNear(textureLod(SampledTexture(t, Sampler(st)), vec2{u, v}, 0.0f), bilinearReference(t, 2, u, v), 1e-5f, "minLod");
  // mipmapMode Nearest rounds: lod 1.4 reads level 1 alone, 1.6 level 2.
  st.minLod = 0.0f;
  st.mipmapMode = MipmapMode::Nearest;
  const SampledTexture nearestMip(t, Sampler(st));
  expectNear(textureLod(nearestMip, vec2{u, v}, 1.4f), bilinearReference(t, 1, u, v), 1e-5f, "nearest mip 1.4");
  expectNear(textureLod(nearestMip, vec2{u, v}, 1.6f), bilinearReference(t, 2, u, v), 1e-5f, "nearest mip 1.6");
}

// Texel index of a texture 4 wide that nearest filtering reads at texel coordinate i + 0.5,
// from the definitions of the address modes (written as tables here).
TEST(TextureFilter, EveryAddressModeAtAndAroundTheEdges) {
  std::vector<float> texels = {10, 11, 12, 13};
  Texture t({.format = Format::R32_FLOAT, .width = 4, .height = 1});
  t.upload(0, 0, std::as_bytes(std::span(texels)));
  struct Case {
    AddressMode mode;
    std::array<int, 14> index;  // for i = -5 .. 8; -1 = border
  };
  const Case cases[] = {
      {AddressMode::Repeat, {3, 0, 1, 2, 3, 0, 1, 2, 3, 0, 1, 2, 3, 0}},
      {AddressMode::MirroredRepeat, {3, 3, 2, 1, 0, 0, 1, 2, 3, 3, 2, 1, 0, 0}},
      {AddressMode::ClampToEdge, {0, 0, 0, 0, 0, 0, 1, 2, 3, 3, 3, 3, 3, 3}},
      {AddressMode::ClampToBorder, {-1, -1, -1, -1, -1, 0, 1, 2, 3, -1, -1, -1, -1, -1}},
      {AddressMode::MirrorClampToEdge, {3, 3, 2, 1, 0, 0, 1, 2, 3, 3, 3, 3, 3, 3}},
  };
  for (const Case& c : cases) {
    SamplerState st;
    st.magFilter = st.minFilter = Filter::Nearest;
    st.addressModeU = st.addressModeV = c.mode;
    st.borderColor = BorderColor::FloatOpaqueWhite;
    const SampledTexture s(t, Sampler(st));
    for (int k = 0; k < 14; ++k) {
      const int i = k - 5;
      const float u = (i + 0.5f) / 4.0f;
      const float want = c.index[k] < 0 ? 1.0f : texels[c.index[k]];
      EXPECT_FLOAT_EQ(texture(s, vec2{u, 0.5f}).x, want) << "mode " << int(c.mode) << " i " << i;
    }
    // Linear exactly on the edge u = 0: half of texel 0 and half of what i = -1 reads.
    st.magFilter = st.minFilter = Filter::Linear;
    const SampledTexture lin(t, Sampler(st));
    const float outside = c.index[4] < 0 ? 1.0f : texels[c.index[4]];
    EXPECT_FLOAT_EQ(texture(lin, vec2{0.0f, 0.5f}).x, 0.5f * (texels[0] + outside)) << "linear at u=0, mode " << int(c.mode);
    const float past = c.index[9] < 0 ? 1.0f : texels[c.index[9]];
    EXPECT_FLOAT_EQ(texture(lin, vec2{1.0f, 0.5f}).x, 0.5f * (texels[3] + past)) << "linear at u=1, mode " << int(c.mode);
  }
}

TEST(TextureFilter, BorderColors) {
  const Texture t = floatTexture(2, 2, std::vector<vec4>(4, vec4{0.5f}));
  const std::pair<BorderColor, vec4> colors[] = {
      {BorderColor::FloatTransparentBlack, {0, 0, 0, 0}}, {BorderColor::IntTransparentBlack, {0, 0, 0, 0}},
      {BorderColor::FloatOpaqueBlack, {0, 0, 0, 1}},      {BorderColor::IntOpaqueBlack, {0, 0, 0, 1}},
      {BorderColor::FloatOpaqueWhite, {1, 1, 1, 1}},      {BorderColor::IntOpaqueWhite, {1, 1, 1, 1}}};
  for (const auto& [color, value] : colors) {
    SamplerState st;
    st.addressModeU = st.addressModeV = AddressMode::ClampToBorder;
    st.borderColor = color;
    const SampledTexture s(t, Sampler(st));
    expectNear(texture(s, vec2{-1.0f, 0.5f}), value, 0.0f, "border " + std::to_string(int(color)));
    // Half a texel outside the corner: a quarter texel, three quarters border.
    expectNear(texture(s, vec2{0.0f, 0.0f}), vec4{0.5f} * 0.25f + value * 0.75f, 1e-6f, "corner");
  }
}

TEST(TextureFilter, TheKernelsSrgbDecodeOfEveryCodeIsCloseToTheFormula) {
  alignas(64) std::array<std::int32_t, kLaneCount> codes;
  for (int first = 0; first < 256; first += kLaneCount) {
    for (int i = 0; i < kLaneCount; ++i) codes[i] = std::min(255, first + i);
    const Lanes lanes = detail::srgbDecodeLanes<Lanes>(LaneInts(codes.data(), stdx::vector_aligned));
    for (int i = 0; i < kLaneCount; ++i) {
      const float one = detail::srgbDecodeLanes<float>(codes[i]);
      const double c = codes[i] / 255.0, exact = c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
      EXPECT_NEAR(one, exact, 1.5e-7) << "code " << codes[i];
      EXPECT_EQ(std::bit_cast<std::uint32_t>(one), std::bit_cast<std::uint32_t>(lanes[i])) << "code " << codes[i];
    }
  }
  EXPECT_EQ(detail::srgbDecodeLanes<float>(0), 0.0f);
  EXPECT_NEAR(detail::srgbDecodeLanes<float>(255), 1.0f, 1e-7f);
}

TEST(TextureFilter, SrgbDecodesBeforeFiltering) {
  Texture t({.format = Format::RGBA8_SRGB, .width = 2, .height = 1});
  const std::uint8_t texels[8] = {0, 0, 0, 255, 188, 255, 255, 255};
  t.upload(0, 0, std::as_bytes(std::span(texels)));
  const SampledTexture s(t, Sampler(clampLinear()));
  const vec4 mid = texture(s, vec2{0.5f, 0.5f});
  EXPECT_NEAR(mid.x, 0.5f * srgbToLinear(188 / 255.0f), 1e-6f);
  EXPECT_NEAR(mid.y, 0.5f, 1e-6f);
  EXPECT_NEAR(mid.w, 1.0f, 1e-6f);
  // The SIMD path gives the same.
  const vec4T<Lanes> lanes = textureLod(s, vec2T<Lanes>{Lanes(0.5f), Lanes(0.5f)}, Lanes(0.0f));
  expectNear(laneOfVec(lanes, kLaneCount - 1), mid, 0.0f, "lanes");
}

TEST(TextureFilter, Rgba8UnormFiltersAsFloatInLanes) {
  Texture t({.format = Format::RGBA8_UNORM, .width = 8, .height = 8, .levels = 0});
  std::vector<std::uint8_t> bytes(8 * 8 * 4);
  for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<std::uint8_t>((i * 37) & 255);
  t.upload(0, 0, std::as_bytes(std::span(bytes)));
  t.generateMipmaps();
  const SampledTexture s(t, Sampler(SamplerState{}));
  const Lanes u = lanesOf([](int i) { return -0.3f + 0.11f * i; }), v = lanesOf([](int i) { return 0.07f * i; });
  const Lanes lod = lanesOf([](int i) { return 0.2f * i; });
  const vec4T<Lanes> got = textureLod(s, vec2T<Lanes>{u, v}, lod);
  for (int i = 0; i < kLaneCount; ++i)
    expectNear(laneOfVec(got, i), textureLod(s, vec2{u[i], v[i]}, lod[i]), 1e-6f, "lane " + std::to_string(i));
}

TEST(TextureFilter, UnnormalizedCoordinates) {
  const auto texels = randomTexels(16, 4);
  const Texture t = floatTexture(4, 4, texels);
  SamplerState st = clampLinear();
  st.mipmapMode = MipmapMode::Nearest;
  st.maxLod = 0.0f;
  st.unnormalizedCoordinates = true;
  const SampledTexture s(t, Sampler(st));
  expectNear(textureLod(s, vec2{2.5f, 1.5f}, 0.0f), texels[1 * 4 + 2], 1e-6f, "texel center");
  expectNear(textureLod(s, vec2{2.0f, 1.5f}, 0.0f), (texels[6] + texels[5]) * 0.5f, 1e-6f, "between");
  // The spec's restrictions.
  st.mipmapMode = MipmapMode::Linear;
  EXPECT_THROW(Sampler{st}, ApiError);
  st.mipmapMode = MipmapMode::Nearest;
  st.addressModeU = AddressMode::Repeat;
  EXPECT_THROW(Sampler{st}, ApiError);
  st.addressModeU = AddressMode::ClampToEdge;
  st.minFilter = Filter::Nearest;
  EXPECT_THROW(Sampler{st}, ApiError);
  st.minFilter = Filter::Linear;
  const Texture mipped = floatTexture(4, 4, texels, 0);
  EXPECT_THROW(SampledTexture(mipped, Sampler(st)), ApiError);
}

TEST(TextureFilter, SamplerValidation) {
  SamplerState st;
  st.minLod = 2.0f;
  st.maxLod = 1.0f;
  EXPECT_THROW(Sampler{st}, ApiError);
  st = {};
  st.anisotropyEnable = true;
  st.maxAnisotropy = 17.0f;
  EXPECT_THROW(Sampler{st}, ApiError);
  st = {};
  st.addressModeV = static_cast<AddressMode>(9);
  EXPECT_THROW(Sampler{st}, ApiError);
  st = {};
  st.compareEnable = true;
  const Texture color = floatTexture(2, 2, randomTexels(4, 1));
  EXPECT_THROW(SampledTexture(color, Sampler(st)), ApiError);
}

TEST(TextureFilter, TexelFetchGatherOffsetAndSize) {
  const auto texels = randomTexels(6 * 4, 5);
  const Texture t = floatTexture(6, 4, texels, 0);
  SamplerState st;
  st.addressModeU = st.addressModeV = AddressMode::Repeat;
  const SampledTexture s(t, Sampler(st));
  expectNear(texelFetch<float>(s, {5, 3, 0}, 0), texels[3 * 6 + 5], 0.0f, "fetch");
  expectNear(texelFetch<float>(s, {1, 0, 0}, 1), t.readTexel(1, 0, 1, 0), 0.0f, "fetch level 1");
  expectNear(texelFetch<float>(s, {6, 0, 0}, 0), vec4{0.0f}, 0.0f, "fetch outside");
  expectNear(texelFetch<float>(s, {0, 0, 0}, 5), vec4{0.0f}, 0.0f, "fetch bad level");
  const TexelCoord<Lanes> p{LaneInts([](int i) { return i % 7 - 1; }), LaneInts([](int i) { return i % 4; }), LaneInts(0)};
  const vec4T<Lanes> fetched = texelFetch<Lanes>(s, p, LaneInts(0));
  for (int i = 0; i < kLaneCount; ++i) {
    const int x = i % 7 - 1, y = i % 4;
    const vec4 want = x >= 0 && x < 6 ? texels[y * 6 + x] : vec4{0.0f};
    expectNear(laneOfVec(fetched, i), want, 0.0f, "lane fetch " + std::to_string(i));
  }

  // Gather at a point between texels (1,1),(2,1),(1,2),(2,2): (i0,j1), (i1,j1), (i1,j0), (i0,j0).
  const vec2 p2{2.0f / 6.0f, 2.0f / 4.0f};
  const vec4 g = textureGather(s, p2, 1);
  EXPECT_FLOAT_EQ(g.x, texels[2 * 6 + 1].y);
  EXPECT_FLOAT_EQ(g.y, texels[2 * 6 + 2].y);
  EXPECT_FLOAT_EQ(g.z, texels[1 * 6 + 2].y);
  EXPECT_FLOAT_EQ(g.w, texels[1 * 6 + 1].y);
  // Gather wraps: at u = 0 the footprint's left column is the last one.
  EXPECT_FLOAT_EQ(textureGather(s, vec2{0.0f, 2.0f / 4.0f}).w, texels[1 * 6 + 5].x);

  // Offsets move the footprint by whole texels of the level read.
  expectNear(textureOffset(s, vec2{1.5f / 6.0f, 1.5f / 4.0f}, {2, -1}), texels[0 * 6 + 3], 1e-6f, "offset");
  expectNear(textureLodOffset(s, vec2{0.5f / 3.0f, 0.5f / 2.0f}, 1.0f, {1, 1}), t.readTexel(1, 0, 1, 1), 1e-6f,
             "lod offset");

  const TextureSize size0 = textureSize(s, 0), size1 = textureSize(s, 2);
  EXPECT_EQ(size0.x, 6);
  EXPECT_EQ(size0.y, 4);
  EXPECT_EQ(size1.x, 1);
  EXPECT_EQ(size1.y, 1);
  EXPECT_EQ(textureSize(s, 3).x, 0);
  const Texture arr({.type = TextureType::Tex2DArray, .width = 4, .height = 2, .layers = 5});
  EXPECT_EQ(textureSize(SampledTexture(arr, Sampler{}), 0).z, 5);
}

TEST(TextureFilter, ArrayLayersRoundToNearestEven) {
  Texture t({.type = TextureType::Tex2DArray, .format = Format::R32_FLOAT, .width = 1, .height = 1, .layers = 4});
  for (int layer = 0; layer < 4; ++layer) {
    const float v = 10.0f + layer;
    t.upload(0, layer, std::as_bytes(std::span(&v, 1)));
  }
  const SampledTexture s(t, Sampler{});
  const std::pair<float, float> cases[] = {{0.4f, 10}, {0.5f, 10}, {1.5f, 12}, {2.5f, 12}, {2.6f, 13}, {-3.0f, 10}, {9.0f, 13}};
  for (const auto& [layer, want] : cases) EXPECT_FLOAT_EQ(texture(s, vec3{0.5f, 0.5f, layer}).x, want) << layer;
}

TEST(TextureFilter, ThreeDimensionalTrilinearWeights) {
  const auto texels = randomTexels(2 * 2 * 2, 6);
  Texture t({.type = TextureType::Tex3D, .format = Format::RGBA32_FLOAT, .width = 2, .height = 2, .depth = 2});
  t.upload(0, 0, std::as_bytes(std::span(texels)));
  const SampledTexture s(t, Sampler(clampLinear()));
  const float a = 0.3f, b = 0.6f, c = 0.8f;  // weights toward the second texel along x, y, z
  vec4 want{0.0f};
  for (int z = 0; z < 2; ++z)
    for (int y = 0; y < 2; ++y)
      for (int x = 0; x < 2; ++x)
        want += texels[(z * 2 + y) * 2 + x] * ((x ? a : 1 - a) * (y ? b : 1 - b) * (z ? c : 1 - c));
  expectNear(texture(s, vec3{(a + 0.5f) / 2, (b + 0.5f) / 2, (c + 0.5f) / 2}), want, 1e-6f, "3D");
}

// Vulkan's cube face table: the major axis picks the face, (sc, tc) give s, t on it.
TEST(TextureFilter, CubeFaceSelectionAndFaceCoordinates) {
  Texture t({.type = TextureType::Cube, .format = Format::RGBA32_FLOAT, .width = 4, .height = 4, .layers = 6});
  for (int face = 0; face < 6; ++face) {
    std::vector<vec4> v(16);
    for (int i = 0; i < 16; ++i) v[i] = {float(face), float(i % 4), float(i / 4), 1.0f};
    t.upload(0, face, std::as_bytes(std::span(v)));
  }
  SamplerState st = clampLinear(Filter::Nearest);
  const SampledTexture s(t, Sampler(st));
  struct Case {
    vec3 dir;
    int face;
    float sc, tc;  // expected face coordinates before the [0, 1] mapping (sc/|ma|, tc/|ma|)
  };
  const Case cases[] = {
      {{1.0f, 0.3f, 0.6f}, 0, -0.6f, -0.3f},  {{-1.0f, 0.3f, 0.6f}, 1, 0.6f, -0.3f},
      {{0.3f, 1.0f, 0.6f}, 2, 0.3f, 0.6f},    {{0.3f, -1.0f, 0.6f}, 3, 0.3f, -0.6f},
      {{0.3f, 0.6f, 1.0f}, 4, 0.3f, -0.6f},   {{0.3f, 0.6f, -1.0f}, 5, -0.3f, -0.6f},
      {{2.0f, -1.9f, 0.2f}, 0, -0.1f, 0.95f}, {{0.2f, -0.1f, -3.0f}, 5, -0.2f / 3, 0.1f / 3},
  };
  for (const Case& c : cases) {
    const vec4 got = texture(s, c.dir);
    EXPECT_EQ(got.x, float(c.face)) << c.dir.x << "," << c.dir.y << "," << c.dir.z;
    const float s01 = 0.5f * (c.sc + 1.0f), t01 = 0.5f * (c.tc + 1.0f);
    EXPECT_EQ(got.y, std::floor(s01 * 4)) << "s of face " << c.face;
    EXPECT_EQ(got.z, std::floor(t01 * 4)) << "t of face " << c.face;
  }
  // Lanes: every lane picks its own face.
  const vec3T<Lanes> dirs{lanesOf([&](int i) { return cases[i % 8].dir.x; }), lanesOf([&](int i) { return cases[i % 8].dir.y; }),
                          lanesOf([&](int i) { return cases[i % 8].dir.z; })};
  const vec4T<Lanes> faces = textureLod(s, dirs, Lanes(0.0f));
  for (int i = 0; i < kLaneCount; ++i) EXPECT_EQ(faces.x[i], float(cases[i % 8].face)) << "lane " << i;
}

}  // namespace
}  // namespace softgpu

namespace softgpu {
namespace {

TEST(TextureFilter, AnUnboundSampledTextureReadsZero) {
  const SampledTexture unbound;
  EXPECT_FALSE(unbound.valid());
  EXPECT_EQ(texture(unbound, vec2{0.5f, 0.5f}).w, 0.0f);
  EXPECT_EQ(texelFetch<float>(unbound, {0, 0, 0}, 0).x, 0.0f);
  EXPECT_EQ(textureSize(unbound, 0).x, 0);
  EXPECT_EQ(textureGather(unbound, vec2{0.5f, 0.5f}).x, 0.0f);
  const vec4T<Lanes> lanes = texture(unbound, vec2T<Lanes>{Lanes(0.5f), Lanes(0.5f)});
  EXPECT_EQ(stdx::reduce(lanes.w), 0.0f);
}

}  // namespace
}  // namespace softgpu

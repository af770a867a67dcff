// How the pipeline meets memory, through the public API. Tile memory
// (src/pipeline/raster/tile_memory.*): a pass renders each tile in a worker's own images and
// writes the tile back once; on attachments large enough to be written back with streaming
// stores (>= 4 MiB) and on small ones, with partial edge tiles, loaded texels survive where
// nothing is drawn, cleared ones are cleared everywhere, drawn ones hold the draw, for color
// and depth. A big draw (frontend chunks of another size) gives the image that the same
// triangles in small draws give. Store ops: a DontCare attachment is not written back while
// the others are. Tiles without primitives clear in place, each aspect by its load op. Image windows (setOrigin), and the huge-page storage of large images and
// buffers.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>

#include "support/pipeline_test_util.hpp"

namespace softgpu::ptest {
namespace {

/// A recognizable RGBA8 value per pixel.
std::uint32_t pattern(int x, int y) {
  return static_cast<std::uint32_t>(x * 2654435761u) ^ static_cast<std::uint32_t>(y * 40503u) ^ 0x5a000000u;
}

void fillPattern(Image& image) {
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) {
      const std::uint32_t v = pattern(x, y);
      std::memcpy(image.texel(x, y), &v, 4);
    }
}

std::uint32_t texelWord(const Image& image, int x, int y) {
  std::uint32_t v;
  std::memcpy(&v, image.texel(x, y), 4);
  return v;
}

/// Constant red at NDC depth 0.25.
struct RedShader {
  template <class F> struct Varyings {};
  Varyings<float> vertex(const VertexInput& in, vec4& clip) const {
    clip = in.attribute(0);
    return {};
  }
  template <class F> void fragment(const FragmentInput<F, Varyings<F>>&, FragmentOutput<F>& out) const {
    out.color[0] = {F(1.0f), F(0.0f), F(0.0f), F(1.0f)};
  }
};

/// One pass with a pixel-aligned rectangle (two triangles) drawn over [x0, x1) x [y0, y1).
void drawRectangle(Image& color, Image& depth, const ClearValues& clear, int x0, int y0, int x1, int y1,
                   const StoreOps& store = {}) {
  const int w = color.width(), h = color.height();
  const WindowTriangle t[2] = {{{dvec2{double(x0), double(y0)}, dvec2{double(x1), double(y0)}, dvec2{double(x1), double(y1)}}},
                               {{dvec2{double(x0), double(y0)}, dvec2{double(x1), double(y1)}, dvec2{double(x0), double(y1)}}}};
  const std::vector<Vertex> vertices = toVertices(t, w, h, 0.25);
  PipelineState state = standardState();
  state.depth = {true, true, CompareOp::Less};
  const Pipeline<RedShader> pipeline = sharedDevice().createPipeline<RedShader>(state);
  const Buffer buffer = Buffer::fromVector(vertices);
  CommandBuffer cb;
  cb.beginRendering(RenderTarget::of(&color, &depth), clear, store);
  cb.bindPipeline(pipeline);
  cb.bindVertexBuffer(0, buffer);
  cb.draw(static_cast<std::uint32_t>(vertices.size()));
  cb.endRendering();
  sharedDevice().queue().submit(cb).wait();
}

bool inside(int x, int y, int x0, int y0, int x1, int y1) { return x >= x0 && x < x1 && y >= y0 && y < y1; }

class TileMemorySizes : public ::testing::TestWithParam<std::pair<int, int>> {};

TEST_P(TileMemorySizes, LoadedTexelsSurviveAndDrawnOnesAreWrittenBack) {
  const auto [w, h] = GetParam();
  Image color(Format::RGBA8_UNORM, w, h), depth(Format::D32_FLOAT, w, h);
  fillPattern(color);
  depth.clearDepth(0.5f);
  // Across tile borders (64-pixel tiles) and inside the last, partial tile row and column.
  const int x0 = 50, y0 = 60, x1 = 140, y1 = 70, ex0 = w - 7, ey0 = h - 5;
  drawRectangle(color, depth, ClearValues{}, x0, y0, x1, y1);
  drawRectangle(color, depth, ClearValues{}, ex0, ey0, w, h);
  const std::uint32_t red = 0xff0000ffu;  // RGBA8 bytes ff 00 00 ff, little endian
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const bool drawn = inside(x, y, x0, y0, x1, y1) || inside(x, y, ex0, ey0, w, h);
      ASSERT_EQ(texelWord(color, x, y), drawn ? red : pattern(x, y)) << x << ", " << y;
      ASSERT_EQ(depth.readDepth(x, y), drawn ? 0.25f : 0.5f) << x << ", " << y;
    }
}

TEST_P(TileMemorySizes, ClearsReachEveryTexelAndDrawsLandOnThem) {
  const auto [w, h] = GetParam();
  Image color(Format::RGBA8_UNORM, w, h), depth(Format::D32_FLOAT, w, h);
  fillPattern(color);
  ClearValues clear;
  clear.color[0] = vec4{0.0f, 0.0f, 1.0f, 1.0f};
  clear.depth = 1.0f;
  drawRectangle(color, depth, clear, 10, 20, 30, 40);
  const std::uint32_t blue = 0xffff0000u, red = 0xff0000ffu;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const bool drawn = inside(x, y, 10, 20, 30, 40);
      ASSERT_EQ(texelWord(color, x, y), drawn ? red : blue) << x << ", " << y;
      ASSERT_EQ(depth.readDepth(x, y), drawn ? 0.25f : 1.0f) << x << ", " << y;
    }
}

TEST_P(TileMemorySizes, DontCareAttachmentsAreNotWrittenBack) {
  const auto [w, h] = GetParam();
  Image color(Format::RGBA8_UNORM, w, h), depth(Format::D32_FLOAT, w, h);
  fillPattern(color);
  depth.clearDepth(0.5f);
  ClearValues clear;
  clear.color[0] = vec4{0.0f, 0.0f, 1.0f, 1.0f};
  clear.depth = 1.0f;  // the draw at 0.25 passes the cleared depth, not the stale 0.5's
  StoreOps store;
  store.depth = StoreOp::DontCare;
  drawRectangle(color, depth, clear, 10, 20, 30, 40, store);
  const std::uint32_t blue = 0xffff0000u, red = 0xff0000ffu;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      ASSERT_EQ(texelWord(color, x, y), inside(x, y, 10, 20, 30, 40) ? red : blue) << x << ", " << y;
      ASSERT_EQ(depth.readDepth(x, y), 0.5f) << x << ", " << y;
    }

  // And the other way round: the color is left, the depth stored.
  fillPattern(color);
  store = {};
  store.color[0] = StoreOp::DontCare;
  drawRectangle(color, depth, clear, 10, 20, 30, 40, store);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      ASSERT_EQ(texelWord(color, x, y), pattern(x, y)) << x << ", " << y;
      ASSERT_EQ(depth.readDepth(x, y), inside(x, y, 10, 20, 30, 40) ? 0.25f : 1.0f) << x << ", " << y;
    }
}

// Tiles that nothing is drawn to skip tile memory and are cleared in the attachments
// themselves: every sample plane, and only the aspects the pass clears (the stencil here is
// loaded, so it keeps its values under the cleared depth).
TEST(EmptyTiles, ClearEverySampleAndOnlyTheClearedAspects) {
  for (int samples : {1, 4}) {
    const int w = 150, h = 70;
    Image color(Format::RGBA8_UNORM, w, h, samples), depth(Format::D24_UNORM_S8_UINT, w, h, samples);
    color.clear({1.0f, 1.0f, 1.0f, 1.0f});
    depth.clearDepth(0.5f);
    depth.clearStencil(7);
    ClearValues clear;
    clear.color[0] = vec4{0.0f, 0.0f, 1.0f, 1.0f};
    clear.depth = 1.0f;
    CommandBuffer cb;
    cb.beginRendering(RenderTarget::of(&color, &depth), clear);
    cb.endRendering();
    sharedDevice().queue().submit(cb).wait();
    for (int s = 0; s < samples; ++s)
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          const vec4 c = color.readColor(x, y, s);
          ASSERT_TRUE(c.x == 0.0f && c.y == 0.0f && c.z == 1.0f && c.w == 1.0f) << samples << " samples " << x << ", " << y;
          ASSERT_EQ(depth.readDepth(x, y, s), 1.0f) << samples << " samples " << x << ", " << y;
        }
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) ASSERT_EQ(depth.readStencil(x, y), 7) << x << ", " << y;
  }
}

// 1201 x 901 RGBA8 is 4.3 MB: written back with streaming stores; 201 x 131: with memcpy.
// Both leave partial tiles at the right and bottom.
INSTANTIATE_TEST_SUITE_P(Sizes, TileMemorySizes, ::testing::Values(std::pair{1201, 901}, std::pair{201, 131}));

TEST(DrawSplitting, ABigDrawRendersAsTheSameTrianglesInSmallDraws) {
  constexpr int kW = 320, kH = 200, kTriangles = 24000, kDraws = 6;  // 4,000 per small draw
  Rng rng(77);
  std::vector<Vertex> vertices;
  for (int i = 0; i < kTriangles; ++i) {
    const double cx = rng.uniform(-10, kW + 10), cy = rng.uniform(-10, kH + 10);
    const double spread = i % 40 == 0 ? 60.0 : 4.0;
    const vec4 color{float(rng.unit()), float(rng.unit()), float(rng.unit()), 1.0f};
    for (int k = 0; k < 3; ++k)
      vertices.push_back({windowToClip(cx + rng.uniform(-spread, spread), cy + rng.uniform(-spread, spread), kW, kH,
                                       rng.uniform(0.0, 1.0), rng.uniform(0.5, 2.0)),
                          color});
  }
  PipelineState state = standardState();
  state.depth = {true, true, CompareOp::LessOrEqual};
  state.vertexLayout = standardLayout();
  const Pipeline<AttributeShader> pipeline = sharedDevice().createPipeline<AttributeShader>(state);
  const Buffer buffer = Buffer::fromVector(vertices);
  const auto render = [&](int draws) {
    TargetSpec spec = TargetSpec::sized(kW, kH, Format::D32_FLOAT);
    spec.colorFormat = Format::RGBA8_UNORM;
    return runPass(sharedDevice(), spec, [&](CommandBuffer& cb) {
      cb.bindPipeline(pipeline);
      cb.bindVertexBuffer(0, buffer);
      const std::uint32_t perDraw = 3 * kTriangles / draws;
      for (int d = 0; d < draws; ++d) cb.draw(perDraw, 1, d * perDraw);
    });
  };
  const Frame big = render(1), small = render(kDraws);
  EXPECT_EQ(big.total().primitivesRasterized, small.total().primitivesRasterized);
  EXPECT_GT(big.countNot(vec4{0.0f, 0.0f, 0.0f, 0.0f}), kW * kH / 2);
  ASSERT_EQ(big.color.size(), small.color.size());
  for (std::size_t i = 0; i < big.color.size(); ++i) {
    ASSERT_EQ(big.color[i], small.color[i]) << "pixel " << i;
    ASSERT_EQ(big.depth[i], small.depth[i]) << "pixel " << i;
  }
}

TEST(ImageWindow, PerPixelCallsTakeTheLargerImagesCoordinates) {
  Image window(Format::RGBA8_UNORM, 4, 3);
  window.setOrigin(64, 128);
  window.clear({0.0f, 1.0f, 0.0f, 1.0f});  // the whole window
  EXPECT_EQ(window.texel(64, 128), window.bytes().data());
  EXPECT_EQ(window.texel(67, 130), window.bytes().data() + 2 * window.rowPitch() + 3 * 4);
  EXPECT_EQ(window.readColor(67, 130).y, 1.0f);
  const std::uint32_t v = 0x01020304u;
  std::memcpy(window.texel(65, 129), &v, 4);
  const std::vector<std::uint8_t> rgba = window.readRGBA8();
  ASSERT_EQ(rgba.size(), 4u * 3u * 4u);
  EXPECT_EQ(rgba[(1 * 4 + 1) * 4 + 0], 0x04);  // pixel (65, 129) is the window's (1, 1)
  EXPECT_EQ(rgba[0 * 4 + 1], 255);

  Image depth(Format::D32_FLOAT, 2, 2);
  depth.setOrigin(10, 20);
  depth.clearDepth(0.75f);
  EXPECT_EQ(depth.readDepth(11, 21), 0.75f);
  EXPECT_EQ(depth.readFloats(), std::vector<float>(4, 0.75f));
}

TEST(LargeStorage, ImagesAndBuffersOfHugePageSizeAreAlignedAndUsable) {
  const Image image(Format::RGBA8_UNORM, 1024, 1024);  // 4 MiB
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(image.bytes().data()) % (std::uintptr_t{2} << 20), 0u);
  EXPECT_EQ(image.readColor(1023, 1023).x, 0.0f);  // zero-initialized, every page
  Buffer buffer(std::size_t{3} << 20);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(buffer.data()) % (std::uintptr_t{2} << 20), 0u);
  buffer.data()[buffer.size() - 1] = std::byte{7};
  const Buffer copy = buffer;
  EXPECT_EQ(copy.data()[copy.size() - 1], std::byte{7});
  const Buffer small(100);  // below a huge page: ordinary storage
  EXPECT_EQ(small.size(), 100u);
}

}  // namespace
}  // namespace softgpu::ptest

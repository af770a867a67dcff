// The public API's contract: misuse throws ApiError with a message naming the problem
// (draws outside rendering or without a pipeline, drawIndexed without indices, setUniforms
// with another shader type, bad attachments, bad pipeline state and viewports, bad image
// sizes and device options), the device stays usable after an error; the scissor and the
// viewport bound fragments; color write masks; several color attachments written by one
// shader; clear versus load; and determinism: 1, 2, 3 and 8 threads with 16, 64 and 256 px
// tiles give bit-identical images and equal statistics on a scene of thousands of
// overlapping random triangles (more than one frontend chunk), lines and points, with and
// without the depth test.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "support/pipeline_test_util.hpp"

namespace softgpu::ptest {
namespace {

constexpr int kW = 64, kH = 64;

/// Expects `f` to throw ApiError whose message contains `part`.
template <class Fn> void expectApiError(Fn&& f, const std::string& part) {
  try {
    f();
    ADD_FAILURE() << "no ApiError (expected one mentioning \"" << part << "\")";
  } catch (const ApiError& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << "message: " << e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "threw something other than ApiError: " << e.what();
  }
}

std::vector<Vertex> fullScreen(double z = 0.5) {
  // A triangle covering NDC [-1, 1]^2 (and more, inside the guard band).
  return {{{-1.0f, -1.0f, float(z), 1.0f}, {}}, {{3.0f, -1.0f, float(z), 1.0f}, {}}, {{-1.0f, 3.0f, float(z), 1.0f}, {}}};
}

TEST(PipelineApi, RecordingErrorsThrowWithAMessage) {
  Device& device = sharedDevice();
  const Pipeline<IdShader> pipeline = device.createPipeline<IdShader>(standardState());
  Image color(Format::RGBA8_UNORM, 8, 8);
  const Buffer buffer = Buffer::fromVector(fullScreen());
  {
    CommandBuffer cb;
    cb.bindPipeline(pipeline);
    expectApiError([&] { cb.draw(3); }, "outside beginRendering");
    expectApiError([&] { cb.drawIndexed(3); }, "outside beginRendering");
    expectApiError([&] { cb.endRendering(); }, "not begun");
  }
  {
    CommandBuffer cb;
    cb.beginRendering(RenderTarget::of(&color));
    expectApiError([&] { cb.draw(3); }, "no pipeline");
    expectApiError([&] { cb.beginRendering(RenderTarget::of(&color)); }, "already begun");
    cb.bindPipeline(pipeline);
    expectApiError([&] { cb.drawIndexed(3); }, "no index buffer");
    expectApiError([&] { cb.setUniforms(AttributeShader{}); }, "shader type");
    cb.setUniforms(IdShader{2.0f});  // the right type is fine
    expectApiError([&] { cb.bindVertexBuffer(kMaxVertexBindings, buffer); }, "binding");
    expectApiError([&] { cb.bindVertexBuffer(0, buffer, buffer.size() + 1); }, "offset");
    expectApiError([&] { cb.bindIndexBuffer(buffer, IndexType::U16, buffer.size() + 1); }, "offset");
  }
  {
    CommandBuffer cb;
    expectApiError([&] { cb.setUniforms(IdShader{}); }, "shader type");  // nothing bound
  }
  expectApiError([] { Fence{}.wait(); }, "no submission");
  expectApiError([] { (void)Fence{}.drawStatistics(); }, "no submission");
  Buffer small(4);
  const std::array<float, 1> one{1.0f};
  expectApiError([&] { small.write(2, std::as_bytes(std::span(one))); }, "do not fit");
}

TEST(PipelineApi, BadAttachmentsThrowAtSubmitAndTheDeviceStaysUsable) {
  Device& device = sharedDevice();
  const Pipeline<IdShader> pipeline = device.createPipeline<IdShader>(standardState());
  const Buffer buffer = Buffer::fromVector(fullScreen());
  Image a(Format::RGBA32_FLOAT, 16, 16), b(Format::RGBA32_FLOAT, 16, 8), depth(Format::D32_FLOAT, 8, 16);
  Image depthAsColor(Format::D16_UNORM, 16, 16), colorAsDepth(Format::RGBA8_UNORM, 16, 16);
  const auto submitWith = [&](const RenderTarget& target) {
    CommandBuffer cb;
    cb.beginRendering(target);
    cb.bindPipeline(pipeline);
    cb.bindVertexBuffer(0, buffer);
    cb.draw(3);
    cb.endRendering();
    return device.queue().submit(cb);
  };
  RenderTarget two = RenderTarget::of(&a);
  two.color[1] = &b;
  two.colorCount = 2;
  expectApiError([&] { submitWith(two); }, "16x8");
  expectApiError([&] { submitWith(RenderTarget::of(&a, &depth)); }, "8x16");
  expectApiError([&] { submitWith(RenderTarget::of(&depthAsColor)); }, "depth format");
  expectApiError([&] { submitWith(RenderTarget::of(&a, &colorAsDepth)); }, "color format");
  RenderTarget nullColor;
  nullColor.colorCount = 1;
  expectApiError([&] { submitWith(nullColor); }, "null");
  expectApiError([&] { submitWith(RenderTarget{}); }, "no attachment");
  // After all that, a good submission renders.
  const Fence fence = submitWith(RenderTarget::of(&a));
  fence.wait();
  EXPECT_TRUE(fence.signaled());
  EXPECT_EQ(fence.drawStatistics().at(0).fragmentsShaded, 256u);
  EXPECT_EQ(a.readColor(5, 5).x, 1.0f);
}

TEST(PipelineApi, BadPipelineStateThrowsAtCreation) {
  Device& device = sharedDevice();
  const auto create = [&](const PipelineState& s) { (void)device.createPipeline<IdShader>(s); };
  for (const Viewport& vp : {Viewport{0, 0, 0, 10}, Viewport{0, 0, 10, -1}, Viewport{0, 0, std::nanf(""), 10},
                             Viewport{0, 0, 10, std::numeric_limits<float>::infinity()},
                             Viewport{std::numeric_limits<float>::infinity(), 0, 10, 10}}) {
    PipelineState s = standardState();
    s.viewport = vp;
    expectApiError([&] { create(s); }, "viewport");
  }
  for (auto [lo, hi] : {std::pair{-0.1f, 1.0f}, std::pair{0.0f, 1.5f}, std::pair{std::nanf(""), 1.0f}}) {
    PipelineState s = standardState();
    s.viewport = Viewport{0, 0, 10, 10, lo, hi};
    expectApiError([&] { create(s); }, "minDepth");
  }
  {
    PipelineState s = standardState();
    s.vertexLayout.attributes.push_back({3, 5, VertexFormat::Float2, 0});
    expectApiError([&] { create(s); }, "binding 5");
  }
  {
    PipelineState s = standardState();
    s.vertexLayout.attributes.push_back({kMaxVertexAttributes, 0, VertexFormat::Float2, 0});
    expectApiError([&] { create(s); }, "location");
  }
  {
    PipelineState s = standardState();
    s.vertexLayout.bindings.push_back({kMaxVertexBindings, 4, InputRate::Vertex});
    expectApiError([&] { create(s); }, "binding");
  }
  for (float size : {0.0f, -1.0f, std::nanf(""), std::numeric_limits<float>::infinity()}) {
    PipelineState s = standardState(Topology::PointList);
    s.pointSize = size;
    expectApiError([&] { create(s); }, "pointSize");
  }
  {
    PipelineState s = standardState();
    s.scissor = Rect{0, 0, -1, 4};
    expectApiError([&] { create(s); }, "scissor");
  }
}

TEST(PipelineApi, BadImageSizesAndDeviceOptionsThrow) {
  expectApiError([] { Image(Format::RGBA8_UNORM, 0, 4); }, "0x4");
  expectApiError([] { Image(Format::RGBA8_UNORM, 4, 0); }, "4x0");
  expectApiError([] { Image(Format::RGBA8_UNORM, -3, 4); }, "-3x4");
  expectApiError([] { Image(Format::R32_FLOAT, Image::kMaxDimension + 1, 1); }, "16385");
  expectApiError([] { Image(Format::R32_FLOAT, 1, Image::kMaxDimension + 1); }, "16385");
  EXPECT_NO_THROW(Image(Format::R32_FLOAT, Image::kMaxDimension, 1));
  expectApiError([] { Device d(DeviceOptions{.threads = -1, .tileSize = 64}); }, "threads");
  expectApiError([] { Device d(DeviceOptions{.threads = 1, .tileSize = 48}); }, "tileSize");
  expectApiError([] { Device d(DeviceOptions{.threads = 1, .tileSize = 4}); }, "tileSize");
  expectApiError([] { Device d(DeviceOptions{.threads = 1, .tileSize = 512}); }, "tileSize");
}

std::vector<std::uint8_t> rectMask(int x0, int y0, int x1, int y1) {  // [x0, x1) x [y0, y1)
  std::vector<std::uint8_t> m(kW * kH, 0);
  for (int y = std::max(0, y0); y < std::min(kH, y1); ++y)
    for (int x = std::max(0, x0); x < std::min(kW, x1); ++x) m[static_cast<std::size_t>(y) * kW + x] = 1;
  return m;
}

TEST(PipelineApi, ScissorAndViewportBoundFragments) {
  const auto drawn = [&](std::optional<Viewport> vp, std::optional<Rect> scissor,
                         std::vector<Vertex> verts = fullScreen()) {
    PipelineState s = standardState();
    s.viewport = vp;
    s.scissor = scissor;
    return drawVertices(sharedDevice(), TargetSpec::sized(kW, kH), s, IdShader{}, verts).maskOfX();
  };
  EXPECT_EQ(drawn(std::nullopt, std::nullopt), rectMask(0, 0, kW, kH));
  EXPECT_EQ(drawn(std::nullopt, Rect{10, 12, 20, 16}), rectMask(10, 12, 30, 28));
  EXPECT_EQ(drawn(std::nullopt, Rect{-5, -7, 20, 20}), rectMask(0, 0, 15, 13));
  EXPECT_EQ(drawn(std::nullopt, Rect{50, 60, 100, 100}), rectMask(50, 60, 64, 64));
  EXPECT_EQ(drawn(std::nullopt, Rect{10, 10, 0, 5}), rectMask(0, 0, 0, 0));
  EXPECT_EQ(drawn(std::nullopt, Rect{100, 10, 5, 5}), rectMask(0, 0, 0, 0));
  // The viewport maps NDC [-1, 1]^2 onto its rectangle, and bounds fragments even where the
  // triangle reaches past NDC 1 (the guard band): GPUs scissor to the viewport.
  EXPECT_EQ(drawn(Viewport{8, 4, 32, 48}, std::nullopt), rectMask(8, 4, 40, 52));
  EXPECT_EQ(drawn(Viewport{8, 4, 32, 48}, Rect{0, 30, 20, 64}), rectMask(8, 30, 20, 52));
  EXPECT_EQ(drawn(Viewport{-16, 40, 48, 48}, std::nullopt), rectMask(0, 40, 32, 64));
  // A fractional viewport: [8.5, 40.5) x [4.25, 52.25) holds the centers of columns 8..39
  // (8.5 lies on its left edge) and rows 4..51.
  const std::vector<Vertex> quad = {{{-1, -1, 0.5f, 1}, {}}, {{1, -1, 0.5f, 1}, {}}, {{1, 1, 0.5f, 1}, {}},
                                    {{-1, -1, 0.5f, 1}, {}}, {{1, 1, 0.5f, 1}, {}},  {{-1, 1, 0.5f, 1}, {}}};
  EXPECT_EQ(drawn(Viewport{8.5f, 4.25f, 32, 48}, std::nullopt, quad), rectMask(8, 4, 40, 52));
  // The quad's own edges decide inside a larger viewport: NDC +-0.5 of a 64 px viewport.
  std::vector<Vertex> half = quad;
  for (Vertex& v : half) v.position = {v.position.x * 0.5f, v.position.y * 0.5f, 0.5f, 1.0f};
  EXPECT_EQ(drawn(std::nullopt, std::nullopt, half), rectMask(16, 16, 48, 48));
  // Lines and points are bounded by the viewport and scissor too.
  PipelineState points = standardState(Topology::PointList);
  points.pointSize = 9.0f;
  points.scissor = Rect{0, 0, 12, 64};
  const Frame p = drawVertices(sharedDevice(), TargetSpec::sized(kW, kH), points, IdShader{},
                               std::vector<Vertex>{{windowToClip(10.5, 10.5, kW, kH), {}}});
  EXPECT_EQ(p.maskOfX(), rectMask(6, 6, 12, 15));
}

/// Writes constant colors to attachments 0..7: attachment k gets (k + 1) / 8 * (1, 0.5, 0.25, 1).
struct MultiTargetShader {
  template <class F> struct Varyings {};
  static constexpr int colorOutputs = kMaxColorAttachments;
  Varyings<float> vertex(const VertexInput& in, vec4& clip) const {
    clip = in.attribute(0);
    return {};
  }
  template <class F> void fragment(const FragmentInput<F, Varyings<F>>&, FragmentOutput<F, colorOutputs>& out) const {
    for (int k = 0; k < colorOutputs; ++k) {
      const float s = float(k + 1) / 8.0f;
      out.color[k] = {F(s), F(s * 0.5f), F(s * 0.25f), F(1.0f)};
    }
  }
};

TEST(PipelineApi, ColorWriteMaskKeepsMaskedChannels) {
  const vec4 clearValue{0.1f, 0.2f, 0.3f, 0.4f};
  const std::pair<std::uint8_t, vec4> cases[] = {
      {RGBA, {0.125f, 0.0625f, 0.03125f, 1.0f}},
      {std::uint8_t(R | B), {0.125f, 0.2f, 0.03125f, 0.4f}},
      {std::uint8_t(G | A), {0.1f, 0.0625f, 0.3f, 1.0f}},
      {0, clearValue},
  };
  for (const auto& [mask, want] : cases) {
    PipelineState s = standardState();
    s.colorWriteMask[0] = mask;
    TargetSpec spec = TargetSpec::sized(kW, kH);
    spec.clearColor = clearValue;
    const Frame f = drawVertices(sharedDevice(), spec, s, MultiTargetShader{}, fullScreen());
    EXPECT_EQ(f.at(20, 30), want) << "mask " << int(mask);
    EXPECT_EQ(f.at(63, 63), want) << "mask " << int(mask);
  }
}

TEST(PipelineApi, OneShaderWritesSeveralAttachments) {
  // Eight attachments of three formats, some cleared, one loaded, two with write masks.
  std::vector<std::unique_ptr<Image>> images;
  const Format formats[] = {Format::RGBA32_FLOAT, Format::RGBA8_UNORM, Format::R32_FLOAT, Format::RGBA32_FLOAT,
                            Format::RGBA8_UNORM,  Format::RGBA32_FLOAT, Format::R32_FLOAT, Format::RGBA32_FLOAT};
  RenderTarget target;
  ClearValues clear;
  for (int k = 0; k < kMaxColorAttachments; ++k) {
    images.push_back(std::make_unique<Image>(formats[k], 32, 32));
    images.back()->clear({0.75f, 0.75f, 0.75f, 0.75f});
    target.color[k] = images.back().get();
    if (k != 3) clear.color[k] = vec4{0.0f, 0.0f, 0.0f, 0.0f};  // attachment 3 is loaded
  }
  target.colorCount = kMaxColorAttachments;
  Image depth(Format::D32_FLOAT, 32, 32);
  target.depth = &depth;
  clear.depth = 0.25f;
  PipelineState s = standardState();
  s.colorWriteMask[5] = 0;
  s.colorWriteMask[7] = R;
  // The triangle covers only the left half (NDC x < 0), so clear and load show on the right.
  const std::vector<Vertex> left = {{{-1, -1, 0.5f, 1}, {}}, {{0, -1, 0.5f, 1}, {}}, {{0, 1, 0.5f, 1}, {}},
                                    {{-1, -1, 0.5f, 1}, {}}, {{0, 1, 0.5f, 1}, {}}, {{-1, 1, 0.5f, 1}, {}}};
  const Pipeline<MultiTargetShader> p = sharedDevice().createPipeline<MultiTargetShader>(s);
  const Buffer vb = Buffer::fromVector(left);
  CommandBuffer cb;
  cb.beginRendering(target, clear);
  cb.bindPipeline(p);
  cb.bindVertexBuffer(0, vb);
  cb.draw(6);
  cb.endRendering();
  sharedDevice().queue().submit(cb).wait();
  for (int k = 0; k < kMaxColorAttachments; ++k) {
    const float v = float(k + 1) / 8.0f;
    vec4 written{v, v * 0.5f, v * 0.25f, 1.0f};
    vec4 background = k == 3 ? vec4{0.75f, 0.75f, 0.75f, 0.75f} : vec4{0, 0, 0, 0};
    if (k == 5) written = background;
    if (k == 7) written = {v, 0, 0, 0};
    const auto asStored = [&](vec4 c) {  // the attachment's own rounding
      std::byte texel[16];
      encodeColor(formats[k], c, texel);
      return decodeColor(formats[k], texel);
    };
    EXPECT_EQ(images[k]->readColor(4, 10), asStored(written)) << "attachment " << k << " (drawn half)";
    EXPECT_EQ(images[k]->readColor(28, 10), asStored(background)) << "attachment " << k << " (other half)";
  }
  EXPECT_EQ(depth.readDepth(28, 10), 0.25f) << "depth cleared (no depth test, so no writes)";
}

TEST(PipelineApi, ClearValuesAndLoad) {
  Image color(Format::RGBA8_UNORM, 20, 20), srgb(Format::RGBA8_SRGB, 20, 20), depth(Format::D16_UNORM, 20, 20);
  color.clear({1.0f, 0.0f, 0.0f, 1.0f});
  depth.clearDepth(0.5f);
  const auto pass = [&](const ClearValues& clear) {
    RenderTarget t = RenderTarget::of(&color, &depth);
    t.color[1] = &srgb;
    t.colorCount = 2;
    CommandBuffer cb;
    cb.beginRendering(t, clear);
    cb.endRendering();  // a pass without draws still clears
    sharedDevice().queue().submit(cb).wait();
  };
  pass(ClearValues{});  // load everything
  EXPECT_EQ(color.readRGBA8()[0], 255);
  EXPECT_EQ(depth.readDepth(3, 3), 32768.0f / 65535.0f);
  ClearValues c;
  c.color[0] = vec4{0.5f, 0.25f, 1.0f, 0.0f};
  c.color[1] = vec4{0.5f, 0.5f, 0.5f, 1.0f};
  c.depth = 1.0f;
  pass(c);
  const std::vector<std::uint8_t> rgba = color.readRGBA8();
  EXPECT_EQ(rgba[0], 128);  // round(0.5 * 255)
  EXPECT_EQ(rgba[1], 64);   // round(0.25 * 255) = 63.75 -> 64
  EXPECT_EQ(rgba[2], 255);
  EXPECT_EQ(rgba[3], 0);
  EXPECT_EQ(srgb.readRGBA8()[0], 188);  // linear 0.5 encodes to sRGB 0.7354 -> 188
  EXPECT_EQ(depth.readDepth(19, 19), 1.0f);
  for (std::size_t i = 0; i < rgba.size(); i += 4) ASSERT_EQ(rgba[i], 128) << "every texel, not just the first tile";
}

// --- determinism over threads and tile sizes ----------------------------------------------

/// Interpolated color, with the window depth as alpha.
struct ColorShader {
  template <class F> struct Varyings {
    vec4T<F> color;
  };
  Varyings<float> vertex(const VertexInput& in, vec4& clip) const {
    clip = in.attribute(0);
    return {in.attribute(1)};
  }
  template <class F> void fragment(const FragmentInput<F, Varyings<F>>& in, FragmentOutput<F>& out) const {
    out.color[0] = {in.varyings.color.x, in.varyings.color.y, in.varyings.color.z, in.fragCoord.z};
  }
};

struct Scene {
  std::vector<Vertex> triangles, lines, points;
};

Scene randomScene(int w, int h) {
  Rng rng(2024);
  Scene s;
  const auto vertex = [&](dvec2 center, double spread) {
    const dvec2 p = center + dvec2{rng.uniform(-spread, spread), rng.uniform(-spread, spread)};
    const double wClip = rng.uniform(0.5, 3.0);
    // Depth slightly beyond [0, 1] at some vertices: those triangles cross near or far.
    return Vertex{windowToClip(p.x, p.y, w, h, rng.uniform(-0.1, 1.05), wClip),
                  {float(rng.unit()), float(rng.unit()), float(rng.unit()), 1.0f}};
  };
  for (int i = 0; i < 5000; ++i) {
    const dvec2 c{rng.uniform(-20, w + 20), rng.uniform(-20, h + 20)};
    const double spread = i % 50 == 0 ? 150.0 : i % 5 == 0 ? 30.0 : 6.0;
    for (int k = 0; k < 3; ++k) s.triangles.push_back(vertex(c, spread));
  }
  for (int i = 0; i < 300; ++i) {
    const dvec2 c{rng.uniform(0, w), rng.uniform(0, h)};
    for (int k = 0; k < 2; ++k) s.lines.push_back(vertex(c, 40.0));
  }
  for (int i = 0; i < 300; ++i) s.points.push_back(vertex({rng.uniform(0, w), rng.uniform(0, h)}, 0.0));
  return s;
}

struct Rendered {
  std::vector<std::byte> color, depth;
  std::vector<PipelineStatistics> stats;
};

Rendered renderScene(Device& device, const Scene& scene, int w, int h, bool depthTest) {
  PipelineState tri = standardState(), line = standardState(Topology::LineList), point = standardState(Topology::PointList);
  for (PipelineState* s : {&tri, &line, &point}) s->depth = {depthTest, true, CompareOp::LessOrEqual};
  point.pointSize = 3.0f;
  const Pipeline<ColorShader> pt = device.createPipeline<ColorShader>(tri), pl = device.createPipeline<ColorShader>(line),
                              pp = device.createPipeline<ColorShader>(point);
  const Buffer bt = Buffer::fromVector(scene.triangles), bl = Buffer::fromVector(scene.lines),
               bp = Buffer::fromVector(scene.points);
  Image color(Format::RGBA8_UNORM, w, h), depth(Format::D32_FLOAT, w, h);
  ClearValues clear;
  clear.color[0] = vec4{0.0f, 0.0f, 0.0f, 1.0f};
  clear.depth = 1.0f;
  CommandBuffer cb;
  cb.beginRendering(RenderTarget::of(&color, &depth), clear);
  cb.bindPipeline(pt);
  cb.bindVertexBuffer(0, bt);
  cb.draw(static_cast<std::uint32_t>(scene.triangles.size()));
  cb.bindPipeline(pl);
  cb.bindVertexBuffer(0, bl);
  cb.draw(static_cast<std::uint32_t>(scene.lines.size()));
  cb.bindPipeline(pp);
  cb.bindVertexBuffer(0, bp);
  cb.draw(static_cast<std::uint32_t>(scene.points.size()));
  cb.endRendering();
  const Fence fence = device.queue().submit(cb);
  fence.wait();
  Rendered r;
  r.color.assign(color.bytes().begin(), color.bytes().end());
  r.depth.assign(depth.bytes().begin(), depth.bytes().end());
  r.stats = fence.drawStatistics();
  return r;
}

bool sameStats(const PipelineStatistics& a, const PipelineStatistics& b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

TEST(PipelineApi, ThreadsAndTileSizesGiveBitIdenticalImagesAndStatistics) {
  // 200 x 136: not a multiple of any tile size, so edge tiles are partial.
  const int w = 200, h = 136;
  const Scene scene = randomScene(w, h);
  Device reference(DeviceOptions{.threads = 1, .tileSize = 64});
  for (bool depthTest : {false, true}) {
    const Rendered want = renderScene(reference, scene, w, h, depthTest);
    ASSERT_EQ(want.stats.size(), 3u);
    EXPECT_GT(want.stats[0].primitivesIn, 2048u) << "the scene must span several frontend chunks";
    EXPECT_GT(want.stats[0].depthTestPasses, 50000u);
    EXPECT_GT(want.stats[0].primitivesClipped, 0u);
    EXPECT_GT(want.stats[0].primitivesCulled, 0u);
    for (int threads : {1, 2, 3, 8})
      for (int tile : {16, 64, 256}) {
        Device device(DeviceOptions{.threads = threads, .tileSize = tile});
        const Rendered got = renderScene(device, scene, w, h, depthTest);
        const std::string label = std::to_string(threads) + " threads, " + std::to_string(tile) + " px tiles, depth " +
                                  (depthTest ? "on" : "off");
        EXPECT_TRUE(got.color == want.color) << label << ": color differs";
        EXPECT_TRUE(got.depth == want.depth) << label << ": depth differs";
        ASSERT_EQ(got.stats.size(), want.stats.size());
        for (std::size_t d = 0; d < want.stats.size(); ++d)
          EXPECT_TRUE(sameStats(got.stats[d], want.stats[d])) << label << ": statistics of draw " << d << " differ";
      }
  }
}

TEST(PipelineApi, ThreadCountOption) {
  EXPECT_EQ(Device(DeviceOptions{.threads = 3, .tileSize = 32}).threadCount(), 3);
  EXPECT_GE(Device(DeviceOptions{.threads = 0, .tileSize = 32}).threadCount(), 1);
}

}  // namespace
}  // namespace softgpu::ptest

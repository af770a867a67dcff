// Multiple viewports and scissors (Vulkan "Multiple viewports"), through the public
// API: a vertex shader writing VertexBuiltins::viewportIndex sends each primitive to the
// viewport (and scissor) its provoking vertex selects; one mesh drawn into four quadrants by
// instance gives the image of four draws with one viewport each, clipped and guard-banded
// per viewport; per-viewport scissors; an index past the viewports selects viewport 0; 1 and
// N threads agree; bad viewport lists are ApiErrors naming the field.
#include <gtest/gtest.h>

#include "support/pipeline_test_util.hpp"

namespace softgpu::ptest {
namespace {

constexpr int kW = 64, kH = 64;

/// Color = the payload; viewport index = instanceIndex + `shift`, or, with byTriangle, the
/// triangle's index (vertexIndex / 3) on its provoking vertex and `shift` on the others.
struct ViewportShader {
  template <class F> struct Varyings {
    vec4T<F> value;
  };
  std::uint32_t shift = 0;
  bool byTriangle = false;

  Varyings<float> vertex(const VertexInput& in, vec4& clip, VertexBuiltins& builtins) const {
    clip = in.attribute(0);
    if (byTriangle)
      builtins.viewportIndex = in.vertexIndex % 3 == 0 ? (in.vertexIndex / 3) % 4 : shift;
    else
      builtins.viewportIndex = in.instanceIndex + shift;
    return {in.attribute(1)};
  }
  template <class F> void fragment(const FragmentInput<F, Varyings<F>>& in, FragmentOutput<F>& out) const {
    out.color[0] = in.varyings.value;
  }
};

/// Random triangles over NDC [-1.5, 1.5]^2, so some leave each viewport.
std::vector<Vertex> mesh(std::uint32_t seed, int count) {
  Rng rng(seed);
  std::vector<Vertex> v;
  for (int i = 0; i < 3 * count; ++i)
    v.push_back({{float(rng.uniform(-1.5, 1.5)), float(rng.uniform(-1.5, 1.5)), float(rng.uniform(0.1, 0.9)), 1.0f},
                 {float(rng.unit()), float(rng.unit()), float(rng.unit()), 1.0f}});
  return v;
}

std::vector<Viewport> quadrants() {
  return {{0, 0, 32, 32, 0, 1}, {32, 0, 32, 32, 0, 1}, {0, 32, 32, 32, 0, 1}, {32, 32, 32, 32, 0.5f, 1}};
}

Frame drawMulti(Device& device, const PipelineState& state, const ViewportShader& shader, const std::vector<Vertex>& v,
                std::uint32_t instances) {
  const auto pipeline = device.createPipeline<ViewportShader>(state, shader);
  const Buffer vb = Buffer::fromVector(v);
  return runPass(device, TargetSpec::sized(kW, kH, Format::D32_FLOAT), [&](CommandBuffer& cb) {
    cb.bindPipeline(pipeline);
    cb.bindVertexBuffer(0, vb);
    cb.draw(static_cast<std::uint32_t>(v.size()), instances);
  });
}

/// One draw per viewport, each with a pipeline of that single viewport (and scissor).
Frame drawSeparately(const std::vector<Viewport>& viewports, const std::vector<Rect>& scissors,
                     const std::vector<std::vector<Vertex>>& perViewport) {
  std::vector<Pipeline<AttributeShader>> pipelines;
  std::vector<Buffer> buffers;
  for (std::size_t i = 0; i < viewports.size(); ++i) {
    PipelineState s = standardState();
    s.depth = {true, true, CompareOp::Less};
    s.viewport = viewports[i];
    if (!scissors.empty()) s.scissor = scissors[i];
    pipelines.push_back(sharedDevice().createPipeline<AttributeShader>(s));
    buffers.push_back(Buffer::fromVector(perViewport[i]));
  }
  return runPass(sharedDevice(), TargetSpec::sized(kW, kH, Format::D32_FLOAT), [&](CommandBuffer& cb) {
    for (std::size_t i = 0; i < viewports.size(); ++i) {
      if (perViewport[i].empty()) continue;
      cb.bindPipeline(pipelines[i]);
      cb.bindVertexBuffer(0, buffers[i]);
      cb.draw(static_cast<std::uint32_t>(perViewport[i].size()));
    }
  });
}

PipelineState multiState(const std::vector<Viewport>& viewports, const std::vector<Rect>& scissors = {}) {
  PipelineState s = standardState();
  s.depth = {true, true, CompareOp::Less};
  s.viewports = viewports;
  s.scissors = scissors;
  return s;
}

TEST(PipelineViewports, InstancesIntoFourQuadrantsEqualFourDraws) {
  const std::vector<Vertex> v = mesh(3, 40);
  const Frame got = drawMulti(sharedDevice(), multiState(quadrants()), ViewportShader{}, v, 4);
  const Frame want = drawSeparately(quadrants(), {}, {v, v, v, v});
  EXPECT_EQ(got.color, want.color);
  EXPECT_EQ(got.depth, want.depth);
  EXPECT_GT(got.countNot(vec4{0, 0, 0, 0}), 3000);
}

TEST(PipelineViewports, PerViewportScissors) {
  const std::vector<Rect> scissors{{4, 4, 20, 20}, {32, 0, 32, 32}, {0, 40, 64, 8}, {50, 50, 100, 100}};
  const std::vector<Vertex> v = mesh(4, 40);
  const Frame got = drawMulti(sharedDevice(), multiState(quadrants(), scissors), ViewportShader{}, v, 4);
  const Frame want = drawSeparately(quadrants(), scissors, {v, v, v, v});
  EXPECT_EQ(got.color, want.color);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x)
      if (x < 32 && y < 32 && (x < 4 || y < 4 || x >= 24 || y >= 24)) {
        EXPECT_EQ(got.at(x, y).w, 0.0f) << x << "," << y;
      }
}

TEST(PipelineViewports, TheProvokingVertexSelects) {
  // Triangle t goes to viewport t % 4: only its first vertex writes that index.
  const std::vector<Vertex> v = mesh(5, 40);
  std::vector<std::vector<Vertex>> perViewport(4);
  for (std::size_t t = 0; 3 * t < v.size(); ++t)
    perViewport[t % 4].insert(perViewport[t % 4].end(), v.begin() + 3 * t, v.begin() + 3 * t + 3);
  ViewportShader shader;
  shader.byTriangle = true;
  shader.shift = 2;
  const Frame got = drawMulti(sharedDevice(), multiState(quadrants()), shader, v, 1);
  const Frame want = drawSeparately(quadrants(), {}, perViewport);
  EXPECT_EQ(got.color, want.color);
}

TEST(PipelineViewports, AnIndexPastTheViewportsSelectsViewportZero) {
  const std::vector<Vertex> v = mesh(6, 20);
  ViewportShader shader;
  shader.shift = 4;  // instances 0, 1 write 4 and 5 with four viewports
  const Frame got = drawMulti(sharedDevice(), multiState(quadrants()), shader, v, 2);
  const Frame want = drawSeparately({quadrants()[0]}, {}, {v});
  EXPECT_EQ(got.color, want.color);
  // A shader writing an index with a single viewport: always that viewport.
  PipelineState single = standardState();
  single.depth = {true, true, CompareOp::Less};
  const Frame one = drawMulti(sharedDevice(), single, ViewportShader{}, v, 3);
  const Frame whole = drawSeparately({Viewport{0, 0, kW, kH, 0, 1}}, {}, {v});
  EXPECT_EQ(one.color, whole.color);
}

TEST(PipelineViewports, OneAndSeveralThreadsAgree) {
  std::vector<Vertex> v;
  for (std::uint32_t seed = 10; seed < 20; ++seed) {
    const auto m = mesh(seed, 300);
    v.insert(v.end(), m.begin(), m.end());
  }
  Device one(DeviceOptions{.threads = 1, .tileSize = 64});
  Device many(DeviceOptions{.threads = 3, .tileSize = 16});
  const Frame a = drawMulti(one, multiState(quadrants()), ViewportShader{}, v, 4);
  const Frame b = drawMulti(many, multiState(quadrants()), ViewportShader{}, v, 4);
  EXPECT_EQ(a.color, b.color);
  EXPECT_EQ(a.depth, b.depth);
}

TEST(PipelineViewports, EachViewportClampsDepthToItsOwnRange) {
  // With depth clamp nothing is clipped at near and far: fragments beyond a viewport's depth
  // range take its nearer bound, whichever viewport's primitive they are. The right half's
  // range is reversed (minDepth > maxDepth), so its window depth falls as NDC depth rises.
  const std::vector<Viewport> halves = {{0, 0, 32, 64, 0.2f, 0.4f}, {32, 0, 32, 64, 0.9f, 0.6f}};
  PipelineState s = multiState(halves);
  s.depthClampEnable = true;
  s.depth = {true, true, CompareOp::Always};
  for (const float z : {-3.0f, 3.0f}) {
    const vec4 color{1, 1, 1, 1};
    const std::vector<Vertex> screen = {{{-1, -1, z, 1}, color}, {{1, -1, z, 1}, color}, {{1, 1, z, 1}, color},
                                        {{-1, -1, z, 1}, color}, {{1, 1, z, 1}, color},  {{-1, 1, z, 1}, color}};
    const Frame f = drawMulti(sharedDevice(), s, ViewportShader{}, screen, 2);  // instance i: viewport i
    const float left = z < 0 ? 0.2f : 0.4f, right = z < 0 ? 0.9f : 0.6f;
    for (int y = 0; y < kH; y += 7)
      for (int x = 0; x < kW; x += 3) EXPECT_EQ(f.depthAt(x, y), x < 32 ? left : right) << x << "," << y << " z " << z;
  }
}

TEST(PipelineViewports, ViewportsAndScissorsFarOutsideTheTargetDrawNothingThere) {
  // A viewport may lie anywhere and a scissor reach past the target: the pixels that can
  // receive fragments are clamped to the target (so bounds fit a record's 16 bits), and what
  // lies beyond draws nothing, at 2^15 pixels and beyond as below it.
  const std::vector<Vertex> v = mesh(7, 40);
  const Viewport inside{0, 0, 32, 32, 0, 1};
  for (const float far : {64.0f, 32768.0f, 1e9f}) {
    const std::vector<Viewport> viewports = {inside, {far, 0, 64, 64, 0, 1}, {0, far, 64, 64, 0, 1}, {-far, -far, 16, 16, 0, 1}};
    const Frame got = drawMulti(sharedDevice(), multiState(viewports), ViewportShader{}, v, 4);
    const Frame want = drawSeparately({inside}, {}, {v});
    EXPECT_EQ(got.color, want.color) << "viewports at " << far;
    const auto edge = static_cast<std::int32_t>(std::min(far, 1e9f));
    const std::vector<Rect> scissors = {{0, 0, 64, 64}, {edge, 0, 64, 64}, {0, edge, 64, 64}, {-edge, -edge, 8, 8}};
    const Frame scissored =
        drawMulti(sharedDevice(), multiState(std::vector<Viewport>(4, inside), scissors), ViewportShader{}, v, 4);
    EXPECT_EQ(scissored.color, want.color) << "scissors at " << edge;
  }
}

TEST(PipelineViewports, BadViewportListsAreApiErrors) {
  const auto expectError = [](const PipelineState& s, const std::string& part) {
    try {
      (void)sharedDevice().createPipeline<IdShader>(s);
      ADD_FAILURE() << "no ApiError mentioning " << part;
    } catch (const ApiError& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  PipelineState s = multiState(std::vector<Viewport>(kMaxViewports + 1, Viewport{0, 0, 8, 8, 0, 1}));
  expectError(s, "at most 16");
  s = multiState(quadrants());
  s.viewport = Viewport{0, 0, 8, 8, 0, 1};
  expectError(s, "either viewport or viewports");
  s = multiState(quadrants(), {Rect{0, 0, 8, 8}});
  expectError(s, "counts must match");
  s = multiState(quadrants(), std::vector<Rect>(4, Rect{0, 0, 8, 8}));
  s.scissor = Rect{0, 0, 4, 4};
  expectError(s, "either scissor or scissors");
  std::vector<Viewport> bad = quadrants();
  bad[2].width = 0.0f;
  expectError(multiState(bad), "viewports[2]");
  expectError(multiState(quadrants(), {Rect{}, Rect{}, Rect{}, Rect{0, 0, -1, 4}}), "scissors[3]");
}

}  // namespace
}  // namespace softgpu::ptest

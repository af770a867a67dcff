// Indirect draws (vkCmdDrawIndirect / vkCmdDrawIndexedIndirect layouts), through the public
// API: parameters read from a buffer at an offset give the image and statistics of the same
// direct draws, for one and several records with a stride, indexed with firstIndex,
// vertexOffset and firstInstance; the records are read at submit (a write after recording
// counts); a zero drawCount draws nothing; misaligned offsets or strides and records past
// the buffer are ApiErrors at record time, and a buffer shrunk after recording at submit.
#include <gtest/gtest.h>

#include <cstring>

#include "support/pipeline_test_util.hpp"

namespace softgpu::ptest {
namespace {

constexpr int kW = 64, kH = 64;

/// Location 0: position (per vertex); location 2: an NDC offset per instance (binding 1).
/// Color: (instance + 1, vertex index of the provoking vertex, attribute 1 x, 1).
struct Shader {
  template <class F> struct Varyings {
    F instance, vertex, payload;
  };
  static constexpr std::array<Interpolation, 3> interpolation{Interpolation::Flat, Interpolation::Flat,
                                                              Interpolation::Perspective};
  Varyings<float> vertex(const VertexInput& in, vec4& clip) const {
    clip = in.attribute(0);
    clip.x += in.attribute(2).x * clip.w;
    clip.y += in.attribute(2).y * clip.w;
    return {float(in.instanceIndex), float(in.vertexIndex), in.attribute(1).x};
  }
  template <class F> void fragment(const FragmentInput<F, Varyings<F>>& in, FragmentOutput<F>& out) const {
    out.color[0] = {in.varyings.instance + F(1.0f), in.varyings.vertex, in.varyings.payload, F(1.0f)};
  }
};

PipelineState layoutState() {
  PipelineState s = standardState();
  s.vertexLayout.bindings.push_back({1, sizeof(vec2), InputRate::Instance});
  s.vertexLayout.attributes.push_back({2, 1, VertexFormat::Float2, 0});
  return s;
}

/// Eight small triangles in a row (vertices 0..23) and instance offsets moving down by 8 px.
struct Scene {
  Buffer vertices, instances, indices;
  Scene() {
    std::vector<Vertex> v;
    for (int t = 0; t < 8; ++t) {
      const double x = 1 + 8 * t;
      v.push_back({windowToClip(x, 1, kW, kH), {0.1f * t, 0, 0, 1}});
      v.push_back({windowToClip(x, 7, kW, kH), {0.1f * t + 0.05f, 0, 0, 1}});
      v.push_back({windowToClip(x + 6, 1, kW, kH), {0.1f * t + 0.02f, 0, 0, 1}});
    }
    vertices = Buffer::fromVector(v);
    std::vector<vec2> offsets;
    for (int k = 0; k < 8; ++k) offsets.push_back({0.0f, -8.0f * k / 32.0f});
    instances = Buffer::fromVector(offsets);
    // Triangles in reverse order, so firstIndex and vertexOffset matter.
    std::vector<std::uint32_t> idx;
    for (int t = 7; t >= 0; --t)
      for (int k = 0; k < 3; ++k) idx.push_back(static_cast<std::uint32_t>(3 * t + k));
    indices = Buffer::fromVector(idx);
  }
};

template <class T> Buffer recordsAt(std::size_t offset, std::uint32_t stride, const std::vector<T>& records,
                                    std::size_t extra = 0) {
  Buffer b(offset + (records.empty() ? 0 : (records.size() - 1) * stride + sizeof(T)) + extra);
  for (std::size_t i = 0; i < records.size(); ++i)
    b.write(offset + i * stride, std::as_bytes(std::span(&records[i], 1)));
  return b;
}

Frame render(const std::function<void(CommandBuffer&)>& draws) {
  static const Scene scene;
  const auto pipeline = sharedDevice().createPipeline<Shader>(layoutState());
  return runPass(sharedDevice(), TargetSpec::sized(kW, kH), [&](CommandBuffer& cb) {
    cb.bindPipeline(pipeline);
    cb.bindVertexBuffer(0, scene.vertices);
    cb.bindVertexBuffer(1, scene.instances);
    cb.bindIndexBuffer(scene.indices, IndexType::U32);
    draws(cb);
  });
}

void expectSame(const Frame& got, const Frame& want) {
  EXPECT_EQ(got.color, want.color);
  const PipelineStatistics a = got.total(), b = want.total();
  EXPECT_EQ(a.verticesIn, b.verticesIn);
  EXPECT_EQ(a.primitivesIn, b.primitivesIn);
  EXPECT_EQ(a.vertexShaderInvocations, b.vertexShaderInvocations);
  EXPECT_EQ(a.fragmentsShaded, b.fragmentsShaded);
}

TEST(PipelineIndirect, DrawIndirectEqualsTheDirectDraws) {
  const std::vector<DrawIndirectCommand> records{{6, 2, 3, 1}, {3, 1, 15, 4}, {9, 3, 12, 0}};
  for (std::uint32_t stride : {16u, 28u}) {
    const Buffer params = recordsAt(8, stride, records);
    const Frame got = render([&](CommandBuffer& cb) { cb.drawIndirect(params, 8, 3, stride); });
    const Frame want = render([&](CommandBuffer& cb) {
      for (const DrawIndirectCommand& r : records) cb.draw(r.vertexCount, r.instanceCount, r.firstVertex, r.firstInstance);
    });
    expectSame(got, want);
    EXPECT_GT(got.countNot(vec4{0, 0, 0, 0}), 100);
    EXPECT_EQ(got.drawStats.size(), 1u) << "one indirect command is one draw";
  }
}

TEST(PipelineIndirect, DrawIndexedIndirectEqualsTheDirectDraws) {
  const std::vector<DrawIndexedIndirectCommand> records{{6, 2, 0, 0, 1}, {3, 1, 9, -3, 5}, {6, 3, 15, 6, 2}};
  const Buffer params = recordsAt(4, 24, records);
  const Frame got = render([&](CommandBuffer& cb) { cb.drawIndexedIndirect(params, 4, 3, 24); });
  const Frame want = render([&](CommandBuffer& cb) {
    for (const auto& r : records) cb.drawIndexed(r.indexCount, r.instanceCount, r.firstIndex, r.vertexOffset, r.firstInstance);
  });
  expectSame(got, want);
  EXPECT_GT(got.countNot(vec4{0, 0, 0, 0}), 100);
}

TEST(PipelineIndirect, RecordsAreReadAtSubmit) {
  Buffer params = recordsAt(0, 16, std::vector<DrawIndirectCommand>{{3, 1, 0, 0}});
  const auto pipeline = sharedDevice().createPipeline<Shader>(layoutState());
  static const Scene scene;
  Image color(Format::R32_FLOAT, kW, kH);  // the instance + 1
  CommandBuffer cb;
  ClearValues clear;
  clear.color[0] = vec4{0, 0, 0, 0};
  cb.beginRendering(RenderTarget::of(&color), clear);
  cb.bindPipeline(pipeline);
  cb.bindVertexBuffer(0, scene.vertices);
  cb.bindVertexBuffer(1, scene.instances);
  cb.drawIndirect(params, 0);
  cb.endRendering();
  const DrawIndirectCommand later{3, 1, 21, 0};  // the eighth triangle instead of the first
  params.write(0, std::as_bytes(std::span(&later, 1)));
  const Fence fence = sharedDevice().queue().submit(cb);
  fence.wait();
  const std::vector<float> pixels = color.readFloats();
  const auto at = [&](int x, int y) { return pixels[std::size_t(y) * kW + x]; };
  EXPECT_EQ(at(2, 2), 0.0f);
  EXPECT_EQ(at(58, 2), 1.0f);
}

TEST(PipelineIndirect, ZeroDrawCountDrawsNothing) {
  const Buffer params(16);
  const Frame f = render([&](CommandBuffer& cb) {
    cb.drawIndirect(params, 0, 0);
    cb.drawIndexedIndirect(params, 16, 0);  // no record is read, so the offset may be the end
  });
  EXPECT_EQ(f.countNot(vec4{0, 0, 0, 0}), 0);
  EXPECT_EQ(f.total().verticesIn, 0u);
}

template <class Fn> void expectApiError(Fn&& f, const std::string& part) {
  try {
    f();
    ADD_FAILURE() << "no ApiError mentioning \"" << part << "\"";
  } catch (const ApiError& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

TEST(PipelineIndirect, BadRangesAreApiErrors) {
  const auto pipeline = sharedDevice().createPipeline<Shader>(layoutState());
  Image color(Format::RGBA32_FLOAT, 8, 8);
  const Buffer params(64);
  CommandBuffer cb;
  cb.beginRendering(RenderTarget::of(&color));
  cb.bindPipeline(pipeline);
  expectApiError([&] { cb.drawIndirect(params, 52); }, "past the buffer");      // 52 + 16 > 64
  expectApiError([&] { cb.drawIndirect(params, 0, 4, 20); }, "past the buffer");  // 3 * 20 + 16 > 64
  expectApiError([&] { cb.drawIndirect(params, 2); }, "multiple of 4");
  expectApiError([&] { cb.drawIndirect(params, 0, 2, 12); }, "stride 12");
  expectApiError([&] { cb.drawIndexedIndirect(params, 0); }, "no index buffer");
  cb.bindIndexBuffer(params, IndexType::U32);
  expectApiError([&] { cb.drawIndexedIndirect(params, 48); }, "drawIndexedIndirect");  // 48 + 20 > 64
  EXPECT_NO_THROW(cb.drawIndirect(params, 48));
  EXPECT_NO_THROW(cb.drawIndexedIndirect(params, 0, 3, 20));
  expectApiError([&] { CommandBuffer().drawIndirect(params, 0); }, "outside beginRendering");
}

TEST(PipelineIndirect, ABufferShrunkAfterRecordingIsAnApiErrorAtSubmit) {
  const auto pipeline = sharedDevice().createPipeline<Shader>(layoutState());
  Image color(Format::RGBA32_FLOAT, 8, 8);
  Buffer params = recordsAt(0, 16, std::vector<DrawIndirectCommand>{{3, 1, 0, 0}, {3, 1, 3, 0}});
  CommandBuffer cb;
  cb.beginRendering(RenderTarget::of(&color));
  cb.bindPipeline(pipeline);
  cb.drawIndirect(params, 0, 2);
  cb.endRendering();
  params = Buffer(16);
  expectApiError([&] { sharedDevice().queue().submit(cb); }, "past the buffer's 16 bytes");
  // The device stays usable.
  const Frame f = render([&](CommandBuffer& c) { c.draw(3); });
  EXPECT_GT(f.countNot(vec4{0, 0, 0, 0}), 0);
}

}  // namespace
}  // namespace softgpu::ptest

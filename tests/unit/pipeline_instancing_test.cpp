// Instanced draws, through the public API: instanceCount and firstInstance, per-instance
// attributes (InputRate::Instance) fetched by the instance index (which includes
// firstInstance, as Vulkan's InstanceIndex does) offsetting each instance, instanceIndex
// and vertexIndex in VertexInput, primitiveId restarting in every instance, indexed
// instanced draws, and the statistics (everything per instance times the instance count).
#include <gtest/gtest.h>

#include "support/pipeline_test_util.hpp"

namespace softgpu::ptest {
namespace {

constexpr int kW = 64, kH = 64;

/// Location 0: the triangle's clip position (per vertex, binding 0); location 2: an NDC
/// offset (per instance, binding 1, optional). color = (instanceIndex + 1, primitiveId + 1,
/// vertexIndex of the provoking vertex, 1), the indices passed as flat varyings.
struct InstanceShader {
  template <class F> struct Varyings {
    F instance, vertex;
  };
  static constexpr std::array<Interpolation, 2> interpolation{Interpolation::Flat, Interpolation::Flat};
  /// When set, instances are offset by instanceIndex * step (in NDC x) instead of location 2.
  bool offsetByIndex = false;
  float step = 0.0f;

  Varyings<float> vertex(const VertexInput& in, vec4& clip) const {
    clip = in.attribute(0);
    const vec2 offset = offsetByIndex ? vec2{step * float(in.instanceIndex), 0.0f} : in.attribute2(2);
    clip.x += offset.x * clip.w;
    clip.y += offset.y * clip.w;
    return {float(in.instanceIndex), float(in.vertexIndex)};
  }
  template <class F> void fragment(const FragmentInput<F, Varyings<F>>& in, FragmentOutput<F>& out) const {
    out.color[0] = {in.varyings.instance + F(1.0f), F(float(in.primitiveId + 1)), in.varyings.vertex, F(1.0f)};
  }
};

PipelineState instancedState(bool withInstanceBinding) {
  PipelineState s;
  s.vertexLayout.bindings.push_back({0, sizeof(vec4), InputRate::Vertex});
  s.vertexLayout.attributes.push_back({0, 0, VertexFormat::Float4, 0});
  if (withInstanceBinding) {
    // Per-instance records of 16 bytes: 8 bytes of padding, then the Float2 offset.
    s.vertexLayout.bindings.push_back({1, 16, InputRate::Instance});
    s.vertexLayout.attributes.push_back({2, 1, VertexFormat::Float2, 8});
  }
  return s;
}

/// A small triangle in the top-left 12 x 12 px (NDC x in [-1, -0.625]).
std::vector<vec4> smallTriangle() {
  return {windowToClip(1, 1, kW, kH), windowToClip(11, 1, kW, kH), windowToClip(1, 11, kW, kH)};
}

struct InstanceRecord {
  float pad[2];
  vec2 offset;
};

/// Instance k moves right by 7 k px and down by 5 k px (NDC: x + 7k/32, y - 5k/32); the
/// copies do not overlap.
std::vector<InstanceRecord> instanceRecords(int n) {
  std::vector<InstanceRecord> r;
  for (int k = 0; k < n; ++k) r.push_back({{-7.0f, -7.0f}, {7.0f * k / 32.0f, -5.0f * k / 32.0f}});
  return r;
}

Frame drawInstanced(const InstanceShader& shader, bool instanceBinding, std::uint32_t instances, std::uint32_t first,
                    const std::vector<vec4>& triangle = smallTriangle()) {
  const Pipeline<InstanceShader> p = sharedDevice().createPipeline<InstanceShader>(instancedState(instanceBinding), shader);
  const Buffer vb = Buffer::fromVector(triangle);
  const Buffer ib = Buffer::fromVector(instanceRecords(8));
  return runPass(sharedDevice(), TargetSpec::sized(kW, kH), [&](CommandBuffer& cb) {
    cb.bindPipeline(p);
    cb.bindVertexBuffer(0, vb);
    if (instanceBinding) cb.bindVertexBuffer(1, ib);
    cb.draw(static_cast<std::uint32_t>(triangle.size()), instances, 0, first);
  });
}

/// The pixel inside instance k's copy of smallTriangle (its (3, 3) moved by the offset).
vec4 insideInstance(const Frame& f, int k) { return f.at(3 + 7 * k, 3 + 5 * k); }

TEST(PipelineInstancing, PerInstanceAttributesOffsetEachInstance) {
  const Frame f = drawInstanced(InstanceShader{}, true, 4, 0);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(insideInstance(f, k).x, float(k + 1)) << "instance " << k;
  EXPECT_EQ(insideInstance(f, 4).x, 0.0f) << "no fifth instance";
  // Every instance covers the same number of pixels (offsets are whole pixels).
  const int single = drawInstanced(InstanceShader{}, true, 1, 0).countNot(vec4{0, 0, 0, 0});
  EXPECT_EQ(f.countNot(vec4{0, 0, 0, 0}), 4 * single);
  const PipelineStatistics s = f.total();
  EXPECT_EQ(s.verticesIn, 12u);
  EXPECT_EQ(s.vertexShaderInvocations, 12u);
  EXPECT_EQ(s.primitivesIn, 4u);
  EXPECT_EQ(s.primitivesRasterized, 4u);
  EXPECT_EQ(s.fragmentsShaded, std::uint64_t(4 * single));
}

TEST(PipelineInstancing, FirstInstanceShiftsBothTheIndexAndTheAttributes) {
  // Instances 2, 3, 4: at offsets 2, 3, 4 and with instanceIndex 2, 3, 4.
  const Frame f = drawInstanced(InstanceShader{}, true, 3, 2);
  for (int k = 0; k < 2; ++k) EXPECT_EQ(insideInstance(f, k).x, 0.0f) << "instance " << k << " must not be drawn";
  for (int k = 2; k < 5; ++k) EXPECT_EQ(insideInstance(f, k).x, float(k + 1)) << "instance " << k;
  EXPECT_EQ(insideInstance(f, 5).x, 0.0f);
  EXPECT_EQ(f.total().primitivesIn, 3u);
  EXPECT_EQ(f.total().vertexShaderInvocations, 9u);
}

TEST(PipelineInstancing, InstanceIndexInVertexInput) {
  // No per-instance data: the shader offsets by instanceIndex itself.
  InstanceShader shader;
  shader.offsetByIndex = true;
  shader.step = 7.0f / 32.0f;
  const Frame f = drawInstanced(shader, false, 3, 1);
  for (int k = 1; k <= 3; ++k) EXPECT_EQ(f.at(3 + 7 * k, 2).x, float(k + 1)) << "instance " << k;
  EXPECT_EQ(f.at(3, 2).x, 0.0f);
  EXPECT_EQ(f.at(3 + 7 * 4, 2).x, 0.0f);
}

TEST(PipelineInstancing, PrimitiveIdRestartsInEveryInstance) {
  // Two triangles per instance: ids 1 and 2 in every copy.
  std::vector<vec4> two = smallTriangle();
  for (const vec4& v : smallTriangle()) two.push_back({v.x, v.y - 12.0f / 32.0f, v.z, v.w});  // 12 px lower
  const Frame f = drawInstanced(InstanceShader{}, true, 3, 0, two);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(f.at(3 + 7 * k, 3 + 5 * k).y, 1.0f) << "instance " << k;
    EXPECT_EQ(f.at(3 + 7 * k, 15 + 5 * k).y, 2.0f) << "instance " << k;
    EXPECT_EQ(f.at(3 + 7 * k, 15 + 5 * k).x, float(k + 1)) << "instance " << k;
  }
}

TEST(PipelineInstancing, VertexIndexCountsFromFirstVertexAndIncludesVertexOffset) {
  // Non-indexed: vertexIndex = firstVertex + i; the flat value is the provoking vertex's.
  std::vector<vec4> verts(5, vec4{0, 0, 0, 1});
  const auto tri = smallTriangle();
  verts.insert(verts.end(), tri.begin(), tri.end());  // vertices 5, 6, 7
  const Pipeline<InstanceShader> p =
      sharedDevice().createPipeline<InstanceShader>(instancedState(true), InstanceShader{});
  const Buffer vb = Buffer::fromVector(verts);
  const Buffer inst = Buffer::fromVector(instanceRecords(8));
  const Frame f = runPass(sharedDevice(), TargetSpec::sized(kW, kH), [&](CommandBuffer& cb) {
    cb.bindPipeline(p);
    cb.bindVertexBuffer(0, vb);
    cb.bindVertexBuffer(1, inst);
    cb.draw(3, 2, 5, 0);
  });
  EXPECT_EQ(f.at(3, 3).z, 5.0f);
  EXPECT_EQ(insideInstance(f, 1).z, 5.0f);
  EXPECT_EQ(insideInstance(f, 1).x, 2.0f);
  // Indexed and instanced: vertexIndex = index + vertexOffset; each instance shades the
  // distinct vertices once.
  const Buffer indices = Buffer::fromVector(std::vector<std::uint32_t>{3, 4, 5, 5, 4, 3});
  const Frame g = runPass(sharedDevice(), TargetSpec::sized(kW, kH), [&](CommandBuffer& cb) {
    cb.bindPipeline(p);
    cb.bindVertexBuffer(0, vb);
    cb.bindVertexBuffer(1, inst);
    cb.bindIndexBuffer(indices, IndexType::U32);
    cb.drawIndexed(6, 4, 0, 2, 3);  // indices + 2 = 5, 6, 7 and 7, 6, 5; instances 3..6
  });
  const PipelineStatistics s = g.total();
  EXPECT_EQ(s.verticesIn, 24u);
  EXPECT_EQ(s.vertexShaderInvocations, 12u);  // 3 distinct vertices x 4 instances
  EXPECT_EQ(s.primitivesIn, 8u);
  for (int k = 3; k < 7; ++k) {
    const vec4 c = insideInstance(g, k);
    EXPECT_EQ(c.x, float(k + 1)) << "instance " << k;
    EXPECT_EQ(c.y, 2.0f) << "the second triangle is drawn last";
    EXPECT_EQ(c.z, 7.0f) << "its provoking vertex is index 5 + 2";
  }
  EXPECT_EQ(g.at(3, 3).x, 0.0f);
}

TEST(PipelineInstancing, FirstIndexAndANegativeVertexOffset) {
  // Vertices 5, 6, 7 hold the triangle; the indices 9, 8, 7 | 7, 8, 9 start at firstIndex 3,
  // and vertexOffset -2 maps 7, 8, 9 to 5, 6, 7 (Vulkan: vertexIndex = index + vertexOffset).
  std::vector<vec4> verts(5, vec4{0, 0, 0, 1});
  const auto tri = smallTriangle();
  verts.insert(verts.end(), tri.begin(), tri.end());
  const Pipeline<InstanceShader> p =
      sharedDevice().createPipeline<InstanceShader>(instancedState(true), InstanceShader{});
  const Buffer vb = Buffer::fromVector(verts);
  const Buffer inst = Buffer::fromVector(instanceRecords(8));
  const Buffer indices = Buffer::fromVector(std::vector<std::uint32_t>{9, 8, 7, 7, 8, 9});
  const Frame f = runPass(sharedDevice(), TargetSpec::sized(kW, kH), [&](CommandBuffer& cb) {
    cb.bindPipeline(p);
    cb.bindVertexBuffer(0, vb);
    cb.bindVertexBuffer(1, inst);
    cb.bindIndexBuffer(indices, IndexType::U32);
    cb.drawIndexed(3, 2, 3, -2, 4);  // instances 4 and 5
  });
  for (int k = 4; k < 6; ++k) {
    EXPECT_EQ(insideInstance(f, k).x, float(k + 1)) << "instance " << k;
    EXPECT_EQ(insideInstance(f, k).z, 5.0f) << "the provoking vertex is index 7 - 2";
  }
  EXPECT_EQ(insideInstance(f, 3).x, 0.0f);
  EXPECT_EQ(insideInstance(f, 6).x, 0.0f);
  EXPECT_EQ(f.total().vertexShaderInvocations, 6u);
}

TEST(PipelineInstancing, InstanceAttributesPastTheBufferReadZero) {
  // 8 instance records; instances 6..9: the last two read past the end, so their offset is
  // 0 and they land on top of instance 0's place.
  const Frame f = drawInstanced(InstanceShader{}, true, 4, 6);
  EXPECT_EQ(insideInstance(f, 6).x, 7.0f);
  EXPECT_EQ(insideInstance(f, 7).x, 8.0f);
  EXPECT_EQ(insideInstance(f, 0).x, 10.0f) << "instances 8 and 9 at offset 0; 9 drawn last";
}

TEST(PipelineInstancing, ZeroInstancesDrawNothing) {
  const Frame f = drawInstanced(InstanceShader{}, true, 0, 0);
  EXPECT_EQ(f.countNot(vec4{0, 0, 0, 0}), 0);
  EXPECT_EQ(f.total().verticesIn, 0u);
  EXPECT_EQ(f.total().vertexShaderInvocations, 0u);
  EXPECT_EQ(f.total().primitivesIn, 0u);
}

}  // namespace
}  // namespace softgpu::ptest

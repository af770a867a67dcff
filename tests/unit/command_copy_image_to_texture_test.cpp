// CommandBuffer::copyImageToTexture: a rendered depth image becomes a texture level and layer
// in command order (draws after the copy see it), and mismatched copies throw ApiError.
#include <gtest/gtest.h>

#include <vector>

#include "softgpu/softgpu.hpp"

namespace softgpu {
namespace {

/// Clip positions straight from the vertex buffer, no color.
struct DepthOnly {
  template <class F> struct Varyings {};
  Varyings<float> vertex(const VertexInput& in, vec4& clip) const {
    clip = in.attribute(0);
    return {};
  }
  template <class F> void fragment(const FragmentInput<F, Varyings<F>>&, FragmentOutput<F>&) const {}
};

TEST(CopyImageToTexture, RenderedDepthLandsInTheChosenLayerInCommandOrder) {
  Device device({.threads = 2});
  PipelineState state;
  state.vertexLayout.bindings = {{0, sizeof(vec4), InputRate::Vertex}};
  state.vertexLayout.attributes = {{0, 0, VertexFormat::Float4, 0}};
  state.depth = {true, true, CompareOp::Less};
  const Pipeline<DepthOnly> pipeline = device.createPipeline<DepthOnly>(state);
  // Two triangles over the left half at depth 0.25 (x < 0 in NDC).
  const vec4 a{-1.0f, -1.0f, 0.25f, 1.0f}, b{0.0f, -1.0f, 0.25f, 1.0f}, c{0.0f, 1.0f, 0.25f, 1.0f},
      d{-1.0f, 1.0f, 0.25f, 1.0f};
  const std::vector<vec4> triangle = {a, b, c, a, c, d};
  const Buffer vertices = Buffer::fromVector(triangle);
  Image depth(Format::D32_FLOAT, 8, 8);
  Texture cube({.type = TextureType::Cube, .format = Format::D32_FLOAT, .width = 8, .height = 8, .layers = 6});
  CommandBuffer cmd;
  ClearValues clear;
  clear.depth = 1.0f;
  cmd.beginRendering(RenderTarget::of(nullptr, &depth), clear);
  cmd.bindPipeline(pipeline);
  cmd.bindVertexBuffer(0, vertices);
  cmd.draw(6);
  cmd.endRendering();
  cmd.copyImageToTexture(depth, cube, 0, 3);
  // The image changes after the copy: the texture keeps what was copied.
  clear.depth = 0.5f;
  cmd.beginRendering(RenderTarget::of(nullptr, &depth), clear);
  cmd.endRendering();
  cmd.copyImageToTexture(depth, cube, 0, 5);
  device.queue().submit(cmd).wait();
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) {
      EXPECT_EQ(cube.readTexel(0, 3, x, y).x, x < 4 ? 0.25f : 1.0f) << x << " " << y;
      EXPECT_EQ(cube.readTexel(0, 5, x, y).x, 0.5f);
      EXPECT_EQ(cube.readTexel(0, 0, x, y).x, 0.0f);  // untouched layers stay zero
    }
}

TEST(CopyImageToTexture, MismatchesThrowApiError) {
  Image depth(Format::D32_FLOAT, 8, 8);
  Image multisampled(Format::D32_FLOAT, 8, 8, 4);
  Image color(Format::RGBA8_UNORM, 8, 8);
  Texture tex({.format = Format::D32_FLOAT, .width = 8, .height = 8, .levels = 2});
  Texture volume({.type = TextureType::Tex3D, .format = Format::R32_FLOAT, .width = 8, .height = 8, .depth = 2});
  Image r32(Format::R32_FLOAT, 8, 8);
  CommandBuffer cmd;
  EXPECT_THROW(cmd.copyImageToTexture(color, tex), ApiError);           // format
  EXPECT_THROW(cmd.copyImageToTexture(multisampled, tex), ApiError);    // samples
  EXPECT_THROW(cmd.copyImageToTexture(depth, tex, 1), ApiError);        // level 1 is 4x4
  EXPECT_THROW(cmd.copyImageToTexture(depth, tex, 2), ApiError);        // no level 2
  EXPECT_THROW(cmd.copyImageToTexture(depth, tex, 0, 1), ApiError);     // no layer 1
  EXPECT_THROW(cmd.copyImageToTexture(depth, tex, -1), ApiError);
  EXPECT_THROW(cmd.copyImageToTexture(r32, volume), ApiError);          // 3D
  cmd.beginRendering(RenderTarget::of(nullptr, &depth));
  EXPECT_THROW(cmd.copyImageToTexture(depth, tex), ApiError);           // inside a render pass
  cmd.endRendering();
  EXPECT_NO_THROW(cmd.copyImageToTexture(depth, tex));
}

}  // namespace
}  // namespace softgpu

// The smallest softgpu program: one triangle with a color per vertex, written as a PPM.
#include <softgpu/softgpu.hpp>

#include <cstdio>
#include <vector>

using namespace softgpu;

// A shader is a type: varyings are a template over the lane type, uniforms are members.
struct VertexColors {
  template <class F> struct Varyings {
    vec3T<F> color;
  };
  Varyings<float> vertex(const VertexInput& in, vec4& clipPosition) const {
    clipPosition = vec4(in.attribute2(0).x, in.attribute2(0).y, 0.5f, 1.0f);
    return {in.attribute3(1)};
  }
  template <class F> void fragment(const FragmentInput<F, Varyings<F>>& in, FragmentOutput<F>& out) const {
    out.color[0] = {in.varyings.color.x, in.varyings.color.y, in.varyings.color.z, F(1.0f)};
  }
};

int main(int argc, char** argv) {
  const char* path = argc > 1 ? argv[1] : "triangle.ppm";
  struct Vertex {
    float x, y, r, g, b;
  };
  const std::vector<Vertex> vertices = {{-0.8f, -0.8f, 1, 0, 0}, {0.8f, -0.8f, 0, 1, 0}, {0.0f, 0.8f, 0, 0, 1}};

  Device device;
  PipelineState state;
  state.vertexLayout.bindings = {{0, sizeof(Vertex), InputRate::Vertex}};
  state.vertexLayout.attributes = {{0, 0, VertexFormat::Float2, 0}, {1, 0, VertexFormat::Float3, 8}};
  const Pipeline<VertexColors> pipeline = device.createPipeline<VertexColors>(state);
  const Buffer vertexBuffer = Buffer::fromVector(vertices);

  Image color(Format::RGBA8_UNORM, 256, 256);
  CommandBuffer commands;
  ClearValues clear;
  clear.color[0] = vec4{0.1f, 0.1f, 0.1f, 1.0f};
  commands.beginRendering(RenderTarget::of(&color), clear);
  commands.bindPipeline(pipeline);
  commands.bindVertexBuffer(0, vertexBuffer);
  commands.draw(3);
  commands.endRendering();
  device.queue().submit(commands).wait();

  const std::vector<std::uint8_t> rgba = color.readRGBA8();
  std::FILE* f = std::fopen(path, "wb");
  if (!f) {
    std::perror(path);
    return 1;
  }
  std::fprintf(f, "P6\n%d %d\n255\n", color.width(), color.height());
  for (std::size_t i = 0; i < rgba.size(); i += 4) std::fwrite(&rgba[i], 1, 3, f);
  std::fclose(f);
  std::printf("wrote %s\n", path);
  return 0;
}

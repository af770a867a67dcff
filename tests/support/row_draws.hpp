// Test helper for the output stage (blending, logic ops, formats): a target whose texels the
// test sets one by one, then draws that each cover whole rows of it with a uniform color,
// in order, through the public API. A pixel's result is then a closed-form function of
// the value the test stored there and the colors of the draws covering its row.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "support/pipeline_test_util.hpp"

namespace softgpu::ptest {

/// Writes uniform colors: `color` to every attachment (or colors[k] to attachment k with
/// Outputs > 1) and `color1` as the second source of attachment 0.
template <int Outputs = 1> struct UniformColorShaderT {
  template <class F> struct Varyings {};
  static constexpr bool dualSourceBlend = Outputs == 1;
  static constexpr int colorOutputs = Outputs;
  std::array<vec4, Outputs> colors{};
  vec4 color1{};

  Varyings<float> vertex(const VertexInput& in, vec4& clip) const {
    clip = in.attribute(0);
    return {};
  }
  template <class F> void fragment(const FragmentInput<F, Varyings<F>>&, FragmentOutput<F, Outputs>& out) const {
    for (int k = 0; k < Outputs; ++k) out.color[k] = {F(colors[k].x), F(colors[k].y), F(colors[k].z), F(colors[k].w)};
    out.color1 = {F(color1.x), F(color1.y), F(color1.z), F(color1.w)};
  }
};
using UniformColorShader = UniformColorShaderT<1>;

/// The same shader without a second source (for the dual-source validation).
struct SingleSourceShader {
  template <class F> struct Varyings {};
  Varyings<float> vertex(const VertexInput& in, vec4& clip) const {
    clip = in.attribute(0);
    return {};
  }
  template <class F> void fragment(const FragmentInput<F, Varyings<F>>&, FragmentOutput<F>& out) const {
    out.color[0] = {F(1.0f), F(1.0f), F(1.0f), F(1.0f)};
  }
};

/// Like UniformColorShader with a color per row of its draw: the draw's k-th row (its
/// triangles 2k and 2k + 1, see drawRows) gets sources[k] and second source sources1[k].
struct RowColorShader {
  static constexpr int kMaxRows = 8;
  template <class F> struct Varyings {};
  static constexpr bool dualSourceBlend = true;
  std::array<vec4, kMaxRows> sources{}, sources1{};

  Varyings<float> vertex(const VertexInput& in, vec4& clip) const {
    clip = in.attribute(0);
    return {};
  }
  template <class F> void fragment(const FragmentInput<F, Varyings<F>>& in, FragmentOutput<F>& out) const {
    // Every lane of a batch belongs to one primitive, so the row is the same for all.
    const vec4& s = sources[(in.primitiveId / 2) % kMaxRows];
    const vec4& s1 = sources1[(in.primitiveId / 2) % kMaxRows];
    out.color[0] = {F(s.x), F(s.y), F(s.z), F(s.w)};
    out.color1 = {F(s1.x), F(s1.y), F(s1.z), F(s1.w)};
  }
};

/// One draw: rows [row, row + rowCount) of the target through `pipeline` with `shader`, one
/// rectangle (two triangles) per row, in row order.
template <class S> struct RowDraw {
  const Pipeline<S>* pipeline = nullptr;
  S shader{};
  int row = 0;
  int rowCount = 1;
};

/// Two triangles covering rows [y0, y1) over the whole width.
inline std::vector<Vertex> rowRectangle(int y0, int y1, int width, int height) {
  const vec4 a = windowToClip(0, y0, width, height), b = windowToClip(width, y0, width, height),
             c = windowToClip(width, y1, width, height), d = windowToClip(0, y1, width, height);
  return {{a, {}}, {b, {}}, {c, {}}, {a, {}}, {c, {}}, {d, {}}};
}

/// Runs the draws in order in one pass over `target` (loaded, not cleared) on `device`.
template <class S> void drawRows(Device& device, const RenderTarget& target, std::span<const RowDraw<S>> draws) {
  const int width = target.color[0]->width(), height = target.color[0]->height();
  std::vector<Vertex> vertices;
  std::vector<std::uint32_t> firstVertex;
  for (const RowDraw<S>& d : draws) {
    firstVertex.push_back(static_cast<std::uint32_t>(vertices.size()));
    for (int row = d.row; row < d.row + d.rowCount; ++row) {
      const std::vector<Vertex> rect = rowRectangle(row, row + 1, width, height);
      vertices.insert(vertices.end(), rect.begin(), rect.end());
    }
  }
  const Buffer buffer = Buffer::fromVector(vertices);
  CommandBuffer cb;
  cb.beginRendering(target, ClearValues{});
  cb.bindVertexBuffer(0, buffer);
  const Pipeline<S>* bound = nullptr;
  for (std::size_t i = 0; i < draws.size(); ++i) {
    if (draws[i].pipeline != bound) {
      cb.bindPipeline(*draws[i].pipeline);
      bound = draws[i].pipeline;
    }
    cb.setUniforms(draws[i].shader);
    cb.draw(static_cast<std::uint32_t>(6 * draws[i].rowCount), 1, firstVertex[i]);
  }
  cb.endRendering();
  device.queue().submit(cb).wait();
}

template <class S> void drawRows(Device& device, Image& target, std::span<const RowDraw<S>> draws) {
  drawRows(device, RenderTarget::of(&target), draws);
}

/// A pipeline state with the standard layout, blending `blend` on attachment 0.
inline PipelineState blendState(const ColorBlendAttachment& blend, const vec4& constants = vec4{0.0f}) {
  PipelineState s = standardState();
  s.colorBlend.attachments[0] = blend;
  s.colorBlend.blendConstants = constants;
  return s;
}

}  // namespace softgpu::ptest

// Vertex fetch: decodes each attribute of a vertex from its bound buffer and format into
// a vec4 (Vulkan 22.3 "Vertex Attribute Divisor"-free rules: per-vertex streams are indexed
// by the vertex index, per-instance streams by the instance index).
#include <algorithm>
#include <cstring>

#include "softgpu/detail/draw_context.hpp"

namespace softgpu::detail {

namespace {

float snorm16(std::int16_t v) { return std::max(-1.0f, v / 32767.0f); }

vec4 decodeAttribute(VertexFormat format, const std::byte* p) {
  vec4 v{0.0f, 0.0f, 0.0f, 1.0f};
  switch (format) {
    case VertexFormat::Float1: std::memcpy(&v.x, p, 4); break;
    case VertexFormat::Float2: std::memcpy(&v.x, p, 8); break;
    case VertexFormat::Float3: std::memcpy(&v.x, p, 12); break;
    case VertexFormat::Float4: std::memcpy(&v.x, p, 16); break;
    case VertexFormat::U8x4_Norm: {
      std::uint8_t b[4];
      std::memcpy(b, p, 4);
      v = {b[0] / 255.0f, b[1] / 255.0f, b[2] / 255.0f, b[3] / 255.0f};
      break;
    }
    case VertexFormat::I16x2_Norm:
    case VertexFormat::I16x3_Norm:
    case VertexFormat::I16x4_Norm: {
      const int n = format == VertexFormat::I16x2_Norm ? 2 : format == VertexFormat::I16x3_Norm ? 3 : 4;
      std::int16_t s[4];
      std::memcpy(s, p, n * 2);
      for (int i = 0; i < n; ++i) v[i] = snorm16(s[i]);
      break;
    }
    case VertexFormat::U32: std::memcpy(&v.x, p, 4); break;
  }
  return v;
}

}  // namespace

VertexFetch makeVertexFetch(const VertexLayout& layout, const std::array<VertexStream, kMaxVertexBindings>& streams) {
  VertexFetch fetch;
  for (const VertexAttribute& a : layout.attributes) {
    if (fetch.attributeCount == kMaxVertexAttributes) break;  // validation allows no more
    AttributeFetch& f = fetch.attributes[fetch.attributeCount++];
    f.location = a.location;
    f.format = a.format;
    const VertexBinding* binding = nullptr;
    for (const VertexBinding& b : layout.bindings)
      if (b.binding == a.binding) binding = &b;
    // createPipeline requires a declared binding below kMaxVertexBindings for every attribute.
    if (binding == nullptr || a.binding >= streams.size()) continue;  // reads as zero
    f.perInstance = binding->rate == InputRate::Instance;
    f.stride = binding->stride;
    const VertexStream& stream = streams[a.binding];
    const std::uint64_t reach = std::uint64_t{a.offset} + vertexFormatSize(a.format);
    if (stream.data == nullptr || reach > stream.size) continue;  // no element lies inside
    f.data = stream.data + a.offset;
    // Element e lies inside when e * stride + reach <= size.
    f.elements = f.stride == 0 ? UINT64_MAX : (stream.size - reach) / f.stride + 1;
  }
  return fetch;
}

void fetchVertex(const VertexFetch& fetch, std::uint32_t vertexIndex, std::uint32_t instanceIndex, vec4* out) {
  for (int i = 0; i < fetch.attributeCount; ++i) {
    const AttributeFetch& a = fetch.attributes[i];
    const std::uint64_t element = a.perInstance ? instanceIndex : vertexIndex;
    if (element < a.elements) out[a.location] = decodeAttribute(a.format, a.data + element * a.stride);
    else out[a.location] = {0.0f, 0.0f, 0.0f, 0.0f};
  }
}

}  // namespace softgpu::detail

// What a pipeline object carries into a draw: its state, the kernels instantiated for its
// shader type (a "state key selects a pre-built variant", STYLE.md), and the uniforms.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "softgpu/detail/fragment_batch.hpp"
#include "softgpu/detail/raster_primitive.hpp"
#include "softgpu/format.hpp"
#include "softgpu/math/vec.hpp"
#include "softgpu/pipeline_state.hpp"
#include "softgpu/shader.hpp"

namespace softgpu::detail {

/// Varyings may hold at most this many floats.
inline constexpr int kMaxVaryingFloats = 64;

/// One bound vertex buffer range.
struct VertexStream {
  const std::byte* data = nullptr;
  std::size_t size = 0;
};

/// One attribute's fetch, resolved for a draw from the layout and the bound buffers, so that
/// a vertex's fetch neither searches the bindings nor recomputes the buffer's bounds.
struct AttributeFetch {
  const std::byte* data = nullptr;  ///< the attribute of element 0: its stream's data plus its offset
  std::uint64_t stride = 0;
  /// Elements whose attribute lies wholly inside the buffer; the others read as zero (robust
  /// buffer access).
  std::uint64_t elements = 0;
  std::uint32_t location = 0;
  VertexFormat format = VertexFormat::Float3;
  bool perInstance = false;
};

/// Everything vertex fetch needs for one draw: its attributes in the layout's order.
struct VertexFetch {
  std::array<AttributeFetch, kMaxVertexAttributes> attributes{};
  int attributeCount = 0;
};

/// Resolves the layout's attributes against the streams bound at its bindings (streams[b]
/// for binding b). Implemented in src/pipeline/frontend/vertex_fetch.cpp.
VertexFetch makeVertexFetch(const VertexLayout& layout, const std::array<VertexStream, kMaxVertexBindings>& streams);

/// Decodes the attributes of one vertex into out[location] (robust: bytes outside the
/// bound buffer read as zero).
void fetchVertex(const VertexFetch& fetch, std::uint32_t vertexIndex, std::uint32_t instanceIndex, vec4* out);

/// Shades `count` vertices: for each, writes the clip position (4 floats), the varyings and,
/// when the shader writes built-ins, the viewport index (one uint32) to out + i * stride.
using VertexKernel = void (*)(const void* shader, const VertexFetch& fetch, const std::uint32_t* vertexIndices,
                              std::size_t count, std::uint32_t instanceIndex, float* out, std::size_t stride);
/// Interpolates, shades, depth-tests and writes one batch of quads; returns the lanes
/// written (bit i = lane i).
using FragmentKernel = std::uint64_t (*)(const RasterPrimitive& primitive, const QuadBatch& batch,
                                const AttachmentSet& attachments, FragmentCounters& counters);
struct MixedQuadBatch;
/// The same for a batch whose lanes belong to several primitives of one draw (MixedQuadBatch).
using MixedFragmentKernel = std::uint64_t (*)(const MixedQuadBatch& batch, const AttachmentSet& attachments,
                                              FragmentCounters& counters);

struct PipelineKernels {
  VertexKernel vertex = nullptr;
  FragmentKernel fragment = nullptr;
  /// Shades fragments a visibility pass found visible (no depth test); null when the shader
  /// has late fragment tests, so hidden surface removal cannot apply to it.
  FragmentKernel fragmentVisible = nullptr;
  /// Shades batches of several primitives' pixels; null unless the shader declares
  /// independentLanes and the 1-sample kernel applies.
  MixedFragmentKernel fragmentMixed = nullptr;
  /// How many attachments, from attachment 0, each fragment overwrites whole (written by
  /// the shader with a full write mask): hidden surface removal needs all of the target's.
  int overwrittenAttachments = 0;
  int varyingFloats = 0;
  RecordLayout record;  ///< the parts of the draw's setup records (recordLayoutOf)
  bool writesViewportIndex = false;  ///< the shaded records hold a viewport index
  std::array<Interpolation, kMaxVaryingFloats> interpolation{};
};

/// How many attachments, from attachment 0, a fragment of a pipeline overwrites whole: the
/// shader writes them (`colorOutputs`) and the write mask keeps every component, so what the
/// attachment held before does not matter. Implemented in src/pipeline/fragment_overwrite.cpp.
int overwrittenAttachments(const PipelineState& state, int colorOutputs);

/// The window depths a viewport's fragments are clamped to: [min, max] of its minDepth and
/// maxDepth (Vulkan "Depth Test").
struct DepthRange {
  float min = 0.0f, max = 1.0f;
};

struct DrawContext {
  const PipelineState* state = nullptr;
  const PipelineKernels* kernels = nullptr;
  const void* shader = nullptr;
  std::uint32_t drawIndex = 0;
  /// The stencil reference of front [0] and back [1] faces: the pipeline's, or the dynamic
  /// one current at the draw (StencilState::dynamicReference).
  std::uint32_t stencilReference[2] = {0, 0};
  /// The pass's depth attachment format (depth bias needs its resolvable difference).
  bool hasDepthAttachment = false;
  Format depthFormat = Format::D32_FLOAT;
  /// Per viewport (RasterPrimitive::viewport): kept here, not in every setup record.
  std::array<DepthRange, kMaxViewports> depthRanges{};
};

/// The depth range a primitive's fragments are clamped to (Primitive: a RasterPrimitive, or
/// anything with its draw and viewport).
template <class Primitive> const DepthRange& depthRangeOf(const Primitive& p) { return p.draw->depthRanges[p.viewport]; }

/// Fragment depths clamped to the primitive's depth range. Always inlined: as a call it takes
/// and returns its vectors through memory (g++ made it one where no kernel flattens it).
template <class Primitive> [[gnu::always_inline]] inline Lanes clampToDepthRange(const Primitive& p, const Lanes& depth) {
  const DepthRange& range = depthRangeOf(p);
  return clamp(depth, Lanes(range.min), Lanes(range.max));
}

}  // namespace softgpu::detail

// The per-draw frontend (see draw_frontend.hpp).
#include "draw_frontend.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <new>
#include <vector>

#include "clipping.hpp"
#include "primitive_assembly.hpp"
#include "primitive_setup.hpp"

namespace softgpu::detail {

namespace {

/// Guard band beyond each viewport edge, in pixels: with targets up to 16384 pixels it keeps
/// window coordinates below 2^15 pixels, inside the budget of primitive_setup.cpp.
constexpr float kGuardBandPixels = 8192.0f;

std::uint32_t readIndex(const IndexSource& src, std::uint64_t position) {
  const std::size_t size = src.type == IndexType::U16 ? 2 : 4;
  const std::uint64_t offset = position * size;
  if (offset + size > src.size) return 0;  // robust: reads past the buffer give index 0
  if (size == 2) {
    std::uint16_t v;
    std::memcpy(&v, src.data + offset, 2);
    return v;
  }
  std::uint32_t v;
  std::memcpy(&v, src.data + offset, 4);
  return v;
}

bool finite(const vec4& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z) && std::isfinite(p.w);
}

/// The distinct vertices a draw references, and for each position in its vertex sequence
/// the slot of its shaded vertex.
struct VertexSlots {
  std::uint32_t* unique = nullptr;  ///< vertex indices to shade, in first-use order
  std::uint32_t uniqueCount = 0;
  std::uint32_t* slotOf = nullptr;  ///< per sequence position
};

VertexSlots collectVertices(const DrawInput& in, FrameArena& arena) {
  const command::Draw& d = in.params;
  VertexSlots s;
  s.slotOf = arena.allocate<std::uint32_t>(d.count);
  s.unique = arena.allocate<std::uint32_t>(d.count);
  if (!d.indexed) {
    for (std::uint32_t i = 0; i < d.count; ++i) {
      s.unique[i] = d.first + i;
      s.slotOf[i] = i;
    }
    s.uniqueCount = d.count;
    return s;
  }
  std::uint32_t* vertexOf = arena.allocate<std::uint32_t>(d.count);
  std::uint32_t lo = UINT32_MAX, hi = 0;
  for (std::uint32_t i = 0; i < d.count; ++i) {
    vertexOf[i] = static_cast<std::uint32_t>(readIndex(in.indices, std::uint64_t(d.first) + i) + d.vertexOffset);
    lo = std::min(lo, vertexOf[i]);
    hi = std::max(hi, vertexOf[i]);
  }
  const std::uint64_t range = d.count ? std::uint64_t(hi) - lo + 1 : 0;
  if (range <= std::max<std::uint64_t>(4ull * d.count, 1u << 16)) {
    // Dense table over the index range: the post-transform cache of a typical mesh draw.
    std::uint32_t* slotOfVertex = arena.allocate<std::uint32_t>(range);
    std::fill(slotOfVertex, slotOfVertex + range, UINT32_MAX);
    for (std::uint32_t i = 0; i < d.count; ++i) {
      std::uint32_t& slot = slotOfVertex[vertexOf[i] - lo];
      if (slot == UINT32_MAX) {
        slot = s.uniqueCount;
        s.unique[s.uniqueCount++] = vertexOf[i];
      }
      s.slotOf[i] = slot;
    }
    return s;
  }
  // Sparse indices: sort the distinct ones and find each by binary search.
  std::copy(vertexOf, vertexOf + d.count, s.unique);
  std::sort(s.unique, s.unique + d.count);
  s.uniqueCount = static_cast<std::uint32_t>(std::unique(s.unique, s.unique + d.count) - s.unique);
  for (std::uint32_t i = 0; i < d.count; ++i)
    s.slotOf[i] = static_cast<std::uint32_t>(std::lower_bound(s.unique, s.unique + s.uniqueCount, vertexOf[i]) - s.unique);
  return s;
}

/// Shaded vertices per vertex-shading task, and primitives per frontend chunk: large enough
/// to amortize a task, small enough to balance two to dozens of workers.
constexpr std::uint32_t kVerticesPerTask = 2048;
constexpr std::uint32_t kPrimitivesPerChunk = 2048;

/// Clips, sets up and bins primitives into one chunk of the bins, in the chunk's arena.
class PrimitiveProcessor {
 public:
  PrimitiveProcessor(const DrawInput& in, const FrontendTarget& target, int chunk, PipelineStatistics& stats)
      : draw_(*in.draw), state_(*in.draw->state), arena_(target.bins.chunkArena(chunk)), bins_(target.bins),
        chunk_(chunk), stats_(stats),
        floats_(in.draw->kernels->varyingFloats),
        viewport_(makeViewportTransform(state_, target.width, target.height)) {
    const Viewport vp = state_.viewport.value_or(Viewport{0, 0, float(target.width), float(target.height), 0, 1});
    planes_ = makeTriangleClipPlanes(state_.clipDepthRange, vp.width, vp.height, kGuardBandPixels);
    // Depth clamp: no near/far clipping; setup clamps fragment depth to the viewport instead.
    if (state_.depthClampEnable) activePlanes_ &= ~kDepthClipPlanes;
  }

  void triangle(std::uint32_t id, const float* a, const float* b, const float* c) {
    const vec4 p[3] = {position(a), position(b), position(c)};
    if (!finite(p[0]) || !finite(p[1]) || !finite(p[2])) {
      ++stats_.primitivesInvalid;
      return;
    }
    const std::uint32_t codes[3] = {outcode(planes_, p[0]) & activePlanes_, outcode(planes_, p[1]) & activePlanes_,
                                    outcode(planes_, p[2]) & activePlanes_};
    if (codes[0] & codes[1] & codes[2]) {
      ++stats_.primitivesCulled;  // wholly outside one plane of the view volume
      return;
    }
    const std::uint32_t straddled = codes[0] | codes[1] | codes[2];
    if (!straddled) {
      if (!setupAndBinTriangle({{p[0], a + 4}, {p[1], b + 4}, {p[2], c + 4}}, a + 4, id)) ++stats_.primitivesCulled;
      return;
    }
    ++stats_.primitivesClipped;
    const ClipVertex tri[3] = {{p[0], a + 4}, {p[1], b + 4}, {p[2], c + 4}};
    float storage[kMaxNewClipVertices * kMaxVaryingFloats];
    ClippedPolygon poly;
    clipTriangle(tri, floats_, planes_, straddled, storage, poly);
    for (int i = 0; i < poly.count; ++i)
      if (!(poly.position[i].w > 0.0f)) poly.count = 0;  // degenerate: a vertex at w <= 0
    if (poly.count < 3) {
      ++stats_.primitivesCulled;
      return;
    }
    bool anyRasterized = false;
    for (int i = 1; i + 1 < poly.count; ++i)
      anyRasterized |= setupAndBinTriangle({{poly.position[0], poly.varyings[0]},
                                            {poly.position[i], poly.varyings[i]},
                                            {poly.position[i + 1], poly.varyings[i + 1]}},
                                           a + 4, id);
    if (!anyRasterized) ++stats_.primitivesCulled;
  }

  void line(std::uint32_t id, const float* a, const float* b) {
    const vec4 pa = position(a), pb = position(b);
    if (!finite(pa) || !finite(pb)) {
      ++stats_.primitivesInvalid;
      return;
    }
    float t0, t1;
    if (!clipLine(pa, pb, state_.clipDepthRange, t0, t1, !state_.depthClampEnable)) {
      ++stats_.primitivesCulled;
      return;
    }
    float storage[2 * kMaxVaryingFloats];
    SetupVertex v[2] = {{pa, a + 4}, {pb, b + 4}};
    if (t0 > 0.0f || t1 < 1.0f) {
      ++stats_.primitivesClipped;
      for (int k = 0; k < floats_; ++k) {
        storage[k] = a[4 + k] + t0 * (b[4 + k] - a[4 + k]);
        storage[kMaxVaryingFloats + k] = a[4 + k] + t1 * (b[4 + k] - a[4 + k]);
      }
      v[0] = {pa + (pb - pa) * t0, storage};
      v[1] = {pa + (pb - pa) * t1, storage + kMaxVaryingFloats};
    }
    RasterPrimitive* prim = beginPrimitive();
    if (!finishPrimitive(setupLine(v, a + 4, draw_, viewport_, id, attributes_, *prim), prim)) ++stats_.primitivesCulled;
  }

  void point(std::uint32_t id, const float* a) {
    const vec4 p = position(a);
    if (!finite(p)) {
      ++stats_.primitivesInvalid;
      return;
    }
    if (!pointInsideViewVolume(p, state_.clipDepthRange, !state_.depthClampEnable)) {
      ++stats_.primitivesCulled;
      return;
    }
    RasterPrimitive* prim = beginPrimitive();
    if (!finishPrimitive(setupPoint({p, a + 4}, draw_, viewport_, state_.pointSize, id, attributes_, *prim), prim))
      ++stats_.primitivesCulled;
  }

 private:
  static vec4 position(const float* v) { return {v[0], v[1], v[2], v[3]}; }

  RasterPrimitive* beginPrimitive() {
    mark_ = arena_.mark();
    RasterPrimitive* prim = new (arena_.allocate<RasterPrimitive>()) RasterPrimitive;
    attributes_ = arena_.allocate<float>(3 * static_cast<std::size_t>(floats_));
    return prim;
  }

  /// Bins a primitive that setup kept, or frees it; returns whether it was kept.
  bool finishPrimitive(SetupResult result, RasterPrimitive* prim) {
    if (result == SetupResult::Culled) {
      arena_.rollback(mark_);
      return false;
    }
    ++stats_.primitivesRasterized;
    bins_.insert(chunk_, prim);
    return true;
  }

  bool setupAndBinTriangle(const SetupVertex (&v)[3], const float* flatSource, std::uint32_t id) {
    RasterPrimitive* prim = beginPrimitive();
    return finishPrimitive(
        setupTriangle(v, flatSource, draw_, viewport_, state_.cullMode, state_.frontFace, id, attributes_, *prim), prim);
  }

  const DrawContext& draw_;
  const PipelineState& state_;
  FrameArena& arena_;
  TileBins& bins_;
  int chunk_;
  PipelineStatistics& stats_;
  int floats_;
  ViewportTransform viewport_;
  ClipPlanes planes_;
  std::uint32_t activePlanes_ = ~0u;
  FrameArena::Mark mark_{};
  float* attributes_ = nullptr;
};

}  // namespace

void runDrawFrontend(const DrawInput& in, FrontendTarget& target, PipelineStatistics& stats) {
  const command::Draw& d = in.params;
  if (d.count == 0 || d.instanceCount == 0) return;
  const PipelineState& state = *in.draw->state;
  FrameArena& mainArena = target.arena;
  const VertexSlots slots = collectVertices(in, mainArena);
  const std::size_t stride = 4 + static_cast<std::size_t>(in.draw->kernels->varyingFloats);
  const std::uint32_t primitives = primitiveCount(state.topology, d.count);
  stats.verticesIn += std::uint64_t(d.count) * d.instanceCount;
  stats.primitivesIn += std::uint64_t(primitives) * d.instanceCount;
  const int vertexTasks = static_cast<int>((slots.uniqueCount + kVerticesPerTask - 1) / kVerticesPerTask);
  const int chunks = static_cast<int>((primitives + kPrimitivesPerChunk - 1) / kPrimitivesPerChunk);
  PipelineStatistics* chunkStats = mainArena.allocate<PipelineStatistics>(std::max(chunks, 1));

  for (std::uint32_t instance = 0; instance < d.instanceCount; ++instance) {
    float* shaded = mainArena.allocate<float>(stride * slots.uniqueCount);
    target.pool.parallelFor(vertexTasks, [&](int task, int) {
      const std::uint32_t first = task * kVerticesPerTask;
      const std::uint32_t count = std::min(kVerticesPerTask, slots.uniqueCount - first);
      in.draw->kernels->vertex(in.draw->shader, in.fetch, slots.unique + first, count, d.firstInstance + instance,
                               shaded + first * stride, stride);
    });
    stats.vertexShaderInvocations += slots.uniqueCount;

    const int firstChunk = target.bins.addChunks(chunks);
    std::fill(chunkStats, chunkStats + chunks, PipelineStatistics{});
    target.pool.parallelFor(chunks, [&](int chunk, int) {
      PrimitiveProcessor processor(in, target, firstChunk + chunk, chunkStats[chunk]);
      const auto vertex = [&](std::uint32_t position) { return shaded + slots.slotOf[position] * stride; };
      const std::uint32_t end = std::min(primitives, (chunk + 1) * kPrimitivesPerChunk);
      for (std::uint32_t i = chunk * kPrimitivesPerChunk; i < end; ++i) {
        visitPrimitive(state.topology, i, [&](std::uint32_t id, std::uint32_t i0, std::uint32_t i1, std::uint32_t i2) {
          switch (verticesPerPrimitive(state.topology)) {
            case 1: processor.point(id, vertex(i0)); break;
            case 2: processor.line(id, vertex(i0), vertex(i1)); break;
            default: processor.triangle(id, vertex(i0), vertex(i1), vertex(i2)); break;
          }
        });
      }
    });
    for (int c = 0; c < chunks; ++c) stats += chunkStats[c];
  }
}

}  // namespace softgpu::detail

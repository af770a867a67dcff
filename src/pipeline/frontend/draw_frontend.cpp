// The per-draw frontend (see draw_frontend.hpp).
#include "draw_frontend.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <new>
#include <optional>
#include <vector>

#include "clipping.hpp"
#include "primitive_assembly.hpp"
#include "primitive_setup.hpp"
#include "triangle_batch_setup.hpp"
#include "vertex_collection.hpp"
#include "vertex_preparation.hpp"

namespace softgpu::detail {

namespace {

/// Guard band beyond each viewport edge, in pixels: with targets up to 16384 pixels it keeps
/// window coordinates below 2^15 pixels, inside the budget of primitive_setup.cpp.
constexpr float kGuardBandPixels = 8192.0f;

bool finite(const vec4& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z) && std::isfinite(p.w);
}

/// Shaded vertices per vertex-shading task, and primitives per frontend chunk: large enough
/// to amortize a task, small enough to balance two to dozens of workers.
constexpr std::uint32_t kVerticesPerTask = 2048;
constexpr std::uint32_t kMinVerticesPerTask = 512;
constexpr std::uint32_t kMinPrimitivesPerChunk = 2048;
constexpr std::uint32_t kMaxPrimitivesPerChunk = 16384;

/// `items` split into tasks of equal size, about `preferred` (at least `least`) items each,
/// as many tasks as workers or a multiple of them when there are few: 3 tasks on 2 workers
/// take as long as 4, so a small draw (a few thousand triangles) would otherwise leave a
/// worker idle for a third of its frontend.
std::uint32_t itemsPerTask(std::uint32_t items, std::uint32_t preferred, std::uint32_t least, int workers) {
  const std::uint32_t w = static_cast<std::uint32_t>(std::max(workers, 1));
  std::uint32_t tasks = std::max<std::uint32_t>(1, (items + preferred - 1) / preferred);
  if (w > 1 && tasks < 8 * w) tasks = std::min((tasks + w - 1) / w * w, std::max<std::uint32_t>(1, items / least));
  return std::max<std::uint32_t>(1, (items + tasks - 1) / tasks);
}

/// Primitives per group: a draw's primitives are set up and binned a group at a time, and
/// the bins may be flushed between groups (BinFlusher). Groups do not depend on the thread
/// count, so neither do the flushes nor the statistics they affect.
constexpr std::uint32_t kPrimitivesPerGroup = 1u << 17;

/// Primitives per chunk of a group: every chunk has a bin per tile that the backend walks,
/// so groups of many primitives take bigger chunks (at least 8 per worker still balance the
/// load). The chunking never changes the order in which a tile sees its primitives.
std::uint32_t primitivesPerChunk(std::uint32_t primitives, int workers) {
  const std::uint32_t balanced = primitives / (8u * static_cast<std::uint32_t>(std::max(workers, 1)));
  const std::uint32_t preferred = std::clamp(balanced, kMinPrimitivesPerChunk, kMaxPrimitivesPerChunk);
  return itemsPerTask(primitives, preferred, kMinPrimitivesPerChunk / 2, workers);
}

/// The viewports a draw's primitives select from, each with its scissor and clip planes.
struct ViewportSet {
  int count = 1;
  ViewportTransform transform[kMaxViewports];
  ClipPlanes planes[kMaxViewports];
};

ViewportSet* makeViewportSet(const PipelineState& state, int width, int height, FrameArena& arena) {
  auto* set = new (arena.allocate<ViewportSet>()) ViewportSet;
  set->count = viewportCount(state);
  for (int i = 0; i < set->count; ++i) {
    set->transform[i] = makeViewportTransform(state, width, height, i);
    const Viewport vp = viewportOf(state, i, width, height);
    set->planes[i] = makeTriangleClipPlanes(state.clipDepthRange, vp.width, vp.height, kGuardBandPixels);
  }
  return set;
}

/// Triangles ahead of the one being assembled whose vertices are prefetched: a shaded vertex
/// was written by whichever worker shaded its task, and a line another core wrote takes 110 ns
/// to arrive here (22 ns from the core's own L3), about a triangle's whole setup time.
/// Prepared triangles prefetch only their last vertex: in a mesh's order a triangle's new
/// vertex is mostly its last, and the others were near one before it (the tiny triangles'
/// frontend 32.4 -> 30.4 ms at 1 thread against all three, the bunny level).
constexpr std::uint32_t kPrefetchTriangles = 8;

/// Prefetches the preparation of a slot (none for a restart index's), and with `varyings` its
/// shaded vertex, which a prepared triangle reads only for its attributes.
/// Always inlined: g++'s interprocedural analysis counts a prefetch as free of side effects,
/// finds this function const, and drops the calls whose (void) result nobody uses.
[[gnu::always_inline]] inline void prefetchVertex(std::uint32_t slot, std::uint32_t uniqueCount, const float* shaded,
                                                  std::size_t stride, const VertexPrep* prep, bool varyings) {
  if (slot >= uniqueCount) return;
  __builtin_prefetch(prep + slot);
  if (!varyings) return;
  __builtin_prefetch(shaded + slot * stride);
  __builtin_prefetch(shaded + (slot + 1) * stride - 1);
}

/// What one binned primitive takes of its chunk's arena: its record with the parts its draw's
/// layout has, and 3 x N attributes.
std::size_t primitiveRecordBytes(const PipelineKernels& kernels) {
  return recordBytes(kernels.record) + 3 * sizeof(float) * static_cast<std::size_t>(kernels.varyingFloats);
}

/// Bytes past the next record that setup prefetches for writing (FrameArena::prefetchForWrite):
/// about four records ahead.
constexpr std::size_t kRecordWritePrefetch = 1024;

/// Clips, sets up and bins primitives into one chunk of the bins, in the chunk's arena.
class PrimitiveProcessor {
 public:
  PrimitiveProcessor(const DrawInput& in, const ViewportSet& viewports, const FrontendTarget& target, int chunk)
      : draw_(*in.draw), state_(*in.draw->state), arena_(target.bins.chunkArena(chunk)), bins_(target.bins),
        chunk_(chunk), floats_(in.draw->kernels->varyingFloats), layout_(in.draw->kernels->record),
        recordBytes_(primitiveRecordBytes(*in.draw->kernels)),
        recordStride_((recordBytes_ + alignof(RasterPrimitive) - 1) / alignof(RasterPrimitive) * alignof(RasterPrimitive)),
        writesViewportIndex_(in.draw->kernels->writesViewportIndex), viewports_(viewports),
        setsUpInBatches_(state_.multisample.rasterizationSamples == 1 && !state_.depthBias.enable) {
    // Depth clamp: no near/far clipping; setup clamps fragment depth to the viewport instead.
    if (state_.depthClampEnable) activePlanes_ &= ~kDepthClipPlanes;
  }

  /// Sets up what is still batched; the chunk's counts are then complete.
  const PipelineStatistics& finish() {
    flushBatch();
    return stats_;
  }

  /// A triangle whose vertices were prepared (prepareVertices, viewport 0): the common case of
  /// a triangle inside the guard band takes the precomputed outcodes and window positions.
  void triangle(std::uint32_t id, const float* a, const float* b, const float* c, const VertexPrep& pa,
                const VertexPrep& pb, const VertexPrep& pc) {
    if ((pa.code | pb.code | pc.code) != 0 || state_.polygonMode != PolygonMode::Fill) {
      // Wholly outside one plane of the view volume, by the prepared outcodes: what the general
      // path would find after computing them again (a non-finite vertex has no plane bits, so
      // its triangle still goes there to be counted invalid).
      if ((pa.code & pb.code & pc.code & activePlanes_) != 0) {
        ++stats_.primitivesCulled;
        return;
      }
      return triangle(id, a, b, c);
    }
    if (setsUpInBatches_) {
      batched_[batch_.count] = {id, {a, b, c}};
      batch_.add(pa, pb, pc);
      if (batch_.count == kTriangleBatch) flushBatch();
      return;
    }
    const WindowVertex w[3] = {{pa.x, pa.y, pa.z, pa.invW}, {pb.x, pb.y, pb.z, pb.invW}, {pc.x, pc.y, pc.z, pc.invW}};
    const vec4 p[3] = {position(a), position(b), position(c)};
    RasterPrimitive* prim = beginPrimitive();
    const SetupResult result = setupTriangle({{p[0], a + 4}, {p[1], b + 4}, {p[2], c + 4}}, w, a + 4, draw_,
                                             viewports_.transform[0], state_.cullMode, state_.frontFace, id,
                                             attributes_, *prim);
    if (!finishPrimitive(result, prim)) ++stats_.primitivesCulled;
  }

  void triangle(std::uint32_t id, const float* a, const float* b, const float* c) {
    flushBatch();  // primitives are binned in their order
    const vec4 p[3] = {position(a), position(b), position(c)};
    if (!finite(p[0]) || !finite(p[1]) || !finite(p[2])) {
      ++stats_.primitivesInvalid;
      return;
    }
    const int view = viewportOf(a);
    const ViewportTransform& vp = viewports_.transform[view];
    const ClipPlanes& planes = viewports_.planes[view];
    const std::uint32_t codes[3] = {outcode(planes, p[0]) & activePlanes_, outcode(planes, p[1]) & activePlanes_,
                                    outcode(planes, p[2]) & activePlanes_};
    if (codes[0] & codes[1] & codes[2]) {
      ++stats_.primitivesCulled;  // wholly outside one plane of the view volume
      return;
    }
    const std::uint32_t straddled = codes[0] | codes[1] | codes[2];
    const bool fill = state_.polygonMode == PolygonMode::Fill;
    if (!straddled) {
      if (!fill) {
        const float* const varyings[3] = {a + 4, b + 4, c + 4};
        outlinePolygon(id, p, varyings, 3, a + 4, vp);
      } else if (!setupAndBinTriangle({{p[0], a + 4}, {p[1], b + 4}, {p[2], c + 4}}, a + 4, id, vp)) {
        ++stats_.primitivesCulled;
      }
      return;
    }
    ++stats_.primitivesClipped;
    const ClipVertex tri[3] = {{p[0], a + 4}, {p[1], b + 4}, {p[2], c + 4}};
    float storage[kMaxNewClipVertices * kMaxVaryingFloats];
    ClippedPolygon poly;
    clipTriangle(tri, floats_, planes, straddled, storage, poly);
    for (int i = 0; i < poly.count; ++i)
      if (!(poly.position[i].w > 0.0f)) poly.count = 0;  // degenerate: a vertex at w <= 0
    if (poly.count < 3) {
      ++stats_.primitivesCulled;
      return;
    }
    if (!fill) {
      outlinePolygon(id, poly.position, poly.varyings, poly.count, a + 4, vp);
      return;
    }
    bool anyRasterized = false;
    for (int i = 1; i + 1 < poly.count; ++i)
      anyRasterized |= setupAndBinTriangle({{poly.position[0], poly.varyings[0]},
                                            {poly.position[i], poly.varyings[i]},
                                            {poly.position[i + 1], poly.varyings[i + 1]}},
                                           a + 4, id, vp);
    if (!anyRasterized) ++stats_.primitivesCulled;
  }

  void line(std::uint32_t id, const float* a, const float* b) {
    flushBatch();
    const vec4 pa = position(a), pb = position(b);
    if (!finite(pa) || !finite(pb)) {
      ++stats_.primitivesInvalid;
      return;
    }
    if (!segment(id, {pa, a + 4}, {pb, b + 4}, a + 4, viewports_.transform[viewportOf(a)], true))
      ++stats_.primitivesCulled;
  }

  void point(std::uint32_t id, const float* a) {
    flushBatch();
    const vec4 p = position(a);
    if (!finite(p)) {
      ++stats_.primitivesInvalid;
      return;
    }
    if (!pointAt(id, {p, a + 4}, a + 4, viewports_.transform[viewportOf(a)], true)) ++stats_.primitivesCulled;
  }

 private:
  static vec4 position(const float* v) { return {v[0], v[1], v[2], v[3]}; }

  /// Sets up and bins the batched triangles, in their order.
  void flushBatch() {
    if (batch_.count == 0) return;
    const ViewportTransform& vp = viewports_.transform[0];
    TriangleBatchSetup setup;
    setupTriangleBatch(batch_, vp, state_.cullMode, state_.frontFace, setup);
    int kept = 0;
    for (int t = 0; t < batch_.count; ++t) kept += setup.kept[t];
    stats_.primitivesCulled += batch_.count - kept;
    stats_.primitivesRasterized += kept;
    // One allocation for the batch's records: the arena's state lives in memory, and a record's
    // stores (bytes that may alias it) would make the compiler reload it for every record.
    std::byte* next = allocateRecords(kept);
    const std::size_t attributeOffset = recordBytes(layout_);
    const RasterPrimitive* records[kTriangleBatch];
    for (int t = 0, k = 0; t < batch_.count; ++t) {
      if (!setup.kept[t]) continue;
      float* attributes = floats_ > 0 ? reinterpret_cast<float*>(next + attributeOffset) : nullptr;
      RasterPrimitive* prim = createBatchRecord(next, layout_, setup, t, vp, draw_, batched_[t].id, attributes);
      next += recordStride_;
      if (floats_ > 0) {
        const float* const* v = batched_[t].vertices;
        writeAttributes(draw_, v[0] + 4, v[1] + 4, v[2] + 4, v[0] + 4, attributes);
      }
      records[k++] = prim;
    }
    // Binned after all are written, so that the bins' state is not reloaded after each record.
    bins_.insert(chunk_, records, kept);
    batch_.count = 0;
  }

  /// The viewport the provoking vertex selects (Vulkan leaves an index past the viewports
  /// undefined; we use viewport 0).
  int viewportOf(const float* provoking) const {
    if (!writesViewportIndex_) return 0;
    std::uint32_t index;
    std::memcpy(&index, provoking + 4 + floats_, sizeof index);
    return index < static_cast<std::uint32_t>(viewports_.count) ? static_cast<int>(index) : 0;
  }

  /// Polygon modes Line and Point (Vulkan "Polygon Mode"): after clipping, the polygon's culling and
  /// facing decide as in fill mode; then its edges are drawn as lines (each edge of every
  /// polygon, so edges two triangles share are drawn twice, as GPUs do) or its vertices as
  /// points, with the polygon's facing and its provoking vertex's flat varyings.
  void outlinePolygon(std::uint32_t id, const vec4* positions, const float* const* varyings, int count,
                      const float* flatSource, const ViewportTransform& vp) {
    const PolygonFacing facing = polygonFacing(positions, count, vp, state_.cullMode, state_.frontFace);
    if (facing == PolygonFacing::Culled) {
      ++stats_.primitivesCulled;
      return;
    }
    const bool front = facing == PolygonFacing::Front;
    bool any = false;
    for (int i = 0; i < count; ++i) {
      const SetupVertex v{positions[i], varyings[i]};
      if (state_.polygonMode == PolygonMode::Line) {
        const int j = i + 1 < count ? i + 1 : 0;
        any |= segment(id, v, {positions[j], varyings[j]}, flatSource, vp, front);
      } else {
        any |= pointAt(id, v, flatSource, vp, front);
      }
    }
    if (!any) ++stats_.primitivesCulled;
  }

  /// Clips, sets up and bins one line segment; returns whether it was kept.
  bool segment(std::uint32_t id, SetupVertex a, SetupVertex b, const float* flatSource, const ViewportTransform& vp,
               bool frontFacing) {
    float t0, t1;
    if (!clipLine(a.position, b.position, state_.clipDepthRange, t0, t1, !state_.depthClampEnable)) return false;
    float storage[2 * kMaxVaryingFloats];
    SetupVertex v[2] = {a, b};
    if (t0 > 0.0f || t1 < 1.0f) {
      ++stats_.primitivesClipped;
      for (int k = 0; k < floats_; ++k) {
        storage[k] = a.varyings[k] + t0 * (b.varyings[k] - a.varyings[k]);
        storage[kMaxVaryingFloats + k] = a.varyings[k] + t1 * (b.varyings[k] - a.varyings[k]);
      }
      v[0] = {a.position + (b.position - a.position) * t0, storage};
      v[1] = {a.position + (b.position - a.position) * t1, storage + kMaxVaryingFloats};
    }
    if (state_.lineWidth != 1.0f) return wideSegment(id, v, flatSource, vp, frontFacing);
    RasterPrimitive* prim = beginPrimitive();
    const SetupResult result = setupLine(v, flatSource, draw_, vp, id, attributes_, *prim);
    prim->frontFacing = frontFacing;
    return finishPrimitive(result, prim);
  }

  /// A wide line: up to two triangles sharing one attribute record.
  bool wideSegment(std::uint32_t id, const SetupVertex (&v)[2], const float* flatSource, const ViewportTransform& vp,
                   bool frontFacing) {
    const FrameArena::Mark mark = arena_.mark();
    RasterPrimitive* const prims[2] = {allocateRecord(), allocateRecord()};
    float* attributes = allocateAttributes();
    const int kept = setupWideLine(v, flatSource, draw_, vp, state_.lineWidth, id, attributes, prims);
    if (kept == 0) {
      arena_.rollback(mark);
      return false;
    }
    ++stats_.primitivesRasterized;
    for (int k = 0; k < kept; ++k) {
      prims[k]->frontFacing = frontFacing;
      bins_.insert(chunk_, prims[k]);
    }
    return true;
  }

  /// Culls (whole, outside the view volume), sets up and bins one point.
  bool pointAt(std::uint32_t id, const SetupVertex& v, const float* flatSource, const ViewportTransform& vp,
               bool frontFacing) {
    if (!pointInsideViewVolume(v.position, state_.clipDepthRange, !state_.depthClampEnable)) return false;
    RasterPrimitive* prim = beginPrimitive();
    const SetupResult result = setupPoint(v, flatSource, draw_, vp, state_.pointSize, id, attributes_, *prim);
    prim->frontFacing = frontFacing;
    return finishPrimitive(result, prim);
  }

  /// A record with its defaults, and its attributes.
  RasterPrimitive* beginPrimitive() {
    arena_.prefetchForWrite(kRecordWritePrefetch, recordBytes_);
    mark_ = arena_.mark();
    RasterPrimitive* prim = allocateRecord();
    attributes_ = allocateAttributes();
    return prim;
  }

  /// Storage for `count` records of batched setup, each with its attributes, recordStride_
  /// bytes apart; the lines past them prefetched for writing as beginPrimitive does.
  std::byte* allocateRecords(int count) {
    if (count == 0) return nullptr;
    const std::size_t bytes = static_cast<std::size_t>(count) * recordStride_;
    arena_.prefetchForWrite(kRecordWritePrefetch, bytes);
    return static_cast<std::byte*>(arena_.allocateBytes(bytes, alignof(RasterPrimitive)));
  }

  /// A primitive's 3 x N attributes; none for a draw without varyings (the arena would give
  /// it a byte, and the next record would be aligned past it).
  float* allocateAttributes() {
    return floats_ > 0 ? arena_.allocate<float>(3 * static_cast<std::size_t>(floats_)) : nullptr;
  }

  RasterPrimitive* allocateRecord() {
    return createRecord(arena_.allocateBytes(recordBytes(layout_), alignof(RasterPrimitive)), layout_);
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

  bool setupAndBinTriangle(const SetupVertex (&v)[3], const float* flatSource, std::uint32_t id,
                           const ViewportTransform& vp) {
    RasterPrimitive* prim = beginPrimitive();
    return finishPrimitive(
        setupTriangle(v, flatSource, draw_, vp, state_.cullMode, state_.frontFace, id, attributes_, *prim), prim);
  }

  const DrawContext& draw_;
  const PipelineState& state_;
  FrameArena& arena_;
  TileBins& bins_;
  int chunk_;
  // The chunk's own counts, copied out when it is done: counting in place, per primitive, into
  // an array of all chunks would make threads write neighbouring entries of one cache line.
  PipelineStatistics stats_;
  int floats_;
  RecordLayout layout_;      ///< the parts of the draw's records
  std::size_t recordBytes_;   ///< a record and its attributes
  std::size_t recordStride_;  ///< from one record of a batch to the next: recordBytes_, aligned
  bool writesViewportIndex_;
  const ViewportSet& viewports_;
  std::uint32_t activePlanes_ = ~0u;  ///< clip planes in use (depth clamp drops near and far)
  FrameArena::Mark mark_{};
  float* attributes_ = nullptr;
  // Prepared triangles of viewport 0 wait here to be set up kTriangleBatch at a time (single
  // sample, no depth bias; the others take setupTriangle).
  bool setsUpInBatches_;
  TriangleBatch batch_;
  struct Batched {
    std::uint32_t id;
    const float* vertices[3];  ///< shaded: clip position, then the varyings
  };
  Batched batched_[kTriangleBatch];
};

/// The runs the draw assembles: one, or those between restart indices.
std::uint32_t findRuns(const DrawInput& in, std::optional<std::uint32_t> restartIndex, FrameArena& arena,
                       PrimitiveRun*& runs) {
  const command::Draw& d = in.params;
  const Topology topology = in.draw->state->topology;
  if (!restartIndex) {
    runs = arena.allocate<PrimitiveRun>(2);
    runs[0] = {0, 0};
    runs[1] = {d.count, primitiveCount(topology, d.count)};
    return 1;
  }
  runs = arena.allocate<PrimitiveRun>(d.count / 2 + 2);
  return findRestartRuns(
      topology, d.count,
      [&](std::uint32_t i) { return readIndex(in.indices, std::uint64_t(d.first) + i) == *restartIndex; }, runs);
}

}  // namespace

void runDrawFrontend(const DrawInput& in, FrontendTarget& target, PipelineStatistics& stats) {
  const command::Draw& d = in.params;
  if (d.count == 0 || d.instanceCount == 0) return;
  const PipelineState& state = *in.draw->state;
  FrameArena& mainArena = target.arena;
  const std::optional<std::uint32_t> restartIndex = restartIndexOf(in);
  const VertexSlots slots = collectVertices(in, restartIndex, mainArena, target.pool);
  PrimitiveRun* runs = nullptr;
  const std::uint32_t runCount = findRuns(in, restartIndex, mainArena, runs);
  const ViewportSet* viewports = makeViewportSet(state, target.width, target.height, mainArena);
  const std::size_t stride = 4 + static_cast<std::size_t>(in.draw->kernels->varyingFloats) +
                             (in.draw->kernels->writesViewportIndex ? 1 : 0);
  const std::uint32_t primitives = runs[runCount].firstPrimitive;
  stats.verticesIn += std::uint64_t(d.count) * d.instanceCount;
  stats.primitivesIn += std::uint64_t(primitives) * d.instanceCount;
  const std::uint32_t verticesPerTask =
      itemsPerTask(slots.uniqueCount, kVerticesPerTask, kMinVerticesPerTask, target.pool.size());
  const int vertexTasks = static_cast<int>((slots.uniqueCount + verticesPerTask - 1) / verticesPerTask);
  const std::uint32_t groupPrimitives = std::min(primitives, kPrimitivesPerGroup);
  const std::uint32_t perChunk = primitivesPerChunk(groupPrimitives, target.pool.size());
  const int chunksPerGroup = static_cast<int>((groupPrimitives + perChunk - 1) / perChunk);
  PipelineStatistics* chunkStats = mainArena.allocate<PipelineStatistics>(std::max(chunksPerGroup, 1));
  const std::uint64_t recordBytes = primitiveRecordBytes(*in.draw->kernels);

  // Triangles of viewport 0 prepare their vertices once (with viewport indices written by the
  // shader, each triangle's viewport is known only at assembly).
  const bool prepares = verticesPerPrimitive(state.topology) == 3 && !in.draw->kernels->writesViewportIndex;
  VertexPrep* prep = prepares ? mainArena.allocate<VertexPrep>(slots.uniqueCount) : nullptr;
  for (std::uint32_t instance = 0; instance < d.instanceCount; ++instance) {
    float* shaded = mainArena.allocate<float>(stride * slots.uniqueCount);
    target.pool.parallelFor(vertexTasks, [&](int task, int) {
      const std::uint32_t first = task * verticesPerTask;
      const std::uint32_t count = std::min(verticesPerTask, slots.uniqueCount - first);
      in.draw->kernels->vertex(in.draw->shader, in.fetch, slots.unique + first, count, d.firstInstance + instance,
                               shaded + first * stride, stride);
      if (prep)
        prepareVertices(shaded + first * stride, stride, count, viewports->transform[0], viewports->planes[0],
                        prep + first);
    });
    stats.vertexShaderInvocations += slots.uniqueCount;

    for (std::uint32_t group = 0; group < primitives; group += kPrimitivesPerGroup) {
      const std::uint32_t groupEnd = std::min(primitives, group + kPrimitivesPerGroup);
      const int chunks = static_cast<int>((groupEnd - group + perChunk - 1) / perChunk);
      const int firstChunk = target.bins.addChunks(chunks);
      target.pool.parallelFor(chunks, [&](int chunk, int) {
        PrimitiveProcessor processor(in, *viewports, target, firstChunk + chunk);
        const std::uint32_t begin = group + chunk * perChunk;
        const std::uint32_t end = std::min(groupEnd, begin + perChunk);
        withSlotLookup(slots, [&](const auto slotOf) {
          if (prep) {
            // Prepared triangles, the common case, have a loop of their own: the general one's
            // body is too large for g++ to inline, and its call per triangle cost the tiny
            // triangles' frontend 2%. It takes its values by copy: through references, g++
            // loaded them again after every store to the batch.
            visitRuns(state.topology, runs, runCount, begin, end,
                      [&processor, slotOf, shaded, stride, prep, unique = slots.uniqueCount, count = d.count,
                       varyings = in.draw->kernels->varyingFloats > 0](
                          std::uint32_t id, std::uint32_t i0, std::uint32_t i1, std::uint32_t i2)
                          [[gnu::always_inline]] {
                            if (const std::uint32_t ahead = i2 + 3 * kPrefetchTriangles; ahead < count)
                              prefetchVertex(slotOf(ahead), unique, shaded, stride, prep, varyings);
                            const std::uint32_t s0 = slotOf(i0), s1 = slotOf(i1), s2 = slotOf(i2);
                            processor.triangle(id, shaded + s0 * stride, shaded + s1 * stride, shaded + s2 * stride,
                                               prep[s0], prep[s1], prep[s2]);
                          });
            return;
          }
          const auto vertex = [&](std::uint32_t position) { return shaded + slotOf(position) * stride; };
          visitRuns(state.topology, runs, runCount, begin, end,
                    [&](std::uint32_t id, std::uint32_t i0, std::uint32_t i1, std::uint32_t i2) {
                      switch (verticesPerPrimitive(state.topology)) {
                        case 1: processor.point(id, vertex(i0)); break;
                        case 2: processor.line(id, vertex(i0), vertex(i1)); break;
                        default: processor.triangle(id, vertex(i0), vertex(i1), vertex(i2)); break;
                      }
                    });
        });
        chunkStats[chunk] = processor.finish();
      });
      std::uint64_t binned = 0;
      for (int c = 0; c < chunks; ++c) {
        stats += chunkStats[c];
        binned += chunkStats[c].primitivesRasterized;
      }
      if (target.flusher && target.bins.addRecordBytes(binned * recordBytes) > target.recordBudget)
        target.flusher->flushBins();
    }
  }
}

}  // namespace softgpu::detail

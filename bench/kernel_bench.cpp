// Kernel benchmarks: each pipeline stage in isolation, calling the internal functions
// directly (no Device, no thread pool), single-threaded, on synthetic inputs built outside
// the timed loop. Items/s counts the stage's natural unit: vertices, triangles, primitives,
// quads or fragments (see each benchmark's label).
//   build-kbench/bench/softgpu_bench --benchmark_filter=Kernel --benchmark_min_time=0.2
#include <benchmark/benchmark.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <random>
#include <vector>

#include "pipeline/frontend/clipping.hpp"
#include "pipeline/frontend/primitive_setup.hpp"
#include "pipeline/frontend/triangle_batch_setup.hpp"
#include "pipeline/raster/quad_emitter.hpp"
#include "pipeline/raster/rasterizers.hpp"
#include "pipeline/raster/tile_bins.hpp"
#include "softgpu/detail/draw_context.hpp"
#include "softgpu/detail/fragment_kernel.hpp"
#include "softgpu/detail/vertex_kernel.hpp"
#include "softgpu/image.hpp"
#include "softgpu/math.hpp"
#include "softgpu/shader.hpp"

namespace {

using namespace softgpu;
using namespace softgpu::detail;

constexpr int kWidth = 1920, kHeight = 1080, kTileSize = 64;
constexpr int kVaryings = 6;  // BlinnPhong::Varyings: normal + view position

/// MVP transform in vertex(), Blinn-Phong (diffuse + specular^32 by squaring) in fragment().
struct BlinnPhong {
  template <class F> struct Varyings {
    vec3T<F> normal;
    vec3T<F> viewPosition;
  };
  mat4 mvp, modelView;
  vec3 lightDir{0.267f, 0.535f, 0.802f};  // unit, view space
  vec3 color{0.8f, 0.6f, 0.4f};

  Varyings<float> vertex(const VertexInput& in, vec4& clip) const {
    const vec4 p = in.attribute(0);
    clip = mvp * p;
    return {(modelView * vec4(in.attribute3(1), 0.0f)).xyz(), (modelView * p).xyz()};
  }
  template <class F> void fragment(const FragmentInput<F, Varyings<F>>& in, FragmentOutput<F>& out) const {
    const vec3T<F> n = normalize(in.varyings.normal);
    const vec3T<F> l(lightDir);
    const vec3T<F> v = -normalize(in.varyings.viewPosition);
    const vec3T<F> h = normalize(l + v);
    const F diffuse = max(dot(n, l), F(0.0f));
    F s = max(dot(n, h), F(0.0f));
    s = s * s, s = s * s, s = s * s, s = s * s, s = s * s;  // ^32
    const F c = F(0.1f) + diffuse;
    out.color[0] = {c * color.x + s, c * color.y + s, c * color.z + s, F(1.0f)};
  }
};
static_assert(varyingFloatCount<BlinnPhong>() == kVaryings);

BlinnPhong makeShader() {
  BlinnPhong s;
  s.modelView = lookAt(vec3{0.0f, 0.0f, 3.0f}, vec3{0.0f}, vec3{0.0f, 1.0f, 0.0f});
  s.mvp = perspective(1.0f, float(kWidth) / float(kHeight), 0.1f, 100.0f) * s.modelView;
  return s;
}

/// Clip position of a window pixel position at clip w (z = depth * w, ZeroToOne range).
vec4 clipFromPixel(float px, float py, float depth, float w) {
  return {(px / kWidth * 2.0f - 1.0f) * w, (1.0f - py / kHeight * 2.0f) * w, depth * w, w};
}

/// State, kernels and draw context for the stages after vertex shading.
struct DrawSetup {
  PipelineState state;
  PipelineKernels kernels;
  DrawContext draw;
  BlinnPhong shader = makeShader();
  ViewportTransform viewport;

  explicit DrawSetup(FragmentKernel fragment) {
    state.depth = {true, true, CompareOp::LessOrEqual};  // equal depths keep passing each iteration
    kernels.vertex = &shadeVertices<BlinnPhong>;
    kernels.fragment = fragment;
    kernels.varyingFloats = kVaryings;
    kernels.record = recordLayoutOf<BlinnPhong>();
    draw = {&state, &kernels, &shader, 0};
    viewport = makeViewportTransform(state, kWidth, kHeight);
  }
};

/// A triangle given as 3 vertices of (clip position, kVaryings floats).
struct ClipTriangle {
  float v[3][4 + kVaryings];
  vec4 position(int i) const { return {v[i][0], v[i][1], v[i][2], v[i][3]}; }
};

/// Random small triangles (edges up to `size` pixels) on the screen, random w and depth.
std::vector<ClipTriangle> smallTriangles(std::size_t count, float size, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> cx(size, kWidth - size), cy(size, kHeight - size), off(-size, size),
      unit(0.0f, 1.0f), w(1.0f, 4.0f);
  std::vector<ClipTriangle> tris(count);
  for (ClipTriangle& t : tris) {
    const float x = cx(rng), y = cy(rng), depth = 0.1f + 0.8f * unit(rng);
    for (int i = 0; i < 3; ++i) {
      const vec4 p = clipFromPixel(x + off(rng), y + off(rng), depth, w(rng));
      std::memcpy(t.v[i], &p, sizeof p);
      for (int k = 0; k < kVaryings; ++k) t.v[i][4 + k] = unit(rng);
    }
  }
  return tris;
}

/// Sets up triangles into `prims` (attributes into `attributes`, 3 * kVaryings per primitive);
/// drops the culled (zero-area) ones.
void setupAll(const DrawSetup& d, const std::vector<ClipTriangle>& tris, std::vector<FullRecord>& prims,
              std::vector<float>& attributes) {
  prims.resize(tris.size());
  attributes.resize(tris.size() * 3 * kVaryings);
  std::size_t kept = 0;
  for (const ClipTriangle& t : tris) {
    const SetupVertex v[3] = {{t.position(0), t.v[0] + 4}, {t.position(1), t.v[1] + 4}, {t.position(2), t.v[2] + 4}};
    if (setupTriangle(v, t.v[0] + 4, d.draw, d.viewport, CullMode::None, FrontFace::CounterClockwise,
                      static_cast<std::uint32_t>(kept), attributes.data() + kept * 3 * kVaryings,
                      prims[kept].primitive) == SetupResult::Rasterize)
      ++kept;
  }
  prims.resize(kept);
}

// --- vertex ----------------------------------------------------------------------------

struct VertexData {
  static constexpr std::size_t kCount = 100'000;
  static constexpr std::uint32_t kStride = 7 * sizeof(float);  // position xyzw, normal xyz
  std::vector<float> vertices;
  std::vector<std::uint32_t> indices;
  VertexLayout layout;
  VertexFetch fetch;

  VertexData() : vertices(kCount * 7), indices(kCount) {
    std::mt19937 rng(1);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    for (std::size_t i = 0; i < kCount; ++i) {
      float* v = vertices.data() + i * 7;
      v[0] = u(rng), v[1] = u(rng), v[2] = u(rng), v[3] = 1.0f;
      const vec3 n = normalize(vec3{u(rng), u(rng), u(rng) + 2.0f});
      v[4] = n.x, v[5] = n.y, v[6] = n.z;
      indices[i] = static_cast<std::uint32_t>(i);
    }
    layout.bindings = {{0, kStride, InputRate::Vertex}};
    layout.attributes = {{0, 0, VertexFormat::Float4, 0}, {1, 0, VertexFormat::Float3, 16}};
    std::array<VertexStream, kMaxVertexBindings> streams{};
    streams[0] = {reinterpret_cast<const std::byte*>(vertices.data()), vertices.size() * sizeof(float)};
    fetch = makeVertexFetch(layout, streams);
  }
};

void BM_KernelVertexFetch(benchmark::State& state) {
  const VertexData data;
  vec4 attributes[kMaxVertexAttributes];
  for (auto _ : state) {
    for (std::uint32_t i = 0; i < VertexData::kCount; ++i) {
      fetchVertex(data.fetch, i, 0, attributes);
      benchmark::DoNotOptimize(attributes);
    }
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * VertexData::kCount));
  state.SetLabel("vertices");
}
BENCHMARK(BM_KernelVertexFetch);

void BM_KernelVertexShade(benchmark::State& state) {
  const VertexData data;
  const BlinnPhong shader = makeShader();
  constexpr std::size_t kOutStride = 4 + kVaryings;
  std::vector<float> out(VertexData::kCount * kOutStride);
  for (auto _ : state) {
    shadeVertices<BlinnPhong>(&shader, data.fetch, data.indices.data(), VertexData::kCount, 0, out.data(), kOutStride);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * VertexData::kCount));
  state.SetLabel("vertices, fetch + MVP");
}
BENCHMARK(BM_KernelVertexShade);

// --- clipping --------------------------------------------------------------------------

/// Triangles straddling the near plane (z = 0): one or two vertices behind it.
void BM_KernelClipNear(benchmark::State& state) {
  constexpr std::size_t kCount = 4096;
  std::vector<ClipTriangle> tris = smallTriangles(kCount, 200.0f, 2);
  for (std::size_t i = 0; i < kCount; ++i)
    for (int v = 0; v < (i % 2 ? 1 : 2); ++v) tris[i].v[v][2] = -0.5f * tris[i].v[v][3];
  const ClipPlanes planes = makeTriangleClipPlanes(ClipDepthRange::ZeroToOne, kWidth, kHeight, 8192.0f);
  std::vector<std::uint32_t> masks(kCount);
  for (std::size_t i = 0; i < kCount; ++i)
    masks[i] = outcode(planes, tris[i].position(0)) | outcode(planes, tris[i].position(1)) |
               outcode(planes, tris[i].position(2));
  float storage[kMaxNewClipVertices * kVaryings];
  ClippedPolygon poly;
  for (auto _ : state) {
    for (std::size_t i = 0; i < kCount; ++i) {
      const ClipTriangle& t = tris[i];
      const ClipVertex tri[3] = {{t.position(0), t.v[0] + 4}, {t.position(1), t.v[1] + 4}, {t.position(2), t.v[2] + 4}};
      clipTriangle(tri, kVaryings, planes, masks[i], storage, poly);
      benchmark::DoNotOptimize(poly);
    }
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * kCount));
  state.SetLabel("triangles");
}
BENCHMARK(BM_KernelClipNear);

// --- triangle setup --------------------------------------------------------------------

/// A triangle's window vertices, as the frontend prepares them per vertex.
struct WindowTriangle {
  WindowVertex v[3];
};

std::vector<WindowTriangle> windowVertices(const std::vector<ClipTriangle>& tris, const ViewportTransform& vp) {
  std::vector<WindowTriangle> w(tris.size());
  for (std::size_t i = 0; i < tris.size(); ++i)
    for (int k = 0; k < 3; ++k) w[i].v[k] = toWindow(tris[i].position(k), vp);
  return w;
}

/// setupTriangle one triangle at a time, from clip positions (prepared:0) or from the window
/// vertices the frontend prepares per vertex (prepared:1, the path the batch replaces).
void BM_KernelSetupTriangle(benchmark::State& state) {
  constexpr std::size_t kCount = 4096;
  const bool prepared = state.range(0) != 0;
  const DrawSetup d(nullptr);
  const std::vector<ClipTriangle> tris = smallTriangles(kCount, 12.0f, 3);
  const std::vector<WindowTriangle> windows = windowVertices(tris, d.viewport);
  float attributes[3 * kVaryings];
  FullRecord record;  // the draw's records have varying planes
  RasterPrimitive& prim = record.primitive;
  for (auto _ : state) {
    for (std::size_t i = 0; i < kCount; ++i) {
      const ClipTriangle& t = tris[i];
      const SetupVertex v[3] = {{t.position(0), t.v[0] + 4}, {t.position(1), t.v[1] + 4}, {t.position(2), t.v[2] + 4}};
      const auto id = static_cast<std::uint32_t>(i);
      benchmark::DoNotOptimize(
          prepared ? setupTriangle(v, windows[i].v, t.v[0] + 4, d.draw, d.viewport, CullMode::None,
                                   FrontFace::CounterClockwise, id, attributes, prim)
                   : setupTriangle(v, t.v[0] + 4, d.draw, d.viewport, CullMode::None, FrontFace::CounterClockwise,
                                   id, attributes, prim));
      benchmark::DoNotOptimize(record);
      benchmark::DoNotOptimize(attributes);
    }
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * kCount));
  state.SetLabel("triangles");
}
BENCHMARK(BM_KernelSetupTriangle)->ArgName("prepared")->Arg(0)->Arg(1);

/// The batched setup of the same triangles, kTriangleBatch at a time, with each kept record
/// and its attributes written as the frontend writes them.
void BM_KernelSetupTriangleBatch(benchmark::State& state) {
  constexpr std::size_t kCount = 4096;
  static_assert(kCount % kTriangleBatch == 0);
  const DrawSetup d(nullptr);
  const std::vector<ClipTriangle> tris = smallTriangles(kCount, 12.0f, 3);
  const std::vector<WindowTriangle> windows = windowVertices(tris, d.viewport);
  float attributes[3 * kVaryings];
  FullRecord record;
  RasterPrimitive& prim = record.primitive;
  TriangleBatch batch;
  TriangleBatchSetup setup;
  for (auto _ : state) {
    for (std::size_t first = 0; first < kCount; first += kTriangleBatch) {
      batch.count = 0;
      for (int t = 0; t < kTriangleBatch; ++t) batch.add(windows[first + t].v[0], windows[first + t].v[1], windows[first + t].v[2]);
      setupTriangleBatch(batch, d.viewport, CullMode::None, FrontFace::CounterClockwise, setup);
      for (int t = 0; t < kTriangleBatch; ++t) {
        if (!setup.kept[t]) continue;
        const ClipTriangle& tri = tris[first + t];
        writeBatchTriangle(setup, t, d.viewport, d.draw, static_cast<std::uint32_t>(first + t), attributes, prim);
        writeAttributes(d.draw, tri.v[0] + 4, tri.v[1] + 4, tri.v[2] + 4, tri.v[0] + 4, attributes);
        benchmark::DoNotOptimize(record);
        benchmark::DoNotOptimize(attributes);
      }
    }
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * kCount));
  state.SetLabel("triangles");
}
BENCHMARK(BM_KernelSetupTriangleBatch);

// --- binning ---------------------------------------------------------------------------

/// 100k primitives of up to 16x16 pixels at 1920x1080 into 64-pixel tiles, in chunks of
/// 2048 as the frontend does; configure() (emptying the bins) is part of each iteration.
void BM_KernelBinning(benchmark::State& state) {
  constexpr int kCount = 100'000, kPerChunk = 2048, kChunks = (kCount + kPerChunk - 1) / kPerChunk;
  std::mt19937 rng(4);
  std::uniform_int_distribution<int> x(0, kWidth - 17), y(0, kHeight - 17), size(1, 16);
  std::vector<RasterPrimitive> prims(kCount);
  for (RasterPrimitive& p : prims) {
    p.minX = x(rng), p.minY = y(rng);
    p.maxX = p.minX + size(rng) - 1, p.maxY = p.minY + size(rng) - 1;
  }
  TileBins bins;
  for (auto _ : state) {
    bins.configure(kWidth, kHeight, kTileSize);
    const int first = bins.addChunks(kChunks);
    for (int i = 0; i < kCount; ++i) bins.insert(first + i / kPerChunk, &prims[i]);
    benchmark::DoNotOptimize(bins);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * kCount);
  state.SetLabel("primitives");
}
BENCHMARK(BM_KernelBinning);

// --- coverage --------------------------------------------------------------------------

/// The fragment kernel of the coverage benchmarks: counts quads, shades nothing.
std::uint64_t countQuads(const RasterPrimitive&, const QuadBatch& batch, const AttachmentSet&, FragmentCounters& counters) {
  counters.fragmentsShaded += static_cast<std::uint64_t>(batch.count);
  return 0;
}

/// Small (edges up to 12 pixels) triangles, each rasterized within its 64-pixel tile(s).
void BM_KernelCoverageSmall(benchmark::State& state) {
  const DrawSetup d(&countQuads);
  std::vector<FullRecord> prims;
  std::vector<float> attributes;
  setupAll(d, smallTriangles(4096, 12.0f, 5), prims, attributes);
  const AttachmentSet attachments;
  FragmentCounters counters;
  TileState tile;  // no depth attachment: neither Hi-Z nor hidden surface removal
  DrawInTile draw;  // the primitives share one draw
  draw.select(*prims.front().primitive.draw, attachments, tile);
  for (auto _ : state) {
    for (const FullRecord& record : prims) {
      const RasterPrimitive& p = record.primitive;
      QuadEmitter emitter(p, draw, attachments, counters, tile, 0);
      for (int ty = p.minY / kTileSize; ty <= p.maxY / kTileSize; ++ty)
        for (int tx = p.minX / kTileSize; tx <= p.maxX / kTileSize; ++tx)
          rasterizeTriangle(p, Rect{tx * kTileSize, ty * kTileSize, kTileSize, kTileSize}, emitter);
    }
    benchmark::DoNotOptimize(counters);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * prims.size()));
  state.counters["quads_per_tri"] =
      static_cast<double>(counters.fragmentsShaded) / static_cast<double>(state.iterations() * prims.size());
  state.SetLabel("triangles");
}
BENCHMARK(BM_KernelCoverageSmall);

/// One triangle over half the 1920x1080 target, rasterized tile by tile.
void BM_KernelCoverageLarge(benchmark::State& state) {
  const DrawSetup d(&countQuads);
  ClipTriangle t{};
  const vec4 p[3] = {clipFromPixel(0.0f, 0.0f, 0.5f, 1.0f), clipFromPixel(kWidth, 0.0f, 0.5f, 1.0f),
                     clipFromPixel(0.0f, kHeight, 0.5f, 1.0f)};
  for (int i = 0; i < 3; ++i) std::memcpy(t.v[i], &p[i], sizeof p[i]);
  std::vector<FullRecord> prims;
  std::vector<float> attributes;
  setupAll(d, {t}, prims, attributes);
  if (prims.size() != 1) {
    state.SkipWithError("large triangle was culled");
    return;
  }
  const AttachmentSet attachments;
  FragmentCounters counters;
  TileState tile;
  DrawInTile draw;
  draw.select(*prims[0].primitive.draw, attachments, tile);
  std::uint64_t before = 0;
  for (auto _ : state) {
    for (int ty = 0; ty * kTileSize < kHeight; ++ty)
      for (int tx = 0; tx * kTileSize < kWidth; ++tx) {
        QuadEmitter emitter(prims[0].primitive, draw, attachments, counters, tile, 0);
        rasterizeTriangle(prims[0].primitive, Rect{tx * kTileSize, ty * kTileSize, kTileSize, kTileSize}, emitter);
      }
    benchmark::DoNotOptimize(counters);
    if (before == 0) before = counters.fragmentsShaded;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(counters.fragmentsShaded));
  state.counters["quads_per_tri"] = static_cast<double>(before);
  state.SetLabel("quads");
}
BENCHMARK(BM_KernelCoverageLarge);

// --- fragment shading ------------------------------------------------------------------

/// Full batches (every quad fully covered) over one 64x64 tile, Blinn-Phong into RGBA8 with
/// a D32F LessOrEqual depth test and write (always passing: same depth each iteration).
void BM_KernelFragmentShade(benchmark::State& state) {
  DrawSetup d(&shadeQuadBatch<BlinnPhong>);
  ClipTriangle t{};
  const vec4 p[3] = {clipFromPixel(-100.0f, -100.0f, 0.3f, 1.0f), clipFromPixel(400.0f, -100.0f, 0.5f, 2.0f),
                     clipFromPixel(-100.0f, 400.0f, 0.7f, 3.0f)};
  const float varyings[3][kVaryings] = {{0.0f, 0.0f, 1.0f, -1.0f, -1.0f, -3.0f},
                                        {0.7f, 0.0f, 0.7f, 1.0f, -1.0f, -3.5f},
                                        {0.0f, 0.7f, 0.7f, -1.0f, 1.0f, -4.0f}};
  for (int i = 0; i < 3; ++i) {
    std::memcpy(t.v[i], &p[i], sizeof p[i]);
    std::memcpy(t.v[i] + 4, varyings[i], sizeof varyings[i]);
  }
  std::vector<FullRecord> prims;
  std::vector<float> attributes;
  setupAll(d, {t}, prims, attributes);
  if (prims.size() != 1) {
    state.SkipWithError("triangle was culled");
    return;
  }
  Image color(Format::RGBA8_UNORM, kWidth, kHeight), depth(Format::D32_FLOAT, kWidth, kHeight);
  color.clear({0.0f, 0.0f, 0.0f, 1.0f});
  depth.clearDepth(1.0f);
  AttachmentSet attachments;
  attachments.color[0] = &color;
  attachments.colorCount = 1;
  attachments.depth = &depth;

  std::vector<QuadBatch> batches;
  QuadBatch batch;
  for (int y = 0; y < kTileSize; y += 2)
    for (int x = 0; x < kTileSize; x += 2) {
      batch.x[batch.count] = x, batch.y[batch.count] = y, batch.coverage[batch.count] = 15;
      if (++batch.count == kQuadsPerBatch) batches.push_back(batch), batch.count = 0;
    }
  FragmentCounters counters;
  for (auto _ : state) {
    for (const QuadBatch& b : batches) shadeQuadBatch<BlinnPhong>(prims[0].primitive, b, attachments, counters);
    benchmark::DoNotOptimize(counters);
    benchmark::ClobberMemory();
  }
  if (counters.depthTestPasses != counters.fragmentsShaded) state.SkipWithError("depth test rejected fragments");
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * batches.size() * kLaneCount));
  state.SetLabel("fragments");
}
BENCHMARK(BM_KernelFragmentShade);

/// The color output stage alone over one 64x64 tile of full batches: arg 0 = the format
/// (0 RGBA8_UNORM, 1 RGBA8_SRGB, 2 RGBA16_FLOAT, 3 RGBA32_FLOAT), arg 1 = blending off (0)
/// or alpha blending (1). The RGBA8 cases are the lane-parallel path, the others per lane.
void BM_KernelColorOutput(benchmark::State& state) {
  const Format formats[] = {Format::RGBA8_UNORM, Format::RGBA8_SRGB, Format::RGBA16_FLOAT, Format::RGBA32_FLOAT};
  Image color(formats[state.range(0)], kTileSize, kTileSize);
  color.clear({0.2f, 0.4f, 0.6f, 1.0f});
  AttachmentSet attachments;
  attachments.color[0] = &color;
  attachments.colorCount = 1;
  PipelineState pipelineState;
  if (state.range(1)) pipelineState.colorBlend.attachments[0] = ColorBlendAttachment::alpha();
  FragmentOutput<Lanes, 1> out;
  const Lanes ramp([](auto i) { return static_cast<float>(i) / kLaneCount; });
  out.color[0] = {ramp, Lanes(0.5f) - ramp * 0.25f, Lanes(0.75f), Lanes(0.25f) + ramp * 0.5f};
  std::vector<QuadBatch> batches;
  QuadBatch batch;
  for (int y = 0; y < kTileSize; y += 2)
    for (int x = 0; x < kTileSize; x += 2) {
      batch.x[batch.count] = x, batch.y[batch.count] = y, batch.coverage[batch.count] = 15;
      if (++batch.count == kQuadsPerBatch) batches.push_back(batch), batch.count = 0;
    }
  std::vector<LaneLayout> layouts;
  for (const QuadBatch& b : batches) layouts.emplace_back(b);
  const LaneMask live(true);
  for (auto _ : state) {
    for (std::size_t i = 0; i < batches.size(); ++i)
      writeColorLanes(attachments, pipelineState, out, batches[i], layouts[i], live);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * batches.size() * kLaneCount));
  state.SetLabel("fragments");
}
BENCHMARK(BM_KernelColorOutput)->ArgsProduct({{0, 1, 2, 3}, {0, 1}});

}  // namespace

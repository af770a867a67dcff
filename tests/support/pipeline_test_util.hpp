// Shared helpers of the pipeline unit and property tests (tests/unit/pipeline_*_test.cpp),
// which drive the pipeline only through the public API (softgpu/softgpu.hpp):
// - tiny shaders: IdShader (primitiveId + 1 and the facing as color), AttributeShader
//   (one vec4 varying with a chosen interpolation qualifier, written as color),
//   FragCoordShader (fragCoord as color);
// - running one render pass into RGBA32F (or any) color and optional depth and reading it
//   back with the statistics of each draw;
// - window-space triangles in pixels, converted to exact clip positions, and each one's
//   coverage rendered in its own pass (there is no blending yet, so coverage counts are
//   accumulated on the CPU);
// - independent references written for the tests, not shared with src/: an exact integer
//   rasterizer (snap to 1/256 px with ties to even, top-left rule as the Vulkan spec words
//   it: a top edge is horizontal with the interior below, a left edge is one with the
//   interior to its right), a double-precision polygon clipper and a classifier of pixels
//   against a polygon with an explicit "too close to an edge to tell" band.
//
// Exactness of windowToClip: for power-of-two targets, window coordinates on the 1/256 grid
// with |x|, |y| < 2^14 and w a power of two, the clip coordinates are exact in float and the
// pipeline's divide and viewport transform reproduce the window coordinates exactly.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "softgpu/softgpu.hpp"

namespace softgpu::ptest {

// --- vertices ------------------------------------------------------------------------------

/// The vertex of the standard layout: location 0 = clip position, location 1 = a payload
/// the shaders pass on as a varying.
struct Vertex {
  vec4 position;
  vec4 attribute{0.0f, 0.0f, 0.0f, 0.0f};
};
static_assert(sizeof(Vertex) == 32);

/// Binding 0 (stride 32, per vertex): location 0 Float4 at 0, location 1 Float4 at 16.
VertexLayout standardLayout();
/// A PipelineState with the standard layout and the given topology (everything else default).
PipelineState standardState(Topology topology = Topology::TriangleList);

/// The clip position whose window position, for a full-target viewport, is (x, y) pixels
/// (y down) at NDC depth z, scaled by w (clip = (ndc * w, w)).
vec4 windowToClip(double x, double y, int width, int height, double z = 0.5, double w = 1.0);
/// The window position of an NDC point for a full-target viewport (double precision).
dvec2 ndcToWindow(double nx, double ny, int width, int height);
/// NDC x, y of the center of pixel (px, py) for a full-target viewport.
dvec2 pixelCenterNdc(int px, int py, int width, int height);

// --- shaders -------------------------------------------------------------------------------

/// Passes the clip position; color 0 = (primitiveId + 1, tag, window depth, 1 if front-facing
/// else 0). `tag` tells draws apart.
struct IdShader {
  template <class F> struct Varyings {};
  float tag = 0.0f;

  Varyings<float> vertex(const VertexInput& in, vec4& clip) const {
    clip = in.attribute(0);
    return {};
  }
  template <class F> void fragment(const FragmentInput<F, Varyings<F>>& in, FragmentOutput<F>& out) const {
    out.color[0] = {F(static_cast<float>(in.primitiveId + 1)), F(tag), in.fragCoord.z,
                    F(in.frontFacing ? 1.0f : 0.0f)};
  }
};

/// Passes the clip position and attribute 1 as a vec4 varying with qualifier I; color 0 is
/// the interpolated varying.
template <Interpolation I> struct AttributeShaderT {
  template <class F> struct Varyings {
    vec4T<F> value;
  };
  static constexpr std::array<Interpolation, 4> interpolation{I, I, I, I};

  Varyings<float> vertex(const VertexInput& in, vec4& clip) const {
    clip = in.attribute(0);
    return {in.attribute(1)};
  }
  template <class F> void fragment(const FragmentInput<F, Varyings<F>>& in, FragmentOutput<F>& out) const {
    out.color[0] = in.varyings.value;
  }
};
using AttributeShader = AttributeShaderT<Interpolation::Perspective>;

/// Passes the clip position; color 0 = fragCoord (x, y, window depth, 1 / w).
struct FragCoordShader {
  template <class F> struct Varyings {};
  Varyings<float> vertex(const VertexInput& in, vec4& clip) const {
    clip = in.attribute(0);
    return {};
  }
  template <class F> void fragment(const FragmentInput<F, Varyings<F>>& in, FragmentOutput<F>& out) const {
    out.color[0] = in.fragCoord;
  }
};

// --- running passes ------------------------------------------------------------------------

/// The device most tests share (2 worker threads, 64 px tiles).
Device& sharedDevice();

struct TargetSpec {
  int width = 64, height = 64;
  Format colorFormat = Format::RGBA32_FLOAT;
  std::optional<Format> depthFormat;
  /// Cleared at the start of the pass; unset means "load" (the image starts zeroed / at 1).
  std::optional<vec4> clearColor = vec4{0.0f, 0.0f, 0.0f, 0.0f};
  std::optional<float> clearDepth = 1.0f;

  static TargetSpec sized(int width, int height, std::optional<Format> depthFormat = std::nullopt) {
    TargetSpec s;
    s.width = width;
    s.height = height;
    s.depthFormat = depthFormat;
    return s;
  }
};

/// A pass's result read back: colors of attachment 0 as linear RGBA, depth values and the
/// statistics of each draw.
struct Frame {
  int width = 0, height = 0;
  std::vector<vec4> color;
  std::vector<float> depth;  ///< empty without a depth attachment
  std::vector<PipelineStatistics> drawStats;

  const vec4& at(int x, int y) const { return color[static_cast<std::size_t>(y) * width + x]; }
  float depthAt(int x, int y) const { return depth[static_cast<std::size_t>(y) * width + x]; }
  PipelineStatistics total() const;
  /// Pixels whose color differs from `background` (any channel).
  int countNot(const vec4& background) const;
  /// 1 where color.x != 0.
  std::vector<std::uint8_t> maskOfX() const;
};

/// Records one pass into fresh images of `spec` (record binds pipelines, buffers and draws),
/// submits it on `device` and reads it back.
Frame runPass(Device& device, const TargetSpec& spec, const std::function<void(CommandBuffer&)>& record);

/// One pass with one non-indexed draw of all `vertices` through a pipeline for S with `state`
/// (its vertex layout is replaced by the standard one when empty).
template <Shader S>
Frame drawVertices(Device& device, const TargetSpec& spec, PipelineState state, const S& shader,
                   const std::vector<Vertex>& vertices) {
  if (state.vertexLayout.attributes.empty()) state.vertexLayout = standardLayout();
  const Pipeline<S> pipeline = device.createPipeline<S>(state, shader);
  const Buffer buffer = Buffer::fromVector(vertices);
  return runPass(device, spec, [&](CommandBuffer& cb) {
    cb.bindPipeline(pipeline);
    cb.bindVertexBuffer(0, buffer);
    cb.draw(static_cast<std::uint32_t>(vertices.size()));
  });
}

/// Like drawVertices, with a 32-bit index buffer and one drawIndexed of all indices.
template <Shader S>
Frame drawIndexedVertices(Device& device, const TargetSpec& spec, PipelineState state, const S& shader,
                          const std::vector<Vertex>& vertices, const std::vector<std::uint32_t>& indices) {
  if (state.vertexLayout.attributes.empty()) state.vertexLayout = standardLayout();
  const Pipeline<S> pipeline = device.createPipeline<S>(state, shader);
  const Buffer vb = Buffer::fromVector(vertices);
  const Buffer ib = Buffer::fromVector(indices);
  return runPass(device, spec, [&](CommandBuffer& cb) {
    cb.bindPipeline(pipeline);
    cb.bindVertexBuffer(0, vb);
    cb.bindIndexBuffer(ib, IndexType::U32);
    cb.drawIndexed(static_cast<std::uint32_t>(indices.size()));
  });
}

// --- window-space triangles ----------------------------------------------------------------

/// A triangle in window pixels (y down, pixel centers at +0.5).
struct WindowTriangle {
  std::array<dvec2, 3> v;
};

/// Three vertices per triangle at NDC depth z, clip w = 1 (exact, see the file comment).
std::vector<Vertex> toVertices(std::span<const WindowTriangle> triangles, int width, int height, double z = 0.5);

/// The coverage of each triangle rendered alone (one pass and one R32F image per triangle,
/// all in one submission) by `device`: masks[i][y * width + x] = 1 where triangle i made a
/// fragment. `stats`, when given, receives each triangle's draw statistics; `scissor`, when
/// given, is the pipeline's scissor rectangle.
std::vector<std::vector<std::uint8_t>> renderCoverageEach(Device& device, std::span<const WindowTriangle> triangles,
                                                          int width, int height,
                                                          std::vector<PipelineStatistics>* stats = nullptr,
                                                          std::optional<Rect> scissor = std::nullopt);

/// All triangles in one draw (TriangleList, IdShader): per pixel 0 or 1 + the primitiveId of
/// the last triangle that covered it.
std::vector<int> renderIdImage(Device& device, std::span<const WindowTriangle> triangles, int width, int height);

// --- the independent exact reference rasterizer -------------------------------------------

/// Round to the nearest 1/256 px, ties to even (independent of the pipeline's lrint path:
/// exact decomposition in double).
std::int64_t snapToSubpixel(double windowCoordinate);

/// A triangle snapped to 1/256 px.
struct SnappedTriangle {
  std::array<std::int64_t, 3> x, y;
};
SnappedTriangle snap(const WindowTriangle& t);

/// Whether the center of pixel (px, py) is covered: inside all three edges, or exactly on an
/// edge that is a top edge (horizontal, the third vertex below it) or a left edge (not
/// horizontal, the third vertex to its right). Zero-area triangles cover nothing.
bool referenceCovers(const SnappedTriangle& t, int px, int py);
/// referenceCovers for every pixel of a width x height image (1 = covered).
std::vector<std::uint8_t> referenceCoverage(const WindowTriangle& t, int width, int height);

/// The same rule for a convex polygon given in 1/256 px in either winding (each edge a top
/// or left edge by the gradient of its inside function); used for clipped polygons whose
/// vertices are exact. Fewer than 3 vertices or zero area cover nothing.
std::vector<std::uint8_t> referencePolygonCoverage(std::span<const std::array<std::int64_t, 2>> vertices, int width,
                                                   int height);

// --- double-precision references for clipping ----------------------------------------------

/// Sutherland-Hodgman in double against dot(plane, p) >= 0 for each plane.
std::vector<dvec4> clipPolygon(std::vector<dvec4> polygon, std::span<const dvec4> planes);
/// The view-volume planes |x|, |y| <= w and the depth range.
std::vector<dvec4> viewVolumePlanes(ClipDepthRange range = ClipDepthRange::ZeroToOne);

enum class PixelClass : std::uint8_t { Outside, Inside, Ambiguous };
/// Classifies the center of each pixel against a convex window-space polygon: Inside when it
/// is farther than `margin` px inside every edge, Outside when farther than `margin` outside
/// one, else Ambiguous (rounding in clipping and snapping may decide either way there).
std::vector<PixelClass> classifyPixels(std::span<const dvec2> polygon, int width, int height, double margin);

// --- diagnostics ---------------------------------------------------------------------------

/// "(x,y) got G want W" for the first `limit` differing pixels, and the total.
std::string describeMaskDifference(std::span<const std::uint8_t> got, std::span<const std::uint8_t> want, int width,
                                   int limit = 8);
/// Simple deterministic random numbers (our own mapping of std::mt19937, whose output the
/// standard fixes), so scenes do not depend on the standard library's distributions.
class Rng {
 public:
  explicit Rng(std::uint32_t seed) : engine_(seed) {}
  /// Uniform integer in [lo, hi].
  std::int64_t range(std::int64_t lo, std::int64_t hi);
  /// Uniform double in [0, 1).
  double unit();
  /// Uniform double in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * unit(); }

 private:
  std::mt19937 engine_;
};

/// A random point on the 1/256 grid with coordinates in [lo, hi] pixels.
dvec2 randomGridPoint(Rng& rng, double lo, double hi);

}  // namespace softgpu::ptest

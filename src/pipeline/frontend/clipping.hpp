// Clipping in homogeneous clip space (before the perspective divide): Sutherland-Hodgman
// for triangles against near, far and (only where needed) the guard band; Liang-Barsky for
// lines against the whole view volume; whole-point culling.
#pragma once

#include <cstdint>

#include "softgpu/math/vec.hpp"
#include "softgpu/pipeline_state.hpp"

namespace softgpu::detail {

/// A vertex as the clipper sees it: clip position followed by `floats` varyings.
struct ClipVertex {
  vec4 position;
  const float* varyings;
};

/// The planes a triangle is clipped against, as dot(plane, position) + offset >= 0 inside:
/// near, far, -x, +x, -y, +y (these four at the guard band) and w >= kMinClipW.
struct ClipPlanes {
  static constexpr int kCount = 7;
  vec4 plane[kCount];
  float offset[kCount];

  float distance(int p, const vec4& position) const {
    return distance<float>(p, position.x, position.y, position.z, position.w);
  }
  /// For one position (float) or lanes of them (Lanes, the vertex preparation): the dot
  /// product fused as g++ contracted it, spelled out so that both give the same bits.
  template <class F> F distance(int p, const F& x, const F& y, const F& z, const F& w) const {
    const vec4& n = plane[p];
    return fma(w, F(n.w), fma(z, F(n.z), fma(x, F(n.x), y * n.y))) + offset[p];
  }
};

/// Near and far alone allow w = 0 when z = 0 too (a vertex at the homogeneous origin, or
/// on the plane at infinity); the w plane keeps the perspective divide finite. Tiny, so that
/// it never cuts geometry a real near plane keeps.
inline constexpr float kMinClipW = 1e-20f;

/// Near and far for the depth range, and x/y planes at the guard band: |x| <= gx * w and
/// |y| <= gy * w, where gx, gy put the band `guardPixels` beyond each viewport edge.
ClipPlanes makeTriangleClipPlanes(ClipDepthRange range, float viewportWidth, float viewportHeight,
                                  float guardPixels);

/// Bit p set when the vertex is outside plane p.
std::uint32_t outcode(const ClipPlanes& planes, const vec4& position);

/// The largest polygon clipping a triangle against ClipPlanes can produce.
inline constexpr int kMaxClippedVertices = 3 + ClipPlanes::kCount;

/// Output polygon of the triangle clipper: positions and varyings of each vertex.
struct ClippedPolygon {
  int count = 0;
  vec4 position[kMaxClippedVertices];
  float* varyings[kMaxClippedVertices];  ///< each points at `floats` floats of caller storage
};

/// Each plane creates at most two new vertices.
inline constexpr int kMaxNewClipVertices = 2 * ClipPlanes::kCount;

/// Clips a triangle against the planes whose bits are set in `planeMask`. `storage` must hold
/// kMaxNewClipVertices * floats floats for the new vertices' varyings. New vertices are
/// always computed from the inside vertex towards the outside one, so a shared edge gets
/// the same point from both triangles whatever their vertex order.
void clipTriangle(const ClipVertex (&triangle)[3], int floats, const ClipPlanes& planes, std::uint32_t planeMask,
                  float* storage, ClippedPolygon& out);

/// The clip planes near (bit 0) and far (bit 1); depth clamp turns them off (Vulkan
/// "Primitive Clipping": with depthClampEnable the z bounds of the view volume are ignored).
inline constexpr std::uint32_t kDepthClipPlanes = 3u;

/// Liang-Barsky clip of the segment a-b to the view volume (|x|, |y| <= w, and the depth
/// range unless clipDepth is false). Returns false when nothing remains; otherwise t0 <= t1
/// are the kept parameters.
bool clipLine(const vec4& a, const vec4& b, ClipDepthRange range, float& t0, float& t1, bool clipDepth = true);

/// Whether a point lies inside the view volume, its depth range only when clipDepth (points
/// are kept or culled whole).
bool pointInsideViewVolume(const vec4& p, ClipDepthRange range, bool clipDepth = true);

}  // namespace softgpu::detail

// Vertex preparation (see vertex_preparation.hpp).
#include "vertex_preparation.hpp"

#include <cmath>
#include <cstdlib>

#include "softgpu/detail/vertex_kernel.hpp"
#include "softgpu/math/lanes.hpp"

namespace softgpu::detail {

VertexPrep prepareVertex(const vec4& p, const ViewportTransform& vp, const ClipPlanes& planes) {
  VertexPrep prep;
  if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z) || !std::isfinite(p.w)) {
    prep.code = VertexPrep::kNotFinite;
    return prep;
  }
  prep.code = outcode(planes, p);
  if (prep.code != 0) return prep;  // clipped or culled: the window position is not used
  const WindowVertex w = toWindow(p, vp);
  if (std::abs(w.x) >= kBatchSetupReach || std::abs(w.y) >= kBatchSetupReach) {
    prep.code = VertexPrep::kNoWindow;
    return prep;
  }
  prep.x = static_cast<std::int32_t>(w.x);
  prep.y = static_cast<std::int32_t>(w.y);
  prep.z = w.z;
  prep.invW = w.invW;
  return prep;
}

namespace {

using Codes = stdx::rebind_simd_t<std::uint32_t, Lanes>;

/// prepareVertex for kLaneCount vertices, positions given by component: the same arithmetic
/// (ClipPlanes::distance and windowPosition, which toWindow rounds), lane by lane.
void prepareLanes(const float (&position)[4][kLaneCount], const ViewportTransform& vp, const ClipPlanes& planes,
                  VertexPrep* out) {
  const Lanes x(position[0], stdx::element_aligned), y(position[1], stdx::element_aligned);
  const Lanes z(position[2], stdx::element_aligned), w(position[3], stdx::element_aligned);
  // The code is built as a float, a sum of distinct powers of two (exact), so that every mask
  // stays a float lane mask; it converts to its integer exactly.
  Lanes code(0.0f);
  for (int i = 0; i < ClipPlanes::kCount; ++i)
    stdx::where(!(planes.distance(i, x, y, z, w) >= 0.0f), code) += static_cast<float>(1u << i);
  const WindowPosition<Lanes> window = windowPosition(x, y, z, w, vp);
  // Rounded to nearest, ties to even, as lrint does; within the reach the integer is exact.
  const Lanes rx = stdx::nearbyint(window.x), ry = stdx::nearbyint(window.y);
  constexpr float kReach = static_cast<float>(kBatchSetupReach);
  const LaneMask inReach = stdx::abs(rx) < kReach && stdx::abs(ry) < kReach;
  stdx::where(code == 0.0f && !inReach, code) = static_cast<float>(VertexPrep::kNoWindow);
  const LaneMask finite = stdx::isfinite(x) && stdx::isfinite(y) && stdx::isfinite(z) && stdx::isfinite(w);
  stdx::where(!finite, code) = static_cast<float>(VertexPrep::kNotFinite);
  // Lanes out of reach or not finite keep 0, which nobody reads (their code is not 0).
  const LaneInts ix = stdx::static_simd_cast<LaneInts>(select(inReach, rx, Lanes(0.0f)));
  const LaneInts iy = stdx::static_simd_cast<LaneInts>(select(inReach, ry, Lanes(0.0f)));
  alignas(64) std::uint32_t codes[kLaneCount];
  alignas(64) std::int32_t xi[kLaneCount], yi[kLaneCount];
  alignas(64) float zf[kLaneCount], qf[kLaneCount];
  stdx::static_simd_cast<Codes>(code).copy_to(codes, stdx::element_aligned);
  ix.copy_to(xi, stdx::element_aligned);
  iy.copy_to(yi, stdx::element_aligned);
  window.z.copy_to(zf, stdx::element_aligned);
  window.invW.copy_to(qf, stdx::element_aligned);
  for (int j = 0; j < kLaneCount; ++j) out[j] = {codes[j], xi[j], yi[j], zf[j], qf[j]};
}

}  // namespace

void prepareVertices(const float* shaded, std::size_t stride, std::uint32_t count, const ViewportTransform& vp,
                     const ClipPlanes& planes, VertexPrep* out) {
  std::uint32_t i = 0;
  for (; i + kLaneCount <= count; i += kLaneCount) {
    alignas(64) float position[4][kLaneCount];
    for (int j = 0; j < kLaneCount; ++j)
      for (int c = 0; c < 4; ++c) position[c][j] = shaded[(i + j) * stride + c];
    // The output's lines a group ahead, as shadeVertices prefetches its own.
    const auto* ahead = reinterpret_cast<const char*>(out + i + kWritePrefetchVertices);
    for (std::size_t b = 0; b < kLaneCount * sizeof(VertexPrep); b += 64) __builtin_prefetch(ahead + b, 1);
    prepareLanes(position, vp, planes, out + i);
  }
  for (; i < count; ++i) {
    const float* v = shaded + i * stride;
    out[i] = prepareVertex({v[0], v[1], v[2], v[3]}, vp, planes);
  }
}

}  // namespace softgpu::detail

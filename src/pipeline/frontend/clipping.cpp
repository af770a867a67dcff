// Homogeneous clipping (see clipping.hpp).
#include "clipping.hpp"

#include <algorithm>
#include <utility>

namespace softgpu::detail {

ClipPlanes makeTriangleClipPlanes(ClipDepthRange range, float viewportWidth, float viewportHeight,
                                  float guardPixels) {
  const float gx = 1.0f + 2.0f * guardPixels / viewportWidth;
  const float gy = 1.0f + 2.0f * guardPixels / viewportHeight;
  ClipPlanes p;
  p.plane[0] = range == ClipDepthRange::ZeroToOne ? vec4{0, 0, 1, 0} : vec4{0, 0, 1, 1};  // z >= 0 or z >= -w
  p.plane[1] = {0, 0, -1, 1};                                                               // z <= w
  p.plane[2] = {1, 0, 0, gx};                                                               // x >= -gx w
  p.plane[3] = {-1, 0, 0, gx};                                                              // x <= gx w
  p.plane[4] = {0, 1, 0, gy};
  p.plane[5] = {0, -1, 0, gy};
  p.plane[6] = {0, 0, 0, 1};  // w - kMinClipW >= 0
  for (float& o : p.offset) o = 0.0f;
  p.offset[6] = -kMinClipW;
  return p;
}

std::uint32_t outcode(const ClipPlanes& planes, const vec4& position) {
  std::uint32_t code = 0;
  for (int i = 0; i < ClipPlanes::kCount; ++i)
    if (!(planes.distance(i, position) >= 0.0f)) code |= 1u << i;
  return code;
}

namespace {

struct PolygonBuffer {
  int count = 0;
  vec4 position[kMaxClippedVertices + ClipPlanes::kCount];
  const float* varyings[kMaxClippedVertices + ClipPlanes::kCount];
};

}  // namespace

void clipTriangle(const ClipVertex (&triangle)[3], int floats, const ClipPlanes& planes, std::uint32_t planeMask,
                  float* storage, ClippedPolygon& out) {
  PolygonBuffer buffers[2];
  PolygonBuffer* in = &buffers[0];
  PolygonBuffer* next = &buffers[1];
  for (int i = 0; i < 3; ++i) {
    in->position[i] = triangle[i].position;
    in->varyings[i] = triangle[i].varyings;
  }
  in->count = 3;
  int newVertices = 0;

  for (int p = 0; p < ClipPlanes::kCount && in->count > 0; ++p) {
    if (!(planeMask & (1u << p))) continue;
    next->count = 0;
    for (int i = 0; i < in->count; ++i) {
      const int j = (i + 1) % in->count;
      const float di = planes.distance(p, in->position[i]);
      const float dj = planes.distance(p, in->position[j]);
      const bool insideI = di >= 0.0f, insideJ = dj >= 0.0f;
      if (insideI) {
        next->position[next->count] = in->position[i];
        next->varyings[next->count++] = in->varyings[i];
      }
      if (insideI == insideJ) continue;
      // Interpolate from the inside vertex towards the outside one (canonical direction).
      const int a = insideI ? i : j, b = insideI ? j : i;
      const float da = insideI ? di : dj, db = insideI ? dj : di;
      const float t = da / (da - db);
      float* v = storage + newVertices++ * floats;
      const float* va = in->varyings[a];
      const float* vb = in->varyings[b];
      for (int k = 0; k < floats; ++k) v[k] = va[k] + t * (vb[k] - va[k]);
      next->position[next->count] = in->position[a] + (in->position[b] - in->position[a]) * t;
      next->varyings[next->count++] = v;
    }
    std::swap(in, next);
  }

  out.count = in->count;
  for (int i = 0; i < in->count; ++i) {
    out.position[i] = in->position[i];
    out.varyings[i] = const_cast<float*>(in->varyings[i]);
  }
}

bool clipLine(const vec4& a, const vec4& b, ClipDepthRange range, float& t0, float& t1, bool clipDepth) {
  // Each boundary as dot(plane, p) + offset >= 0; the segment is p(t) = a + t (b - a).
  const vec4 planes[7] = {
      range == ClipDepthRange::ZeroToOne ? vec4{0, 0, 1, 0} : vec4{0, 0, 1, 1},
      {0, 0, -1, 1}, {1, 0, 0, 1}, {-1, 0, 0, 1}, {0, 1, 0, 1}, {0, -1, 0, 1}, {0, 0, 0, 1},
  };
  const float offsets[7] = {0, 0, 0, 0, 0, 0, -kMinClipW};
  t0 = 0.0f;
  t1 = 1.0f;
  for (int p = clipDepth ? 0 : 2; p < 7; ++p) {
    const float da = dot(planes[p], a) + offsets[p], db = dot(planes[p], b) + offsets[p];
    if (da < 0.0f && db < 0.0f) return false;
    if (da >= 0.0f && db >= 0.0f) continue;
    const float t = da / (da - db);
    if (da < 0.0f) t0 = std::max(t0, t);
    else t1 = std::min(t1, t);
    if (t0 > t1) return false;
  }
  return true;
}

bool pointInsideViewVolume(const vec4& p, ClipDepthRange range, bool clipDepth) {
  const float zMin = range == ClipDepthRange::ZeroToOne ? 0.0f : -p.w;
  const bool insideDepth = !clipDepth || (p.z >= zMin && p.z <= p.w);
  return p.w >= kMinClipW && p.x >= -p.w && p.x <= p.w && p.y >= -p.w && p.y <= p.w && insideDepth;
}

}  // namespace softgpu::detail

// Primitive setup (see primitive_setup.hpp). Bit budget: window coordinates stay within the
// guard band (|x|, |y| < 2^15 pixels, so < 2^23 in 1/256 units); edge coefficients are
// differences (< 2^24) and edge values products of two of them plus a constant (< 2^49):
// int64 holds them exactly.
#include "primitive_setup.hpp"

#include "depth_bias.hpp"

#include <algorithm>
#include <cmath>

namespace softgpu::detail {

int viewportCount(const PipelineState& state) {
  return state.viewports.empty() ? 1 : static_cast<int>(state.viewports.size());
}

Viewport viewportOf(const PipelineState& state, int index, int targetWidth, int targetHeight) {
  if (!state.viewports.empty()) return state.viewports[index];
  return state.viewport.value_or(Viewport{0.0f, 0.0f, static_cast<float>(targetWidth), static_cast<float>(targetHeight)});
}

DepthRange viewportDepthRange(const PipelineState& state, int viewportIndex) {
  const Viewport vp = viewportOf(state, viewportIndex, 0, 0);  // the default's size is not its depth range
  return {std::min(vp.minDepth, vp.maxDepth), std::max(vp.minDepth, vp.maxDepth)};
}

ViewportTransform makeViewportTransform(const PipelineState& state, int targetWidth, int targetHeight,
                                        int viewportIndex) {
  const Viewport vp = viewportOf(state, viewportIndex, targetWidth, targetHeight);
  const std::optional<Rect>& scissorOfAll = state.scissor;
  const std::optional<Rect> scissor =
      state.scissors.empty() ? scissorOfAll : std::optional<Rect>(state.scissors[viewportIndex]);
  ViewportTransform t{};
  // Vulkan 25.9: x_w = (w/2) x_ndc + (x + w/2); our NDC has +y up, so y is mirrored.
  t.scaleX = vp.width * 0.5f;
  t.offsetX = vp.x + vp.width * 0.5f;
  t.scaleY = -vp.height * 0.5f;
  t.offsetY = vp.y + vp.height * 0.5f;
  if (state.clipDepthRange == ClipDepthRange::ZeroToOne) {
    t.depthScale = vp.maxDepth - vp.minDepth;
    t.depthOffset = vp.minDepth;
  } else {
    t.depthScale = (vp.maxDepth - vp.minDepth) * 0.5f;
    t.depthOffset = (vp.maxDepth + vp.minDepth) * 0.5f;
  }
  // GPUs scissor to the viewport implicitly; with a guard band we must do it explicitly.
  // Clamped to the target before the conversion (a viewport may lie anywhere), and below
  // kept within it, so that every primitive's bounds fit the record's 16 bits.
  const auto pixel = [](float v, int size) { return static_cast<std::int32_t>(std::clamp(v, 0.0f, float(size))); };
  std::int32_t x0 = pixel(std::floor(vp.x), targetWidth);
  std::int32_t y0 = pixel(std::floor(vp.y), targetHeight);
  std::int32_t x1 = pixel(std::ceil(vp.x + vp.width), targetWidth);
  std::int32_t y1 = pixel(std::ceil(vp.y + vp.height), targetHeight);
  if (scissor) {
    const Rect& s = *scissor;
    x0 = std::max(x0, s.x);
    y0 = std::max(y0, s.y);
    x1 = std::min<std::int64_t>(x1, std::int64_t(s.x) + s.width);
    y1 = std::min<std::int64_t>(y1, std::int64_t(s.y) + s.height);
  }
  // 0 <= x0 <= x1 <= the target's width (a scissor may lie outside it); empty stays empty.
  t.x1 = std::max(x1, 0);
  t.y1 = std::max(y1, 0);
  t.x0 = std::min(x0, t.x1);
  t.y0 = std::min(y0, t.y1);
  t.index = static_cast<std::uint8_t>(viewportIndex);
  return t;
}

WindowVertex toWindow(const vec4& clip, const ViewportTransform& vp) {
  const WindowPosition<float> p = windowPosition<float>(clip.x, clip.y, clip.z, clip.w, vp);
  // lrint rounds to nearest with ties to even in the default rounding mode, as llvmpipe does.
  return {std::lrint(p.x), std::lrint(p.y), p.z, p.invW};
}

namespace {

/// Pixels i whose sample 256 i + 128 lies in [lo, hi] (1/256 units), as [first, last]; with
/// `anySample`, the pixels whose area [256 i, 256 i + 255] meets [lo, hi] (multisampling:
/// samples lie anywhere in the pixel).
void sampleRange(std::int64_t lo, std::int64_t hi, std::int32_t& first, std::int32_t& last, bool anySample = false) {
  const std::int64_t half = anySample ? 0 : kSubpixelScale / 2;
  const std::int64_t reach = anySample ? kSubpixelScale - 1 : 0;
  // ceil((lo - reach - half) / 256) and floor((hi - half) / 256) with floor division for negatives.
  const auto floorDiv = [](std::int64_t a, std::int64_t b) { return a >= 0 ? a / b : -((-a + b - 1) / b); };
  first = static_cast<std::int32_t>(-floorDiv(-(lo - reach - half), kSubpixelScale));
  last = static_cast<std::int32_t>(floorDiv(hi - half, kSubpixelScale));
}

static_assert(Image::kMaxDimension <= INT16_MAX, "a record's 16-bit pixel bounds hold every target's pixels");

/// Sets the primitive's pixel bounds to [x0, x1] x [y0, y1] within the viewport's pixels.
void setBounds(RasterPrimitive& p, std::int32_t x0, std::int32_t x1, std::int32_t y0, std::int32_t y1,
               const ViewportTransform& vp) {
  // Clamped in 32 bits, into the viewport's pixels and one past them, so that the record's
  // 16 bits hold the bounds and a range that misses the viewport stays empty (min > max).
  p.minX = static_cast<std::int16_t>(std::clamp(x0, vp.x0, vp.x1));
  p.minY = static_cast<std::int16_t>(std::clamp(y0, vp.y0, vp.y1));
  p.maxX = static_cast<std::int16_t>(std::clamp(x1, vp.x0 - 1, vp.x1 - 1));
  p.maxY = static_cast<std::int16_t>(std::clamp(y1, vp.y0 - 1, vp.y1 - 1));
}

/// Edge functions and pixel bounds of a triangle of nonzero `area`; false when its bounds
/// hold no pixel of the viewport. `anySample`: bounds for multisampling (any point of a pixel).
bool setupTriangleCoverage(const WindowVertex (&w)[3], std::int64_t area, const ViewportTransform& vp,
                           bool anySample, RasterPrimitive& out) {
  const std::int64_t orient = area > 0 ? 1 : -1;
  for (int i = 0; i < 3; ++i) {
    const WindowVertex& a = w[(i + 1) % 3];
    const WindowVertex& b = w[(i + 2) % 3];
    const std::int64_t A = (a.y - b.y) * orient, B = (b.x - a.x) * orient;
    const std::int64_t C = (a.x * b.y - a.y * b.x) * orient;
    // Top-left rule (y down): a left edge has the interior at +x (A > 0), a top edge is
    // horizontal with the interior below (A == 0, B > 0). Others exclude samples on them.
    const bool topLeft = A > 0 || (A == 0 && B > 0);
    out.edgeA[i] = static_cast<std::int32_t>(A);
    out.edgeB[i] = static_cast<std::int32_t>(B);
    out.edgeC[i] = topLeft ? C : C - 1;
  }

  std::int32_t x0, x1, y0, y1;
  sampleRange(std::min({w[0].x, w[1].x, w[2].x}), std::max({w[0].x, w[1].x, w[2].x}), x0, x1, anySample);
  sampleRange(std::min({w[0].y, w[1].y, w[2].y}), std::max({w[0].y, w[1].y, w[2].y}), y0, y1, anySample);
  setBounds(out, x0, x1, y0, y1, vp);
  if (out.minX > out.maxX || out.minY > out.maxY) return false;
  // Bounds of at most 2x2 sample points (single-sample): test them here, exactly as the
  // rasterizer would, and cull a triangle that covers none, so that it costs neither binning
  // nor a visit in the backend (meshes seen from afar have many such slivers).
  if (!anySample && out.maxX - out.minX < 2 && out.maxY - out.minY < 2) {
    for (std::int32_t y = out.minY; y <= out.maxY; ++y)
      for (std::int32_t x = out.minX; x <= out.maxX; ++x) {
        const std::int64_t sx = std::int64_t{x} * kSubpixelScale + kSubpixelScale / 2;
        const std::int64_t sy = std::int64_t{y} * kSubpixelScale + kSubpixelScale / 2;
        bool covered = true;
        for (int e = 0; e < 3; ++e) covered &= std::int64_t{out.edgeA[e]} * sx + std::int64_t{out.edgeB[e]} * sy + out.edgeC[e] >= 0;
        if (covered) return true;
      }
    return false;
  }
  return true;
}

/// Interpolation planes of a line from window endpoints w0 to w1 (not coincident): the
/// parameter t = ((p - p0) . d) / |d|^2 along the segment (Vulkan "Basic Line
/// Segment Rasterization") is linear in window space. `out.draw` is set.
void setupLineInterpolation(const WindowVertex& w0, const WindowVertex& w1, const ViewportTransform& vp,
                            const float* attributes, RasterPrimitive& out) {
  const double x0 = static_cast<double>(w0.x) / kSubpixelScale, y0 = static_cast<double>(w0.y) / kSubpixelScale;
  const double x1 = static_cast<double>(w1.x) / kSubpixelScale, y1 = static_cast<double>(w1.y) / kSubpixelScale;
  const double dx = x1 - x0, dy = y1 - y0, len2 = dx * dx + dy * dy;
  const double ta = dx / len2, tb = dy / len2;
  out.refX = static_cast<float>(x0);
  out.refY = static_cast<float>(y0);
  const double q0 = w0.invW, q1 = w1.invW;
  storeVaryingPlanes(out, attributes, {static_cast<float>(ta * q1), static_cast<float>(tb * q1)}, {},
                     {static_cast<float>(ta), static_cast<float>(tb)}, {});
  out.invW = {static_cast<float>(ta * (q1 - q0)), static_cast<float>(tb * (q1 - q0)), static_cast<float>(q0)};
  out.depth = {static_cast<float>(ta * (w1.z - w0.z)), static_cast<float>(tb * (w1.z - w0.z)), w0.z};
  out.viewport = vp.index;
}

}  // namespace

void writeAttributes(const DrawContext& draw, const float* v0, const float* v1, const float* v2,
                     const float* flatSource, float* out) {
  const int n = draw.kernels->varyingFloats;
  for (int k = 0; k < n; ++k) {
    if (draw.kernels->interpolation[k] == Interpolation::Flat) {
      out[k] = flatSource[k];
      out[n + k] = 0.0f;
      out[2 * n + k] = 0.0f;
    } else {
      out[k] = v0[k];
      out[n + k] = v1 ? v1[k] - v0[k] : 0.0f;
      out[2 * n + k] = v2 ? v2[k] - v0[k] : 0.0f;
    }
  }
}

SetupResult setupTriangle(const SetupVertex (&v)[3], const float* flatSource, const DrawContext& draw,
                          const ViewportTransform& vp, CullMode cull, FrontFace frontFace, std::uint32_t primitiveId,
                          float* attributeStorage, RasterPrimitive& out) {
  const WindowVertex w[3] = {toWindow(v[0].position, vp), toWindow(v[1].position, vp), toWindow(v[2].position, vp)};
  return setupTriangle(v, w, flatSource, draw, vp, cull, frontFace, primitiveId, attributeStorage, out);
}

SetupResult setupTriangle(const SetupVertex (&v)[3], const WindowVertex (&w)[3], const float* flatSource,
                          const DrawContext& draw, const ViewportTransform& vp, CullMode cull, FrontFace frontFace,
                          std::uint32_t primitiveId, float* attributeStorage, RasterPrimitive& out) {
  const std::int64_t area = (w[1].x - w[0].x) * (w[2].y - w[0].y) - (w[2].x - w[0].x) * (w[1].y - w[0].y);
  if (area == 0) return SetupResult::Culled;  // zero area after snapping: no fragments
  // In the y-down window a positive area is clockwise as seen on screen.
  const bool counterClockwise = area < 0;
  const bool front = counterClockwise == (frontFace == FrontFace::CounterClockwise);
  if ((cull == CullMode::Back && !front) || (cull == CullMode::Front && front)) return SetupResult::Culled;

  out.kind = PrimitiveKind::Triangle;
  out.frontFacing = front;
  out.primitiveId = primitiveId;
  out.draw = &draw;

  if (!setupTriangleCoverage(w, area, vp, draw.state->multisample.rasterizationSamples > 1, out)) return SetupResult::Culled;

  // Screen-linear barycentrics lambda_i = E_i(p) / area, planes in pixels relative to vertex 0
  // (E_1 and E_2 vanish at vertex 0), computed in double and stored as float.
  const double inv = static_cast<double>(kSubpixelScale) / static_cast<double>(area);
  const double l1a = static_cast<double>(w[2].y - w[0].y) * inv, l1b = static_cast<double>(w[0].x - w[2].x) * inv;
  const double l2a = static_cast<double>(w[0].y - w[1].y) * inv, l2b = static_cast<double>(w[1].x - w[0].x) * inv;
  out.refX = static_cast<float>(static_cast<double>(w[0].x) / kSubpixelScale);
  out.refY = static_cast<float>(static_cast<double>(w[0].y) / kSubpixelScale);
  const double q0 = w[0].invW, q1 = w[1].invW, q2 = w[2].invW;
  storeVaryingPlanes(out, attributeStorage, {static_cast<float>(l1a * q1), static_cast<float>(l1b * q1)},
                     {static_cast<float>(l2a * q2), static_cast<float>(l2b * q2)},
                     {static_cast<float>(l1a), static_cast<float>(l1b)}, {static_cast<float>(l2a), static_cast<float>(l2b)});
  // The sums of two products as one fused multiply-add each, spelled out: left to the
  // compiler's contraction, the batched setup (triangle_batch_setup.cpp) could round differently.
  out.invW = {static_cast<float>(std::fma(l1a, q1 - q0, l2a * (q2 - q0))),
              static_cast<float>(std::fma(l1b, q1 - q0, l2b * (q2 - q0))), static_cast<float>(q0)};
  const double z0 = w[0].z, z1 = w[1].z, z2 = w[2].z;
  const double dzdx = std::fma(l1a, z1 - z0, l2a * (z2 - z0)), dzdy = std::fma(l1b, z1 - z0, l2b * (z2 - z0));
  double biasedZ0 = z0;
  if (const DepthBiasState& bias = draw.state->depthBias; bias.enable) {
    const double r = minimumResolvableDifference(draw, std::max({std::fabs(z0), std::fabs(z1), std::fabs(z2)}));
    biasedZ0 += depthBiasOffset(bias, dzdx, dzdy, r);
  }
  out.depth = {static_cast<float>(dzdx), static_cast<float>(dzdy), static_cast<float>(biasedZ0)};
  out.viewport = vp.index;
  writeAttributes(draw, v[0].varyings, v[1].varyings, v[2].varyings, flatSource, attributeStorage);
  return SetupResult::Rasterize;
}

SetupResult setupLine(const SetupVertex (&v)[2], const float* flatSource, const DrawContext& draw,
                      const ViewportTransform& vp, std::uint32_t primitiveId, float* attributeStorage,
                      RasterPrimitive& out) {
  const WindowVertex w[2] = {toWindow(v[0].position, vp), toWindow(v[1].position, vp)};
  if (w[0].x == w[1].x && w[0].y == w[1].y) return SetupResult::Culled;
  out.kind = PrimitiveKind::Line;
  out.frontFacing = true;
  out.primitiveId = primitiveId;
  out.draw = &draw;
  const double x0 = static_cast<double>(w[0].x) / kSubpixelScale, y0 = static_cast<double>(w[0].y) / kSubpixelScale;
  const double x1 = static_cast<double>(w[1].x) / kSubpixelScale, y1 = static_cast<double>(w[1].y) / kSubpixelScale;
  out.lineEnds[0] = static_cast<float>(x0);
  out.lineEnds[1] = static_cast<float>(y0);
  out.lineEnds[2] = static_cast<float>(x1);
  out.lineEnds[3] = static_cast<float>(y1);
  setBounds(out, static_cast<std::int32_t>(std::floor(std::min(x0, x1))),
            static_cast<std::int32_t>(std::floor(std::max(x0, x1))),
            static_cast<std::int32_t>(std::floor(std::min(y0, y1))),
            static_cast<std::int32_t>(std::floor(std::max(y0, y1))), vp);
  if (out.minX > out.maxX || out.minY > out.maxY) return SetupResult::Culled;
  setupLineInterpolation(w[0], w[1], vp, attributeStorage, out);
  writeAttributes(draw, v[0].varyings, v[1].varyings, nullptr, flatSource, attributeStorage);
  return SetupResult::Rasterize;
}

int setupWideLine(const SetupVertex (&v)[2], const float* flatSource, const DrawContext& draw,
                  const ViewportTransform& vp, float width, std::uint32_t primitiveId, float* attributeStorage,
                  RasterPrimitive* const (&out)[2]) {
  const WindowVertex w[2] = {toWindow(v[0].position, vp), toWindow(v[1].position, vp)};
  const std::int64_t dx = w[1].x - w[0].x, dy = w[1].y - w[0].y;
  if (dx == 0 && dy == 0) return 0;
  // The major axis is x unless y has the strictly greater extent; the ends lie along the
  // other axis. Width <= 64 px keeps the corners inside the guard band's bit budget.
  const bool xMajor = std::abs(dx) >= std::abs(dy);
  const std::int64_t half = std::llround(static_cast<double>(width) * 0.5 * kSubpixelScale);
  const std::int64_t ox = xMajor ? 0 : half, oy = xMajor ? half : 0;
  const auto corner = [&](const WindowVertex& e, std::int64_t sign) {
    return WindowVertex{e.x + sign * ox, e.y + sign * oy, e.z, e.invW};
  };
  const WindowVertex c[4] = {corner(w[0], -1), corner(w[1], -1), corner(w[1], 1), corner(w[0], 1)};
  // The diagonal c0-c2 splits the parallelogram; the fill rule covers its samples once.
  const WindowVertex halves[2][3] = {{c[0], c[1], c[2]}, {c[0], c[2], c[3]}};
  int kept = 0;
  for (const auto& t : halves) {
    const std::int64_t area = (t[1].x - t[0].x) * (t[2].y - t[0].y) - (t[2].x - t[0].x) * (t[1].y - t[0].y);
    RasterPrimitive& p = *out[kept];
    if (area == 0 || !setupTriangleCoverage(t, area, vp, draw.state->multisample.rasterizationSamples > 1, p)) continue;
    p.kind = PrimitiveKind::Triangle;
    p.frontFacing = true;
    p.primitiveId = primitiveId;
    p.draw = &draw;
    setupLineInterpolation(w[0], w[1], vp, attributeStorage, p);
    ++kept;
  }
  if (kept > 0) writeAttributes(draw, v[0].varyings, v[1].varyings, nullptr, flatSource, attributeStorage);
  return kept;
}

SetupResult setupPoint(const SetupVertex& v, const float* flatSource, const DrawContext& draw,
                       const ViewportTransform& vp, float pointSize, std::uint32_t primitiveId,
                       float* attributeStorage, RasterPrimitive& out) {
  const WindowVertex w = toWindow(v.position, vp);
  out.kind = PrimitiveKind::Point;
  out.frontFacing = true;
  out.primitiveId = primitiveId;
  out.draw = &draw;
  // The square [x - s/2, x + s/2) x [y - s/2, y + s/2) covers the pixels whose centers it holds.
  const std::int64_t half = std::llround(pointSize * 0.5f * kSubpixelScale);
  std::int32_t x0, x1, y0, y1;
  sampleRange(w.x - half, w.x + half - 1, x0, x1);
  sampleRange(w.y - half, w.y + half - 1, y0, y1);
  setBounds(out, x0, x1, y0, y1, vp);
  if (out.minX > out.maxX || out.minY > out.maxY) return SetupResult::Culled;
  out.refX = static_cast<float>(static_cast<double>(w.x) / kSubpixelScale);
  out.refY = static_cast<float>(static_cast<double>(w.y) / kSubpixelScale);
  storeVaryingPlanes(out, attributeStorage, {}, {}, {}, {});
  out.invW = {0.0f, 0.0f, w.invW};
  out.depth = {0.0f, 0.0f, w.z};
  out.viewport = vp.index;
  writeAttributes(draw, v.varyings, nullptr, nullptr, flatSource, attributeStorage);
  return SetupResult::Rasterize;
}

PolygonFacing polygonFacing(const vec4* clipPositions, int count, const ViewportTransform& vp, CullMode cull,
                            FrontFace frontFace) {
  // Twice the signed area by the shoelace formula (for a triangle, setupTriangle's area);
  // |x|, |y| < 2^23 keep each product below 2^46.
  std::int64_t area = 0;
  WindowVertex first = toWindow(clipPositions[0], vp), previous = first;
  for (int i = 1; i <= count; ++i) {
    const WindowVertex current = i < count ? toWindow(clipPositions[i], vp) : first;
    area += previous.x * current.y - current.x * previous.y;
    previous = current;
  }
  if (area == 0) return PolygonFacing::Culled;
  const bool counterClockwise = area < 0;  // y down: a positive area is clockwise on screen
  const bool front = counterClockwise == (frontFace == FrontFace::CounterClockwise);
  if ((cull == CullMode::Back && !front) || (cull == CullMode::Front && front)) return PolygonFacing::Culled;
  return front ? PolygonFacing::Front : PolygonFacing::Back;
}

}  // namespace softgpu::detail

// Batched triangle setup (see triangle_batch_setup.hpp).
#include "triangle_batch_setup.hpp"

#include "softgpu/math/lanes.hpp"

namespace softgpu::detail {

namespace {

using Doubles = stdx::fixed_size_simd<double, kTriangleBatch>;
using DoubleMask = Doubles::mask_type;

/// The fewest triangles of a batch whose bounds fit their quad window for setup to test it.
constexpr int kMinWindowLanes = kTriangleBatch / 2;

Doubles load(const double* values) { return Doubles(values, stdx::element_aligned); }

void store(const Doubles& v, float* out) {
  stdx::static_simd_cast<stdx::fixed_size_simd<float, kTriangleBatch>>(v).copy_to(out, stdx::element_aligned);
}

void store(const Doubles& v, std::int32_t* out) {
  stdx::static_simd_cast<stdx::fixed_size_simd<std::int32_t, kTriangleBatch>>(v).copy_to(out, stdx::element_aligned);
}

void store(const Doubles& v, std::int64_t* out) {
  stdx::static_simd_cast<stdx::fixed_size_simd<std::int64_t, kTriangleBatch>>(v).copy_to(out, stdx::element_aligned);
}

void store(const DoubleMask& m, bool* out) { m.copy_to(out, stdx::element_aligned); }

/// The covered pixels (as QuadWindowLanes, in doubles) of the triangles among `candidates` whose
/// bounds fit their quad window, which `fits` returns; 0 for the others. The edge values are
/// integers below 2^53 (see kBatchSetupReach), exact in doubles, so the coverage is the
/// backend's integer test's.
// Inlined and unrolled, so that the lanes stay in registers and each pixel's bit is a constant.
[[gnu::always_inline]] inline Doubles quadWindowLanes(const Doubles (&edgeA)[3], const Doubles (&edgeB)[3],
                                                      const Doubles (&edgeC)[3], const Doubles& minX,
                                                      const Doubles& minY, const Doubles& maxX, const Doubles& maxY,
                                                      const DoubleMask& candidates, DoubleMask& fits) {
  Doubles lanes(0.0);
  const Doubles x0 = stdx::floor(minX * 0.5) * 2.0, y0 = stdx::floor(minY * 0.5) * 2.0;
  fits = candidates && maxX - x0 < 4.0 && maxY - y0 < 4.0;
  // The 16 pixels cost the same for one lane as for eight: a batch where few fit leaves them
  // to the backend (a mesh of larger triangles, as the bunny's, lost 1% to them).
  if (stdx::popcount(fits) < kMinWindowLanes) {
    fits = DoubleMask(false);
    return lanes;
  }
  const Doubles sx = x0 * 256.0 + 128.0, sy = y0 * 256.0 + 128.0;
  Doubles rowValue[3], columnStep[3][4];
  for (int e = 0; e < 3; ++e) {
    rowValue[e] = edgeA[e] * sx + edgeB[e] * sy + edgeC[e];
    for (int c = 0; c < 4; ++c) columnStep[e][c] = edgeA[e] * (256.0 * c);
  }
  DoubleMask inColumn[4];
  for (int c = 0; c < 4; ++c) inColumn[c] = x0 + c >= minX && x0 + c <= maxX;
#pragma GCC unroll 4
  for (int r = 0; r < 4; ++r) {
    const DoubleMask inRow = fits && y0 + r >= minY && y0 + r <= maxY;
#pragma GCC unroll 4
    for (int c = 0; c < 4; ++c) {
      DoubleMask inside = inRow && inColumn[c];
      for (int e = 0; e < 3; ++e) inside = inside && rowValue[e] + columnStep[e][c] >= 0.0;
      stdx::where(inside, lanes) += static_cast<double>(1u << quadWindowLane(c, r));
    }
    for (int e = 0; e < 3; ++e) rowValue[e] += edgeB[e] * 256.0;
  }
  return lanes;
}

}  // namespace

void setupTriangleBatch(const TriangleBatch& batch, const ViewportTransform& vp, CullMode cull, FrontFace frontFace,
                        TriangleBatchSetup& out) {
  const Doubles x[3] = {load(batch.x[0]), load(batch.x[1]), load(batch.x[2])};
  const Doubles y[3] = {load(batch.y[0]), load(batch.y[1]), load(batch.y[2])};
  const Doubles area = (x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0]);
  // In the y-down window a positive area is clockwise as seen on screen.
  const DoubleMask counterClockwise = area < 0.0;
  const DoubleMask front = frontFace == FrontFace::CounterClockwise ? counterClockwise : !counterClockwise;
  DoubleMask kept = area != 0.0;
  if (cull == CullMode::Back) kept = kept && front;
  if (cull == CullMode::Front) kept = kept && !front;

  Doubles orient(1.0);
  stdx::where(area < 0.0, orient) = -1.0;
  Doubles edgeA[3], edgeB[3], edgeC[3];
  for (int i = 0; i < 3; ++i) {
    const int a = (i + 1) % 3, b = (i + 2) % 3;
    edgeA[i] = (y[a] - y[b]) * orient;
    edgeB[i] = (x[b] - x[a]) * orient;
    edgeC[i] = (x[a] * y[b] - y[a] * x[b]) * orient;
    // Top-left rule (y down): a left edge has the interior at +x (A > 0), a top edge is
    // horizontal with the interior below (A == 0, B > 0). Others exclude samples on them.
    const DoubleMask topLeft = edgeA[i] > 0.0 || (edgeA[i] == 0.0 && edgeB[i] > 0.0);
    stdx::where(!topLeft, edgeC[i]) -= 1.0;
  }

  // Pixels whose sample 256 i + 128 lies within the bounds, cut to the viewport's pixels.
  const auto first = [](const Doubles& lo) { return stdx::ceil((lo - 128.0) / 256.0); };
  const auto last = [](const Doubles& hi) { return stdx::floor((hi - 128.0) / 256.0); };
  const Doubles minX = stdx::max(first(stdx::min(stdx::min(x[0], x[1]), x[2])), Doubles(vp.x0));
  const Doubles maxX = stdx::min(last(stdx::max(stdx::max(x[0], x[1]), x[2])), Doubles(vp.x1 - 1));
  const Doubles minY = stdx::max(first(stdx::min(stdx::min(y[0], y[1]), y[2])), Doubles(vp.y0));
  const Doubles maxY = stdx::min(last(stdx::max(stdx::max(y[0], y[1]), y[2])), Doubles(vp.y1 - 1));
  kept = kept && minX <= maxX && minY <= maxY;
  DoubleMask windowed;
  const Doubles lanes = quadWindowLanes(edgeA, edgeB, edgeC, minX, minY, maxX, maxY, kept, windowed);
  store(lanes, out.windowLanes);
  // Bounds of at most 2x2 sample points: kept only if one of them is covered, as setupTriangle
  // tests them. The window's lanes tell for those it took; the others (in batches of few
  // small triangles) test their 2x2 sample points here.
  const DoubleMask tiny = maxX - minX < 2.0 && maxY - minY < 2.0;
  DoubleMask covered = windowed && lanes != 0.0;
  const DoubleMask untested = kept && tiny && !windowed;
  if (stdx::any_of(untested)) {
    for (int dy = 0; dy < 2; ++dy)
      for (int dx = 0; dx < 2; ++dx) {
        const Doubles px = minX + dx, py = minY + dy;
        const Doubles sx = px * 256.0 + 128.0, sy = py * 256.0 + 128.0;
        DoubleMask inside = untested && px <= maxX && py <= maxY;
        for (int e = 0; e < 3; ++e) inside = inside && edgeA[e] * sx + edgeB[e] * sy + edgeC[e] >= 0.0;
        covered = covered || inside;
      }
  }
  kept = kept && (!tiny || covered);
  store(kept, out.kept);
  store(front, out.frontFacing);
  for (int i = 0; i < 3; ++i) {
    store(edgeA[i], out.edgeA[i]);
    store(edgeB[i], out.edgeB[i]);
    store(edgeC[i], out.edgeC[i]);
  }
  store(minX, out.minX);
  store(maxX, out.maxX);
  store(minY, out.minY);
  store(maxY, out.maxY);

  // Screen-linear barycentrics lambda_i = E_i(p) / area, planes in pixels relative to vertex 0.
  const Doubles inv = 256.0 / area;
  const Doubles l1a = (y[2] - y[0]) * inv, l1b = (x[0] - x[2]) * inv;
  const Doubles l2a = (y[0] - y[1]) * inv, l2b = (x[1] - x[0]) * inv;
  store(x[0] / 256.0, out.refX);
  store(y[0] / 256.0, out.refY);
  store(l1a, out.linear[0]);
  store(l1b, out.linear[1]);
  store(l2a, out.linear[2]);
  store(l2b, out.linear[3]);
  const Doubles q0 = load(batch.invW[0]), q1 = load(batch.invW[1]), q2 = load(batch.invW[2]);
  store(l1a * q1, out.persp[0]);
  store(l1b * q1, out.persp[1]);
  store(l2a * q2, out.persp[2]);
  store(l2b * q2, out.persp[3]);
  // Fused as setupTriangle fuses them.
  store(stdx::fma(l1a, q1 - q0, l2a * (q2 - q0)), out.invW[0]);
  store(stdx::fma(l1b, q1 - q0, l2b * (q2 - q0)), out.invW[1]);
  store(q0, out.invW[2]);
  const Doubles z0 = load(batch.z[0]), z1 = load(batch.z[1]), z2 = load(batch.z[2]);
  store(stdx::fma(l1a, z1 - z0, l2a * (z2 - z0)), out.depth[0]);
  store(stdx::fma(l1b, z1 - z0, l2b * (z2 - z0)), out.depth[1]);
  store(z0, out.depth[2]);
}

}  // namespace softgpu::detail

// Primitive assembly: which vertices of a draw form each primitive, per topology, in the
// vertex order of Vulkan 21.1 ("Primitive Topologies"), whose first vertex is the
// provoking one; and the runs a vertex sequence splits into at primitive-restart indices.
#pragma once

#include <cstdint>

#include "softgpu/pipeline_state.hpp"

namespace softgpu::detail {

/// Vertices per primitive of a topology.
constexpr int verticesPerPrimitive(Topology t) {
  switch (t) {
    case Topology::PointList: return 1;
    case Topology::LineList:
    case Topology::LineStrip: return 2;
    default: return 3;
  }
}

/// Number of primitives `count` vertices make.
std::uint32_t primitiveCount(Topology t, std::uint32_t count);

/// Calls visit(primitiveId, v0, v1, v2) for primitive i; v are positions in the draw's
/// vertex sequence (unused ones are 0).
template <class Visit> void visitPrimitive(Topology t, std::uint32_t i, Visit&& visit) {
  switch (t) {
    case Topology::PointList: visit(i, i, 0u, 0u); break;
    case Topology::LineList: visit(i, 2 * i, 2 * i + 1, 0u); break;
    case Topology::LineStrip: visit(i, i, i + 1, 0u); break;
    case Topology::TriangleList: visit(i, 3 * i, 3 * i + 1, 3 * i + 2); break;
    // Odd strip triangles swap their first two successors to keep a consistent winding.
    case Topology::TriangleStrip: visit(i, i, i + 1 + (i & 1), i + 2 - (i & 1)); break;
    case Topology::TriangleFan: visit(i, i + 1, i + 2, 0u); break;
  }
}

/// A run of the vertex sequence that assembles on its own: the whole draw, or with
/// primitive restart the vertices between two restart indices. Runs are kept with a
/// sentinel after the last, whose firstPrimitive is the draw's primitive count, so run r
/// holds primitives [runs[r].firstPrimitive, runs[r + 1].firstPrimitive).
struct PrimitiveRun {
  std::uint32_t firstPosition = 0;   ///< of its first vertex, in the draw's vertex sequence
  std::uint32_t firstPrimitive = 0;  ///< primitives of the runs before it: its first's ID
};

/// Splits a sequence of `count` positions at those where isRestart(position) holds, into
/// runs of `t` (a strip or fan topology) that make at least one primitive. `runs` must hold
/// count / 2 + 2 entries; returns the number of runs (the sentinel follows them).
template <class IsRestart>
std::uint32_t findRestartRuns(Topology t, std::uint32_t count, IsRestart&& isRestart, PrimitiveRun* runs) {
  std::uint32_t n = 0, primitives = 0, start = 0;
  const auto close = [&](std::uint32_t end) {
    const std::uint32_t made = primitiveCount(t, end - start);
    if (made > 0) {
      runs[n++] = {start, primitives};
      primitives += made;
    }
  };
  for (std::uint32_t i = 0; i < count; ++i) {
    if (isRestart(i)) {
      close(i);
      start = i + 1;
    }
  }
  close(count);
  runs[n] = {count, primitives};
  return n;
}

/// Calls visit(primitiveId, v0, v1, v2) for primitives [begin, end) of the runs (see
/// visitPrimitive; IDs count primitives across runs, as Vulkan's PrimitiveId does).
template <class Visit>
void visitRuns(Topology t, const PrimitiveRun* runs, std::uint32_t runCount, std::uint32_t begin, std::uint32_t end,
               Visit&& visit) {
  if (begin >= end) return;
  // The last run starting at or before `begin`, by binary search.
  std::uint32_t lo = 0, hi = runCount;
  while (hi - lo > 1) {
    const std::uint32_t mid = (lo + hi) / 2;
    (runs[mid].firstPrimitive <= begin ? lo : hi) = mid;
  }
  for (std::uint32_t r = lo, i = begin; i < end; ++i) {
    while (runs[r + 1].firstPrimitive <= i) ++r;
    const std::uint32_t base = runs[r].firstPosition;
    visitPrimitive(t, i - runs[r].firstPrimitive, [&](std::uint32_t, std::uint32_t i0, std::uint32_t i1, std::uint32_t i2) {
      visit(i, base + i0, base + i1, base + i2);
    });
  }
}

}  // namespace softgpu::detail

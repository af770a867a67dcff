// The post-transform vertex cache (see vertex_collection.hpp).
#include "vertex_collection.hpp"

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <utility>

namespace softgpu::detail {

std::optional<std::uint32_t> restartIndexOf(const DrawInput& in) {
  if (!in.params.indexed || !in.draw->state->primitiveRestartEnable) return std::nullopt;
  return in.indices.type == IndexType::U16 ? 0xFFFFu : 0xFFFFFFFFu;
}

namespace {

/// Index positions (and entries of a range table) per task of the parallel collection.
constexpr std::uint32_t kIndicesPerTask = 1u << 16;

/// The bytes of per-worker mark tables a draw may take; past them the workers mark one table.
constexpr std::uint64_t kPerWorkerMarkBytes = std::uint64_t{64} << 20;

/// Whether the distinct vertices of an index range are found by a dense table over it.
bool denseIndexRange(std::uint64_t range, std::uint32_t count) {
  return range <= std::max<std::uint64_t>(4ull * count, 1u << 16);
}

/// [begin, end) of task `task` over `size` items, kIndicesPerTask each.
std::pair<std::uint64_t, std::uint64_t> taskItems(int task, std::uint64_t size) {
  const std::uint64_t begin = std::uint64_t(task) * kIndicesPerTask;
  return {begin, std::min<std::uint64_t>(size, begin + kIndicesPerTask)};
}

int taskCount(std::uint64_t size) { return static_cast<int>((size + kIndicesPerTask - 1) / kIndicesPerTask); }

/// The cache of an indexed draw without primitive restart whose indices all lie in the
/// buffer, in parallel, reading the indices where they are: their range [lo, hi] first, then
/// the vertices used marked in a byte table per worker (no two cores store into one line),
/// then per block of the range the marks merged and counted and the used vertices given slots
/// in increasing vertex order (each vertex is shaded alone, so the order changes no result,
/// and it is the same for any thread count). The positions then find their slots through
/// their indices, with no array per position written and read back. Returns false, having
/// done nothing to `s`, when the range is too sparse for a table.
template <class IndexT>
bool collectThroughIndices(const DrawInput& in, FrameArena& arena, ThreadPool& pool, VertexSlots& s) {
  const command::Draw& d = in.params;
  const std::byte* indices = in.indices.data + std::size_t(d.first) * sizeof(IndexT);
  const std::uint32_t offset = static_cast<std::uint32_t>(d.vertexOffset);
  const int tasks = taskCount(d.count);
  std::uint32_t* taskLo = arena.allocate<std::uint32_t>(tasks);
  std::uint32_t* taskHi = arena.allocate<std::uint32_t>(tasks);
  // The loops below keep what they read in locals: their byte stores may alias anything
  // reached through a reference, which g++ would otherwise load again at every store.
  const auto taskIndices = [&](int task) {
    const auto [begin, end] = taskItems(task, d.count);
    return std::pair{indices + begin * sizeof(IndexT), indices + end * sizeof(IndexT)};
  };
  pool.parallelFor(tasks, [&, offset](int task, int) {
    const auto [first, last] = taskIndices(task);
    std::uint32_t lo = UINT32_MAX, hi = 0;
    for (const std::byte* at = first; at != last; at += sizeof(IndexT)) {
      const std::uint32_t v = loadIndex<IndexT>(at) + offset;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
    taskLo[task] = lo;
    taskHi[task] = hi;
  });
  const std::uint32_t lo = *std::min_element(taskLo, taskLo + tasks), hi = *std::max_element(taskHi, taskHi + tasks);
  const std::uint64_t range = std::uint64_t(hi) - lo + 1;
  if (!denseIndexRange(range, d.count)) return false;

  const int workers = pool.size();
  const int tables = std::uint64_t(workers) * range <= kPerWorkerMarkBytes ? workers : 1;
  std::uint8_t* marks = arena.allocate<std::uint8_t>(tables * range);
  const int rangeTasks = taskCount(range);
  pool.parallelFor(rangeTasks, [&](int task, int) {
    const auto [begin, end] = taskItems(task, range);
    for (int t = 0; t < tables; ++t) std::fill(marks + t * range + begin, marks + t * range + end, std::uint8_t{0});
  });
  const std::uint32_t offsetBelowLo = offset - lo;  // index + this = vertex - lo
  pool.parallelFor(tasks, [&, offsetBelowLo](int task, int worker) {
    const auto [first, last] = taskIndices(task);
    std::uint8_t* const table = marks + (tables > 1 ? worker * range : 0);
    // Atomic stores of the same value where the workers share one table (plain stores on x86).
    for (const std::byte* at = first; at != last; at += sizeof(IndexT))
      std::atomic_ref<std::uint8_t>(table[loadIndex<IndexT>(at) + offsetBelowLo]).store(1, std::memory_order_relaxed);
  });
  std::uint32_t* firstSlot = arena.allocate<std::uint32_t>(rangeTasks + 1);
  pool.parallelFor(rangeTasks, [&, marks](int task, int) {
    const auto [begin, end] = taskItems(task, range);
    for (int t = 1; t < tables; ++t) {
      const std::uint8_t* const other = marks + t * range;
      for (std::uint64_t k = begin; k < end; ++k) marks[k] |= other[k];
    }
    std::uint32_t used = 0;
    for (std::uint64_t k = begin; k < end; ++k) used += marks[k];
    firstSlot[task + 1] = used;
  });
  firstSlot[0] = 0;
  for (int t = 0; t < rangeTasks; ++t) firstSlot[t + 1] += firstSlot[t];
  s.uniqueCount = firstSlot[rangeTasks];
  // Where every vertex of the range is used (a mesh's draw, as a rule) the slot is v - lo.
  std::uint32_t* slotOfVertex = s.uniqueCount == range ? nullptr : arena.allocate<std::uint32_t>(range);
  pool.parallelFor(rangeTasks, [&, lo, slotOfVertex, unique = s.unique](int task, int) {
    const auto [begin, end] = taskItems(task, range);
    const std::uint8_t* const used = marks;
    std::uint32_t slot = firstSlot[task];
    for (std::uint64_t k = begin; k < end; ++k) {
      if (used[k] == 0) continue;
      unique[slot] = static_cast<std::uint32_t>(lo + k);
      if (slotOfVertex) slotOfVertex[k] = slot;
      ++slot;
    }
  });
  s.lookup = sizeof(IndexT) == 2 ? VertexSlots::Lookup::Index16 : VertexSlots::Lookup::Index32;
  s.indices = indices;
  s.vertexOffset = offset;
  s.lo = lo;
  s.slotOfVertex = slotOfVertex;
  return true;
}

/// The cache of any indexed draw, on the calling thread: restart positions assemble nothing
/// and are neither shaded nor given a slot; slots in first-use order through a table over the
/// index range, or for sparse indices by sorting the distinct ones and a binary search.
void collectPerPosition(const DrawInput& in, std::optional<std::uint32_t> restartIndex, FrameArena& arena,
                        VertexSlots& s) {
  const command::Draw& d = in.params;
  std::uint32_t* slotOf = arena.allocate<std::uint32_t>(d.count);
  std::uint32_t* vertexOf = arena.allocate<std::uint32_t>(d.count);
  // The positions that are not restarts (`used` of them, in order).
  std::uint32_t* usedPositions = nullptr;
  std::uint32_t used = d.count;
  if (restartIndex) {
    usedPositions = arena.allocate<std::uint32_t>(d.count);
    used = 0;
  }
  std::uint32_t lo = UINT32_MAX, hi = 0;
  for (std::uint32_t i = 0; i < d.count; ++i) {
    const std::uint32_t index = readIndex(in.indices, std::uint64_t(d.first) + i);
    vertexOf[i] = static_cast<std::uint32_t>(index + d.vertexOffset);
    if (restartIndex) {
      slotOf[i] = UINT32_MAX;
      if (index == *restartIndex) continue;
      usedPositions[used++] = i;
    }
    lo = std::min(lo, vertexOf[i]);
    hi = std::max(hi, vertexOf[i]);
  }
  s.lookup = VertexSlots::Lookup::PerPosition;
  s.slotOf = slotOf;
  const auto position = [&](std::uint32_t k) { return usedPositions ? usedPositions[k] : k; };
  const std::uint64_t range = used ? std::uint64_t(hi) - lo + 1 : 0;
  if (denseIndexRange(range, d.count)) {
    std::uint32_t* slotOfVertex = arena.allocate<std::uint32_t>(range);
    std::fill(slotOfVertex, slotOfVertex + range, UINT32_MAX);
    for (std::uint32_t k = 0; k < used; ++k) {
      const std::uint32_t i = position(k);
      std::uint32_t& slot = slotOfVertex[vertexOf[i] - lo];
      if (slot == UINT32_MAX) {
        slot = s.uniqueCount;
        s.unique[s.uniqueCount++] = vertexOf[i];
      }
      slotOf[i] = slot;
    }
    return;
  }
  for (std::uint32_t k = 0; k < used; ++k) s.unique[k] = vertexOf[position(k)];
  std::sort(s.unique, s.unique + used);
  s.uniqueCount = static_cast<std::uint32_t>(std::unique(s.unique, s.unique + used) - s.unique);
  for (std::uint32_t k = 0; k < used; ++k) {
    const std::uint32_t i = position(k);
    slotOf[i] = static_cast<std::uint32_t>(std::lower_bound(s.unique, s.unique + s.uniqueCount, vertexOf[i]) - s.unique);
  }
}

}  // namespace

VertexSlots collectVertices(const DrawInput& in, std::optional<std::uint32_t> restartIndex, FrameArena& arena,
                            ThreadPool& pool) {
  const command::Draw& d = in.params;
  VertexSlots s;
  s.unique = arena.allocate<std::uint32_t>(d.count);
  if (std::getenv("PAD")) arena.allocate<std::uint32_t>(std::size_t(d.count) * std::atoi(std::getenv("PAD")));
  if (!d.indexed) {
    for (std::uint32_t i = 0; i < d.count; ++i) s.unique[i] = d.first + i;
    s.uniqueCount = d.count;
    return s;
  }
  const std::size_t indexBytes = in.indices.type == IndexType::U16 ? 2 : 4;
  const bool inBuffer = (std::uint64_t(d.first) + d.count) * indexBytes <= in.indices.size;
  if (!restartIndex && inBuffer) {
    const bool collected = indexBytes == 2 ? collectThroughIndices<std::uint16_t>(in, arena, pool, s)
                                           : collectThroughIndices<std::uint32_t>(in, arena, pool, s);
    if (collected) return s;
  }
  collectPerPosition(in, restartIndex, arena, s);
  return s;
}

}  // namespace softgpu::detail

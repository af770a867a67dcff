// The post-transform vertex cache of a draw: the distinct vertices its sequence references,
// each shaded once, and for each sequence position the slot of its shaded vertex.
#pragma once

#include <cstdint>
#include <cstring>
#include <optional>

#include "draw_frontend.hpp"

namespace softgpu::detail {

/// The index (16 or 32 bits) stored at `at`, which need not be aligned.
template <class IndexT> IndexT loadIndex(const std::byte* at) {
  IndexT index;
  std::memcpy(&index, at, sizeof index);
  return index;
}

/// Index `position` of the bound index buffer; robust: a read past the buffer gives index 0.
inline std::uint32_t readIndex(const IndexSource& src, std::uint64_t position) {
  const std::size_t size = src.type == IndexType::U16 ? 2 : 4;
  const std::uint64_t offset = position * size;
  if (offset + size > src.size) return 0;
  return size == 2 ? loadIndex<std::uint16_t>(src.data + offset) : loadIndex<std::uint32_t>(src.data + offset);
}

/// The restart index of a draw (Vulkan 21.1: all ones for the index type), when primitive
/// restart applies to it: an indexed draw of a strip or fan with primitiveRestartEnable.
std::optional<std::uint32_t> restartIndexOf(const DrawInput& in);

struct VertexSlots {
  /// How a sequence position finds its slot.
  enum class Lookup {
    Position,     ///< a non-indexed draw: the slot is the position
    PerPosition,  ///< slotOf[position] (UINT32_MAX at a restart position)
    Index16,      ///< through the draw's 16-bit indices (see slotOfVertex)
    Index32,      ///< through its 32-bit indices
  };
  std::uint32_t* unique = nullptr;  ///< vertex indices to shade, one a slot
  std::uint32_t uniqueCount = 0;
  Lookup lookup = Lookup::Position;
  const std::uint32_t* slotOf = nullptr;
  // Index16 and Index32: the draw's indices (from its first one, all inside the buffer), and
  // vertex v's slot slotOfVertex[v - lo], or v - lo where the draw uses every vertex of its
  // index range (slotOfVertex null).
  const std::byte* indices = nullptr;
  std::uint32_t vertexOffset = 0;  ///< the draw's, as added in unsigned arithmetic
  std::uint32_t lo = 0;
  const std::uint32_t* slotOfVertex = nullptr;
};

/// Finds the distinct vertices of a draw (its restart index, if any, excluded) and how its
/// positions find them, in the arena; the common indexed draw in parallel on the pool.
VertexSlots collectVertices(const DrawInput& in, std::optional<std::uint32_t> restartIndex, FrameArena& arena,
                            ThreadPool& pool);

/// The slot lookups, one type each, so that a loop over a draw's primitives is compiled for
/// the draw's kind of lookup instead of choosing per vertex.
struct SlotIsPosition {
  std::uint32_t operator()(std::uint32_t position) const { return position; }
};
struct SlotPerPosition {
  const std::uint32_t* slotOf;
  std::uint32_t operator()(std::uint32_t position) const { return slotOf[position]; }
};
template <class IndexT, bool kTable>
struct SlotThroughIndex {
  const std::byte* indices;
  std::uint32_t offsetBelowLo;  ///< vertexOffset - lo: index + this = vertex - lo
  const std::uint32_t* slotOfVertex;
  std::uint32_t operator()(std::uint32_t position) const {
    const std::uint32_t entry = loadIndex<IndexT>(indices + std::size_t(position) * sizeof(IndexT)) + offsetBelowLo;
    if constexpr (kTable) return slotOfVertex[entry];
    return entry;
  }
};

/// Calls body(lookup) with the lookup of `slots`, a callable from position to slot.
template <class Body>
void withSlotLookup(const VertexSlots& slots, Body&& body) {
  using L = VertexSlots::Lookup;
  const std::uint32_t offsetBelowLo = slots.vertexOffset - slots.lo;
  const auto throughIndex = [&]<class IndexT>() {
    if (slots.slotOfVertex)
      body(SlotThroughIndex<IndexT, true>{slots.indices, offsetBelowLo, slots.slotOfVertex});
    else
      body(SlotThroughIndex<IndexT, false>{slots.indices, offsetBelowLo, nullptr});
  };
  switch (slots.lookup) {
    case L::Position: body(SlotIsPosition{}); break;
    case L::PerPosition: body(SlotPerPosition{slots.slotOf}); break;
    case L::Index16: throughIndex.template operator()<std::uint16_t>(); break;
    case L::Index32: throughIndex.template operator()<std::uint32_t>(); break;
  }
}

}  // namespace softgpu::detail

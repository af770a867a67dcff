// Primitive counts per topology.
#include "primitive_assembly.hpp"

namespace softgpu::detail {

std::uint32_t primitiveCount(Topology t, std::uint32_t count) {
  switch (t) {
    case Topology::PointList: return count;
    case Topology::LineList: return count / 2;
    case Topology::LineStrip: return count >= 2 ? count - 1 : 0;
    case Topology::TriangleList: return count / 3;
    case Topology::TriangleStrip:
    case Topology::TriangleFan: return count >= 3 ? count - 2 : 0;
  }
  return 0;
}

}  // namespace softgpu::detail

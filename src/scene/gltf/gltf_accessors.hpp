// glTF accessors (glTF 2.0 section 3.6.2) read into plain arrays: every component type, the
// `normalized` conversions of section 3.11, byte strides, matrix column padding, sparse
// substitution and accessors without a buffer view (zeros). Every range is checked against
// the buffer it reads, so no count in the file reads or allocates beyond what the file holds.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "gltf_context.hpp"

namespace softgpu::scene::gltf {

/// Components per element of a TINYGLTF_TYPE_* (SCALAR 1 ... MAT4 16), 0 for an unknown type.
int componentCount(int type);
/// "SCALAR", "VEC3", ... for messages.
std::string typeName(int type);

/// The accessor's elements as floats, count * componentCount(type) of them. Integer components
/// become their value, or with `normalized` the spec's c / 255, max(c / 127, -1), ... .
/// `what` names the use in messages ("mesh 0 primitive 1 POSITION").
std::vector<float> readFloats(Context& context, int accessor, const std::string& what);

/// An accessor of unsigned integers (indices, joints): UNSIGNED_BYTE, UNSIGNED_SHORT or
/// UNSIGNED_INT components, not normalized; anything else is a LoadError.
std::vector<std::uint32_t> readUnsigned(Context& context, int accessor, const std::string& what);

/// The accessor after checking that its type is one of `types` (TINYGLTF_TYPE_*).
const tinygltf::Accessor& accessorOfType(const Context& context, int accessor, std::initializer_list<int> types,
                                         const std::string& what);

}  // namespace softgpu::scene::gltf

// Tangent frames for normal mapping, generated from positions, normals and texture
// coordinates when a model has none (glTF asks for MikkTSpace-style tangents then).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "softgpu/math/vec.hpp"
#include "softgpu/pipeline_state.hpp"

namespace softgpu::scene {

/// One tangent per vertex: xyz the unit direction of increasing u on the surface, orthogonal to
/// the vertex normal, and w = +1 or -1 the handedness, so that the bitangent (increasing v) is
/// cross(normal, tangent.xyz) * w, as glTF defines it.
///
/// Per triangle (of a TriangleList, TriangleStrip or TriangleFan, indexed when `indices` is not
/// empty, in Vulkan's vertex orders), the tangent and bitangent are the derivatives dP/du and
/// dP/dv solved from the edges and their uv differences; each is normalized and added to the
/// triangle's three vertices weighted by the corner's angle (as MikkTSpace weighs them). Per
/// vertex the sum is made orthogonal to the normal (Gram-Schmidt) and normalized, and w is the
/// sign of dot(cross(n, t), bitangent sum). Triangles with degenerate uvs (zero uv area) or
/// degenerate positions add nothing; a vertex left without a tangent gets an arbitrary unit
/// vector perpendicular to its normal and w = 1. Indices out of range are skipped.
/// `normals` and `uvs` have one entry per position.
std::vector<vec4> generateTangents(Topology topology, std::span<const vec3> positions,
                                   std::span<const vec3> normals, std::span<const vec2> uvs,
                                   std::span<const std::uint32_t> indices);

}  // namespace softgpu::scene

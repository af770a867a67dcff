// Models that need no file: the Utah teapot, a cube, a UV sphere and a plane.
#pragma once

#include <optional>
#include <span>
#include <string_view>

#include "softgpu/scene/mesh.hpp"

namespace softgpu {

/// Newell's Utah teapot from its 32 bicubic Bezier patches, each patch tessellated into
/// `tessellation` x `tessellation` quads (two triangles each), with analytic normals.
Mesh makeTeapot(int tessellation = 12);
/// A unit cube centered at the origin (side 1), 24 vertices with face normals, CCW outside.
Mesh makeCube();
/// A UV sphere of radius 1 with `slices` around the axis and `stacks` from pole to pole.
Mesh makeUvSphere(int slices = 64, int stacks = 32);
/// A square in the xz plane, side 1, facing +y, split into `subdivisions`^2 quads.
Mesh makePlane(int subdivisions = 1);

/// The names `softgpu render` accepts instead of a file: teapot, cube, sphere, plane.
std::span<const std::string_view> builtinModelNames();
/// The built-in model of that name with its default tessellation, or nullopt.
std::optional<Mesh> makeBuiltinModel(std::string_view name);

}  // namespace softgpu

// Models that need no file: the Utah teapot, a cube, a UV sphere and a plane.
#pragma once

#include <optional>
#include <span>
#include <string_view>

#include "softgpu/scene/mesh.hpp"

namespace softgpu {

/// Newell's Utah teapot from its 32 bicubic Bezier patches, each patch tessellated into
/// `tessellation` x `tessellation` quads (two triangles each), with analytic normals and
/// per-patch texture coordinates. In Newell's units, turned y up: it stands on y = 0, is 3.15
/// high (the lid knob), spans x from -3.0 (handle) to 3.43 (spout tip) and z from -2 to 2.
/// The zero-area triangles at the knob top and bottom center are dropped, so it has
/// 64 n^2 - 8 n triangles for n = tessellation (9120 by default); groups name the parts (rim,
/// body, handle, spout, lid, bottom). Patch seams share exact positions; the surface is open
/// where Newell's is (the lid sits in the rim with a gap; the handle and spout end on the body).
/// Throws ApiError unless 1 <= tessellation <= 256.
Mesh makeTeapot(int tessellation = 12);
/// A unit cube centered at the origin (side 1), 24 vertices with face normals, CCW outside.
Mesh makeCube();
/// A UV sphere of radius 1 around the y axis with `slices` around it and `stacks` from pole to
/// pole: (slices + 1) (stacks + 1) vertices (the seam column is doubled for u), 2 slices
/// (stacks - 1) triangles, normals = positions, v = 1 at the north pole (+y).
/// Throws ApiError unless 3 <= slices <= 4096 and 2 <= stacks <= 4096.
Mesh makeUvSphere(int slices = 64, int stacks = 32);
/// A square in the xz plane, side 1, facing +y, split into `subdivisions`^2 quads; u runs
/// along +x and v along -z. Throws ApiError unless 1 <= subdivisions <= 4096.
Mesh makePlane(int subdivisions = 1);

/// The names `softgpu render` accepts instead of a file: teapot, cube, sphere, plane.
std::span<const std::string_view> builtinModelNames();
/// The built-in model of that name with its default tessellation, or nullopt.
std::optional<Mesh> makeBuiltinModel(std::string_view name);

}  // namespace softgpu

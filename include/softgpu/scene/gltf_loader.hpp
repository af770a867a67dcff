// glTF 2.0 loading (.gltf with external or data: URI buffers and images, and .glb) into a
// scene::Scene, through tinygltf for the JSON and GLB container. Images are decoded by
// softgpu's own image reader (io/image_file.hpp) into Textures with full mip chains.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "softgpu/io/image_file.hpp"
#include "softgpu/scene/load_error.hpp"
#include "softgpu/scene/scene.hpp"

namespace softgpu::scene {

struct GltfLoadOptions {
  /// Limits of each image (ImageLoadOptions::maxBytes); its srgb flag is ignored: base color
  /// and emissive textures are sRGB, every other texture linear, as glTF says.
  ImageLoadOptions image;
  /// Upper bound on the file and on everything decoded from it (vertex arrays, indices,
  /// textures with their mips, animation keys), checked before each allocation, so that no
  /// count in a file can make the loader allocate without bound.
  std::size_t maxBytes = std::size_t{4} << 30;
};

/// The glTF extensions loadGltf understands; a file that requires any other one is refused,
/// one that merely uses another gets a warning and loads without it.
const std::vector<std::string>& supportedGltfExtensions();

/// Loads the file as glTF 2.0: JSON (.gltf) or binary (.glb, recognised by its magic bytes).
///
/// Everything keeps its file order, so indices in the Scene are the file's indices: nodes,
/// meshes and their primitives, materials, cameras, lights (KHR_lights_punctual), skins and
/// animations. Scene::textures holds one entry per (glTF texture, color space) actually used
/// by a material: base color and emissive maps sample an sRGB texture, the others a linear
/// one (an image used both ways gives two). Scene::roots are the default scene's nodes
/// (scene 0 when `scene` is absent; every parentless node when the file has no scenes).
///
/// Primitives: vertex attributes of every component type (normalized or not) are converted to
/// floats; sparse accessors are applied; accessors without a bufferView read as zeros. Modes
/// map to Topology, LINE_LOOP as a LineStrip whose indices return to the first vertex.
/// Triangles without NORMAL get flat normals: the primitive is unwelded into a non-indexed
/// TriangleList (triangle i stays triangle i). Primitives whose material has a normal map but
/// that have no TANGENT get generated tangents (generateTangents). An incomplete last triangle
/// or line is dropped with a warning. Primitive::bounds are those of the positions.
///
/// Throws LoadError (what() starts with the file's path) for a missing or malformed file,
/// malformed JSON, a missing or short buffer, an accessor or buffer view out of range, an
/// index >= the vertex count, a bad reference between parts, a required extension that is not
/// supported, or data beyond options.maxBytes. Warnings (unsupported optional extensions,
/// unsupported attributes, images that could not be read, whose textures are then dropped)
/// go to `warnings`.
Scene loadGltf(const std::filesystem::path& path, const GltfLoadOptions& options, std::vector<std::string>& warnings);
Scene loadGltf(const std::filesystem::path& path, std::vector<std::string>& warnings);
/// As above, with the warnings dropped.
Scene loadGltf(const std::filesystem::path& path);

}  // namespace softgpu::scene

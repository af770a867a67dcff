// Where the subcommands get their mesh from: the MODEL argument names an OBJ file or, when no
// file exists at that path, a built-in model (teapot, cube, sphere, plane), optionally with a
// tessellation. Shared by `softgpu render` and `softgpu export`, so both read MODEL alike.
#pragma once

#include <optional>
#include <string>

#include "softgpu/scene/mesh.hpp"

namespace softgpu::cli {

/// "teapot, cube, sphere, plane": the built-in names for help texts and messages.
std::string builtinNameList();

/// What `--tessellation N` means for a built-in model, and the N it accepts.
struct TessellationRange {
  int lo = 0;
  int hi = 0;
  int defaultValue = 0;
  const char* meaning = "";  ///< e.g. "N x N quads per patch"
};
/// The range for `name`, or nullopt for a model that has no tessellation (the cube, files).
std::optional<TessellationRange> tessellationRange(const std::string& name);

/// True when `model` names an existing file (which then wins over a built-in of that name);
/// throws std::runtime_error when the path cannot even be checked.
bool isModelFile(const std::string& model);

/// The model given on the command line: a file when one exists at that path, else a built-in
/// (empty: the teapot). `tessellation` must lie in tessellationRange(model), which the caller
/// checks so that a bad value is a usage error. Throws LoadError or std::runtime_error.
Mesh loadModel(const std::string& model, std::optional<int> tessellation = std::nullopt);

}  // namespace softgpu::cli

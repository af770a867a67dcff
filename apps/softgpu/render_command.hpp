// `softgpu render`: its options, and the run that turns them into a MeshRenderer frame and
// writes the PNG (and the depth file). It sits on the public API only: scene loading, the
// device and MeshRenderer.
#pragma once

#include <CLI/CLI.hpp>

#include <optional>
#include <string>

#include "cli_parsing.hpp"
#include "softgpu/render/mesh_renderer.hpp"

namespace softgpu::cli {

/// The render command line as parsed. The camera parts are kept apart because each one given
/// overrides only its part of the camera that frames the model, which needs the loaded mesh.
struct RenderOptions {
  std::string model;            ///< OBJ path or built-in name; empty: the built-in teapot
  std::string output;           ///< empty: <model name>.png in the current directory
  std::string depthOut;         ///< empty: no depth file
  MeshRenderSettings settings;  ///< everything but the camera and the size
  std::optional<Size> size;
  std::optional<vec3> eye, target, up;
  std::optional<float> fovYDegrees, zNear, zFar;
  int threads = 0;
  bool hiddenSurfaceRemoval = true;
  int repeat = 0;
  bool stats = false;
};

/// Adds the `render` subcommand to `app`; parsing fills `options`, which must outlive `app`.
CLI::App& addRenderCommand(CLI::App& app, RenderOptions& options);

/// Loads, renders and writes the output files. Returns the exit status (0). Throws
/// CLI::ValidationError for option combinations only the model can judge (e.g. --far <= the
/// near plane), and other exceptions (LoadError, std::runtime_error) for runtime failures;
/// in every failing case no output file has been written.
int runRender(const RenderOptions& options);

}  // namespace softgpu::cli

// `softgpu render`: its options, and the run that turns them into a MeshRenderer frame and
// writes the PNG (and the depth file). It sits on the public API only: scene loading, the
// device and MeshRenderer.
#pragma once

#include <CLI/CLI.hpp>

#include <optional>
#include <string>

#include "cli_parsing.hpp"
#include "frame_sequence.hpp"
#include "softgpu/render/mesh_renderer.hpp"
#include "softgpu/render/scene_renderer.hpp"
#include "texture_source.hpp"

namespace softgpu::cli {

/// The render command line as parsed. The camera parts are kept apart because each one given
/// overrides only its part of the camera that frames the model, which needs the loaded mesh.
struct RenderOptions {
  std::string model;            ///< OBJ path or built-in name; empty: the built-in teapot
  std::string output;           ///< empty: <model name>.png in the current directory
  std::string depthOut;         ///< empty: no depth file
  int pngBits = 8;              ///< bits per channel of a PNG output
  MeshRenderSettings settings;  ///< everything but the camera and the size
  std::optional<Size> size;
  std::optional<vec3> eye, target, up;
  std::optional<float> fovYDegrees, zNear, zFar;
  std::string texture;          ///< --texture: empty = none
  TextureFilterName filter = TextureFilterName::Trilinear;
  AddressMode wrap = AddressMode::Repeat;
  int threads = 0;
  bool hiddenSurfaceRemoval = true;
  int repeat = 0;
  bool stats = false;
  // glTF scenes only (scene_render_command.hpp):
  std::optional<int> camera;            ///< --camera N: the N-th camera node of the walk
  std::optional<float> time;            ///< --time T in seconds
  std::optional<FrameRange> frames;     ///< --frames A-B
  float fps = 24.0f;                    ///< --fps: frame f is at time f / fps
  std::optional<DepthMode> depthMode;   ///< --depth-mode (default reverse)
  /// --shading pbr (true) or another mode (false); unset: pbr for glTF scenes, phong for OBJ.
  std::optional<bool> pbrShading;
  std::string environment;              ///< --env FILE: empty = the built-in sky
  std::optional<float> exposure;        ///< --exposure E (default 1)
  std::optional<render::ToneMapOperator> toneMap;  ///< --tone-map (default neutral)
  // glTF scenes: shadows, fog and motion blur (scene_render_command.cpp).
  std::optional<bool> shadows;          ///< --shadows on|off (default: on with a scene light)
  FogMode fogMode = FogMode::None;      ///< --fog
  std::optional<float> fogStart, fogEnd, fogDensity;
  std::optional<vec3> fogColor;
  std::optional<int> motionBlurSamples;  ///< --motion-blur SAMPLES
  std::optional<double> shutter;         ///< --shutter S
};

/// Adds the `render` subcommand to `app`; parsing fills `options`, which must outlive `app`.
CLI::App& addRenderCommand(CLI::App& app, RenderOptions& options);

/// Loads, renders and writes the output files. Returns the exit status (0). Throws
/// CLI::ValidationError for option combinations only the model can judge (e.g. --far <= the
/// near plane), and other exceptions (LoadError, std::runtime_error) for runtime failures;
/// in every failing case no output file has been written.
int runRender(const RenderOptions& options);

/// The camera that frames `bounds` (frameBounds), with each part the command line gave
/// replaced; throws CLI::ValidationError for planes or directions that cannot work.
Camera resolveCamera(const RenderOptions& options, const Bounds& bounds);
/// Whether MODEL names a glTF scene (.gltf or .glb, any case), rendered by runSceneRender.
bool isSceneModel(const std::string& model);

}  // namespace softgpu::cli

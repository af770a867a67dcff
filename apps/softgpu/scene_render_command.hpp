// `softgpu render SCENE.gltf|SCENE.glb`: the scene options (--camera, --time, --frames, --fps,
// --depth-mode) and the run that loads the scene, poses it at each frame's time, picks the
// camera, renders with SceneRenderer and writes each image atomically.
#pragma once

#include <CLI/CLI.hpp>

#include "render_command.hpp"

namespace softgpu::cli {

/// Adds the scene options to the render subcommand; they fill `options`.
void addSceneOptions(CLI::App& render, RenderOptions& options);

/// Renders the glTF scene options.model names. Returns 0; throws CLI::ValidationError for
/// options the scene rules out (a camera it lacks, OBJ-only options) and LoadError or
/// std::runtime_error for runtime failures. A frame's file is complete before it replaces its
/// target; a failure stops at that frame (earlier frames stay written).
int runSceneRender(const RenderOptions& options);

}  // namespace softgpu::cli

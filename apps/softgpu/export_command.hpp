// `softgpu export`: writes a model (a built-in, or an OBJ file as softgpu loads it) as a
// Wavefront OBJ whose faces are the mesh's triangles in the mesh's order, so that another
// renderer (lpref, on llvmpipe) draws exactly the triangles `softgpu render` draws, and
// triangle i (id i + 1) means the same triangle in both.
#pragma once

#include <CLI/CLI.hpp>

#include <optional>
#include <string>

namespace softgpu::cli {

struct ExportOptions {
  std::string model;              ///< OBJ path or built-in name
  std::string output;             ///< the OBJ file to write
  std::optional<int> tessellation;  ///< for teapot, sphere and plane
};

/// Adds the `export` subcommand to `app`; parsing fills `options`, which must outlive `app`.
CLI::App& addExportCommand(CLI::App& app, ExportOptions& options);

/// Loads the model and writes the OBJ (atomically: on any failure the output file is left as it
/// was). Returns the exit status (0). Throws CLI::ValidationError for a --tessellation the model
/// does not take, other exceptions (LoadError, std::runtime_error) for runtime failures.
int runExport(const ExportOptions& options);

}  // namespace softgpu::cli

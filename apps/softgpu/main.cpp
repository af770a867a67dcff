// The softgpu command-line program: subcommand dispatch, --version, and the one place where
// every exception ends up as a message on stderr and an exit status (2: usage, 1: runtime).
#include <CLI/CLI.hpp>

#include <exception>
#include <iostream>

#include "export_command.hpp"
#include "render_command.hpp"

namespace {

// The project version of the top CMakeLists.txt; keep the two in step.
constexpr const char* kVersion = "softgpu 0.1.0";

constexpr int kRuntimeError = 1;
constexpr int kUsageError = 2;

int runCommandLine(int argc, char** argv) {
  CLI::App app{"softgpu: a software GPU pipeline on the CPU", "softgpu"};
  app.set_version_flag("--version", kVersion);
  softgpu::cli::RenderOptions renderOptions;
  const CLI::App& render = softgpu::cli::addRenderCommand(app, renderOptions);
  softgpu::cli::ExportOptions exportOptions;
  const CLI::App& exportModel = softgpu::cli::addExportCommand(app, exportOptions);
  try {
    app.parse(argc, argv);
    if (render.parsed()) return softgpu::cli::runRender(renderOptions);
    if (exportModel.parsed()) return softgpu::cli::runExport(exportOptions);
  } catch (const CLI::ParseError& e) {
    // CLI11 prints --help and --version (its exit code 0) and formats usage errors, also those
    // runRender and runExport find once the model is known.
    return app.exit(e) == 0 ? 0 : kUsageError;
  }
  // Not CLI11's require_subcommand: with it, an unknown subcommand would be reported as a
  // missing one instead of by its name.
  std::cerr << "softgpu: a subcommand is required\n" << app.help();
  return kUsageError;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return runCommandLine(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "softgpu: error: " << e.what() << '\n';
    return kRuntimeError;
  } catch (...) {
    std::cerr << "softgpu: error: unknown exception\n";
    return kRuntimeError;
  }
}

// MODEL -> Mesh: an OBJ file through loadObj, or a built-in generator with its tessellation.
#include "model_source.hpp"

#include <filesystem>
#include <iostream>
#include <stdexcept>
#include <system_error>
#include <utility>

#include "softgpu/scene/builtin_models.hpp"
#include "softgpu/scene/obj_loader.hpp"

namespace softgpu::cli {
namespace {

namespace fs = std::filesystem;

// The defaults are those of the generators (builtin_models.hpp), so a model exported or rendered
// without --tessellation is the same mesh as the built-in name alone gives.
constexpr int kTeapotDefault = 12;
constexpr int kSphereDefaultStacks = 32;  // and twice as many slices: makeUvSphere(64, 32)
constexpr int kPlaneDefault = 1;

}  // namespace

std::string builtinNameList() {
  std::string list;
  for (std::string_view name : builtinModelNames()) {
    if (!list.empty()) list += ", ";
    list += name;
  }
  return list;
}

std::optional<TessellationRange> tessellationRange(const std::string& name) {
  if (name == "teapot") return TessellationRange{1, 256, kTeapotDefault, "N x N quads per Bezier patch"};
  // makeUvSphere allows 3..4096 slices and 2..4096 stacks; slices = 2 N keeps the quads square.
  if (name == "sphere") return TessellationRange{2, 2048, kSphereDefaultStacks, "2N slices and N stacks"};
  if (name == "plane") return TessellationRange{1, 4096, kPlaneDefault, "N x N quads"};
  return std::nullopt;
}

bool isModelFile(const std::string& model) {
  std::error_code error;
  const bool exists = fs::exists(model, error);
  if (error) throw std::runtime_error("cannot read model " + model + ": " + error.message());
  return exists;
}

Mesh loadModel(const std::string& model, std::optional<int> tessellation) {
  if (model.empty()) return makeTeapot(tessellation.value_or(kTeapotDefault));
  if (isModelFile(model)) {
    std::vector<std::string> warnings;
    Mesh mesh = loadObj(model, warnings);
    for (const std::string& warning : warnings) std::cerr << "softgpu: warning: " << warning << '\n';
    return mesh;
  }
  if (tessellation) {
    if (model == "teapot") return makeTeapot(*tessellation);
    if (model == "sphere") return makeUvSphere(2 * *tessellation, *tessellation);
    if (model == "plane") return makePlane(*tessellation);
  }
  if (std::optional<Mesh> mesh = makeBuiltinModel(model)) return *std::move(mesh);
  throw std::runtime_error("cannot load model " + model + ": no such file, and not a built-in model (" +
                           builtinNameList() + ")");
}

}  // namespace softgpu::cli

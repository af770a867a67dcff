// The table of built-in models by name, which `softgpu render` accepts in place of a file.
// Scene layer; the generators live in teapot.cpp and primitives.cpp.
#include "softgpu/scene/builtin_models.hpp"

#include <array>

namespace softgpu {

namespace {

struct BuiltinModel {
  std::string_view name;
  Mesh (*make)();
};

// Default tessellations only: a name picks a model, not its parameters.
constexpr std::array<BuiltinModel, 4> kBuiltinModels{{
    {"teapot", [] { return makeTeapot(); }},
    {"cube", [] { return makeCube(); }},
    {"sphere", [] { return makeUvSphere(); }},
    {"plane", [] { return makePlane(); }},
}};

constexpr std::array<std::string_view, kBuiltinModels.size()> kBuiltinModelNames = [] {
  std::array<std::string_view, kBuiltinModels.size()> names{};
  for (std::size_t i = 0; i < names.size(); ++i) names[i] = kBuiltinModels[i].name;
  return names;
}();

}  // namespace

std::span<const std::string_view> builtinModelNames() { return kBuiltinModelNames; }

std::optional<Mesh> makeBuiltinModel(std::string_view name) {
  for (const BuiltinModel& model : kBuiltinModels)
    if (model.name == name) return model.make();
  return std::nullopt;
}

}  // namespace softgpu

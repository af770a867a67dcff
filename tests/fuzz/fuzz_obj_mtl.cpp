// Fuzzes loadObj with its MTL library: the input is an OBJ text, optionally followed by a line
// "#MTL" and the text of the MTL file "m.mtl" beside it (seeds say `mtllib m.mtl`). Both are
// written to a directory of its own, with a texture file t.png for map_Kd to find. Any input must
// give a Mesh or a LoadError.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#include "softgpu/scene/obj_loader.hpp"

namespace {

std::filesystem::path directory;

void writeFile(const std::filesystem::path& path, std::string_view text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  // The same path in every run (scripts/fuzz.sh gives a fixed TMPDIR): the paths end up in
  // error messages, whose lengths and bytes would otherwise steer the fuzzer differently.
  directory = std::filesystem::temp_directory_path() / "softgpu_fuzz_obj";
  std::filesystem::create_directories(directory);
  writeFile(directory / "t.png", "texture");
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  constexpr std::string_view kSeparator = "\n#MTL\n";
  const std::size_t split = input.find(kSeparator);
  writeFile(directory / "model.obj", input.substr(0, split));
  std::filesystem::remove(directory / "m.mtl");
  if (split != std::string_view::npos) writeFile(directory / "m.mtl", input.substr(split + kSeparator.size()));
  try {
    std::vector<std::string> warnings;
    const softgpu::Mesh mesh = softgpu::loadObj(directory / "model.obj", warnings);
    // What the loader promises: indices and materials in range.
    for (const std::uint32_t index : mesh.indices)
      if (index >= mesh.positions.size()) __builtin_trap();
    for (const std::uint32_t material : mesh.triangleMaterials)
      if (material != softgpu::Mesh::kDefaultMaterial && material >= mesh.materials.size()) __builtin_trap();
    if (!mesh.triangleMaterials.empty() && mesh.triangleMaterials.size() != mesh.triangleCount()) __builtin_trap();
  } catch (const softgpu::LoadError&) {
  }
  return 0;
}

// Fuzzes loadGltf: the input is a .gltf (JSON) or .glb file, written to a directory of its own
// beside a buffer file b.bin and an image t.png that it may reference by URI. Any input must give
// a Scene whose references and indices are in range, or a LoadError; sampling its animations
// must not fault either.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#include "softgpu/scene/animation.hpp"
#include "softgpu/scene/gltf_loader.hpp"

namespace {

std::filesystem::path directory;

void writeFile(const std::filesystem::path& path, std::string_view text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
}

void require(bool condition) {
  if (!condition) __builtin_trap();
}

template <class T> void requireIndex(int index, const std::vector<T>& list, bool allowNone = true) {
  require((allowNone && index == -1) || (index >= 0 && static_cast<std::size_t>(index) < list.size()));
}

void check(const softgpu::scene::Scene& s) {
  using namespace softgpu::scene;
  for (int root : s.roots) requireIndex(root, s.nodes, false);
  for (const Node& n : s.nodes) {
    requireIndex(n.mesh, s.meshes);
    requireIndex(n.camera, s.cameras);
    requireIndex(n.light, s.lights);
    requireIndex(n.skin, s.skins);
    requireIndex(n.parent, s.nodes);
    for (int c : n.children) requireIndex(c, s.nodes, false);
  }
  for (const PbrMaterial& m : s.materials) {
    for (const TextureRef* r : {&m.baseColorTexture, &m.metallicRoughnessTexture, &m.normalTexture,
                                &m.occlusionTexture, &m.emissiveTexture}) {
      requireIndex(r->texture, s.textures);
    }
  }
  for (const SceneTexture& t : s.textures) require(t.image != nullptr);
  for (const SceneMesh& mesh : s.meshes) {
    for (const Primitive& p : mesh.primitives) {
      const std::size_t n = p.positions.size();
      for (std::uint32_t i : p.indices) require(i < n);
      require(p.normals.empty() || p.normals.size() == n);
      require(p.tangents.empty() || p.tangents.size() == n);
      require(p.colors.empty() || p.colors.size() == n);
      require(p.joints.size() == p.weights.size() && (p.joints.empty() || p.joints.size() == n));
      for (const auto& set : p.texcoords) require(set.empty() || set.size() == n);
      require(p.targets.size() == mesh.weights.size());
      requireIndex(p.material, s.materials);
    }
  }
  for (const Skin& skin : s.skins) require(skin.inverseBindMatrices.size() == skin.joints.size());
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  // The same path in every run (scripts/fuzz.sh gives a fixed TMPDIR), as in fuzz_obj_mtl.
  directory = std::filesystem::temp_directory_path() / "softgpu_fuzz_gltf";
  std::filesystem::create_directories(directory);
  writeFile(directory / "b.bin", std::string(64, '\x3f'));
  writeFile(directory / "t.png", "not really a png");
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  writeFile(directory / "model.gltf", std::string_view(reinterpret_cast<const char*>(data), size));
  softgpu::scene::GltfLoadOptions options;
  options.maxBytes = std::size_t{256} << 20;  // well below the fuzzer's RSS limit
  options.image.maxBytes = std::size_t{16} << 20;
  try {
    std::vector<std::string> warnings;
    softgpu::scene::Scene scene = softgpu::scene::loadGltf(directory / "model.gltf", options, warnings);
    check(scene);
    for (const float t : {-1.0f, 0.3f, 1e9f}) softgpu::scene::applyAnimations(scene, t);
  } catch (const softgpu::LoadError&) {
  }
  return 0;
}

// glTF 2.0 file -> scene::Scene (scene/gltf_loader.hpp). tinygltf parses the JSON and the GLB
// container and resolves buffer and image URIs through our file callbacks (bounded reads, no
// shell expansion of paths); our image callback decodes images with softgpu's own reader; the
// parts in src/scene/gltf/ then turn the parsed model into the Scene, checking every reference
// and range on the way.
#include "softgpu/scene/gltf_loader.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <new>
#include <stdexcept>
#include <string_view>

#include "gltf/gltf_animations.hpp"
#include "gltf/gltf_context.hpp"
#include "gltf/gltf_materials.hpp"
#include "gltf/gltf_meshes.hpp"
#include "gltf/gltf_nodes.hpp"
#include "gltf/gltf_textures.hpp"

namespace softgpu::scene {

namespace {

namespace fs = std::filesystem;
using gltf::Context;

// nlohmann's JSON parser recurses when it destroys nested values, so a file of a million '['
// would overflow the stack; no glTF needs deep nesting (the schema's deepest is ~8 levels).
constexpr int kMaxJsonDepth = 512;

bool tooDeep(std::string_view json) {
  int depth = 0;
  bool inString = false;
  for (std::size_t i = 0; i < json.size(); ++i) {
    const char c = json[i];
    if (inString) {
      if (c == '\\') ++i;
      else if (c == '"') inString = false;
    } else if (c == '"') {
      inString = true;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxJsonDepth) return true;
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return false;
}

// Reads a whole file of at most `limit` bytes; the error names the file.
bool readFile(const fs::path& path, std::size_t limit, std::vector<unsigned char>& out, std::string& error) {
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (!fs::exists(status)) return error = "no such file", false;
  if (fs::is_directory(status)) return error = "is a directory", false;
  if (!fs::is_regular_file(status)) return error = "not a regular file", false;
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) return error = "cannot read its size: " + ec.message(), false;
  if (size > limit) {
    return error = "is " + std::to_string(size) + " bytes, more than the limit of " + std::to_string(limit), false;
  }
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (!file) return error = std::string("cannot open: ") + std::strerror(errno), false;
  out.resize(static_cast<std::size_t>(size));
  const std::size_t got = size ? std::fread(out.data(), 1, out.size(), file) : 0;
  const bool failed = got != out.size() || std::ferror(file);
  std::fclose(file);
  if (failed) return error = "read error (or the file changed while it was read)", false;
  return true;
}

// tinygltf's file callbacks, ours so that reads are bounded and paths are taken literally.
bool fileExists(const std::string& path, void*) {
  std::error_code ec;
  return fs::is_regular_file(path, ec);
}
std::string expandFilePath(const std::string& path, void*) { return path; }
bool readWholeFile(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* user) {
  const auto& context = *static_cast<const Context*>(user);
  std::string error;
  if (readFile(path, std::min<std::size_t>(context.options.maxBytes, 0xFFFFFFFFu), *out, error)) return true;
  if (err) *err += path + ": " + error;
  return false;
}
bool writeWholeFile(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
  if (err) *err += "the glTF loader writes no files";
  return false;
}

// tinygltf's image callback: decodes images from URIs (files and data: URIs) with our image
// reader. A failure is a warning; the textures of that image are then left out.
bool loadImage(tinygltf::Image* image, const int index, std::string*, std::string* warn, int, int,
               const unsigned char* bytes, int size, void* user) {
  auto& context = *static_cast<Context*>(user);
  if (image->bufferView >= 0) return true;  // decodeBufferViewImages, after checking the view
  if (index < 0 || size < 0) return true;
  if (context.images.size() <= static_cast<std::size_t>(index)) context.images.resize(index + 1);
  const std::string name = image->uri.empty()
                               ? context.file() + " (image " + std::to_string(index) + ")"
                               : (fs::path(context.file()).parent_path() / image->uri).string();
  try {
    ImageLoadOptions options = context.options.image;
    options.srgb = false;
    Image decoded = decodeImage({reinterpret_cast<const std::byte*>(bytes), static_cast<std::size_t>(size)}, name, options);
    context.charge(decoded.bytes().size(), "image " + std::to_string(index));
    context.images[index] = std::move(decoded);
  } catch (const IoError& e) {
    if (warn) *warn += std::string(e.what()) + "; its textures are left out\n";
  }
  return true;
}

std::string trimmed(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  std::replace(s.begin(), s.end(), '\n', ';');
  return s;
}

// tinygltf's message for a file it refuses, with JSON syntax errors said as such.
std::string describeParseError(const std::string& err) {
  if (err.empty()) return "not a valid glTF file";
  std::string message = trimmed(err);
  const std::string nlohmann = "[json.exception.parse_error.101] ";
  if (const std::size_t at = message.find(nlohmann); at != std::string::npos) {
    return "malformed JSON: " + message.substr(at + nlohmann.size());
  }
  if (message.find("json.exception") != std::string::npos || message.find("JSON") != std::string::npos) {
    return "malformed JSON: " + message;
  }
  return message;
}

void checkExtensions(const Context& context) {
  const auto& supported = supportedGltfExtensions();
  const auto known = [&](const std::string& e) { return std::find(supported.begin(), supported.end(), e) != supported.end(); };
  for (const std::string& e : context.model.extensionsRequired) {
    if (!known(e)) {
      std::string list;
      for (const std::string& s : supported) list += (list.empty() ? "" : ", ") + s;
      context.fail("requires the extension " + e + ", which is not supported (supported: " + list + ")");
    }
  }
  for (const std::string& e : context.model.extensionsUsed) {
    if (!known(e)) context.warn("uses the extension " + e + ", which is not supported; it is ignored");
  }
}

void checkVersion(const Context& context) {
  const auto major = [](const std::string& v) { return v.substr(0, v.find('.')); };
  const tinygltf::Asset& asset = context.model.asset;
  if (!asset.minVersion.empty() && asset.minVersion != "2.0") {
    context.fail("needs glTF " + asset.minVersion + "; only 2.0 is supported");
  }
  if (major(asset.version) != "2") context.fail("is glTF version " + asset.version + "; only 2.x is supported");
}

}  // namespace

const std::vector<std::string>& supportedGltfExtensions() {
  static const std::vector<std::string> extensions = {"KHR_lights_punctual", "KHR_materials_emissive_strength",
                                                      "KHR_mesh_quantization", "KHR_texture_transform"};
  return extensions;
}

Scene loadGltf(const fs::path& path, const GltfLoadOptions& options, std::vector<std::string>& warnings) {
  tinygltf::Model model;
  Context context(model, path.string(), options, warnings);

  std::vector<unsigned char> bytes;
  std::string error;
  if (!readFile(path, std::min<std::size_t>(options.maxBytes, 0xFFFFFFFFu), bytes, error)) context.fail(error);
  if (bytes.empty()) context.fail("empty file");
  context.charge(bytes.size(), "the file");
  const bool binary = bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
  std::string_view json(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  if (binary && bytes.size() >= 20) {
    std::uint32_t jsonLength;
    std::memcpy(&jsonLength, bytes.data() + 12, 4);
    json = json.substr(20, std::min<std::size_t>(jsonLength, bytes.size() - 20));
  }
  if (tooDeep(json)) context.fail("malformed JSON: nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");

  tinygltf::TinyGLTF parser;
  parser.SetFsCallbacks({&fileExists, &expandFilePath, &readWholeFile, &writeWholeFile, &context});
  parser.SetImageLoader(&loadImage, &context);
  std::string err, warn;
  fs::path baseDir = path.parent_path();
  if (baseDir.empty()) baseDir = ".";
  bool ok = false;
  try {
    ok = binary ? parser.LoadBinaryFromMemory(&model, &err, &warn, bytes.data(), static_cast<unsigned>(bytes.size()),
                                              baseDir.string())
                : parser.LoadASCIIFromString(&model, &err, &warn, json.data(), static_cast<unsigned>(json.size()),
                                             baseDir.string());
  } catch (const LoadError&) {
    throw;  // from our callbacks, already naming the file
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {
    // tinygltf indexes some arrays with at() unchecked: a GLB whose buffer list it had not
    // filled threw std::out_of_range (found by fuzz_gltf with a random seed).
    context.fail(std::string("malformed glTF: the parser failed (") + e.what() + ")");
  }
  if (!warn.empty()) {
    std::size_t start = 0;
    while (start < warn.size()) {
      const std::size_t end = std::min(warn.find('\n', start), warn.size());
      if (end > start) context.warn(warn.substr(start, end - start));
      start = end + 1;
    }
  }
  if (!ok) context.fail(describeParseError(err));
  bytes = {};
  for (const tinygltf::Buffer& buffer : model.buffers) context.charge(buffer.data.size(), "the buffers");

  checkVersion(context);
  checkExtensions(context);
  gltf::decodeBufferViewImages(context);

  Scene scene;
  gltf::loadMaterials(context, scene);
  gltf::loadMeshes(context, scene);
  gltf::loadCameras(context, scene);
  gltf::loadLights(context, scene);
  gltf::loadNodes(context, scene);
  gltf::loadSkins(context, scene);
  gltf::loadAnimations(context, scene);
  return scene;
}

Scene loadGltf(const fs::path& path, std::vector<std::string>& warnings) { return loadGltf(path, {}, warnings); }

Scene loadGltf(const fs::path& path) {
  std::vector<std::string> warnings;
  return loadGltf(path, {}, warnings);
}

}  // namespace softgpu::scene

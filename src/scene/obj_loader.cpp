// Wavefront OBJ file -> Mesh, the scene layer's entry point for models on disk. tinyobjloader
// parses the face structure and groups; we split polygons, merge corners and check indices
// so that triangle i here is triangle i (id i + 1) of the reference renderer (lpref).
//
// The `v`, `vn` and `vt` numbers are read by our own scan of the file, for two reasons found in
// Debian's tinyobjloader 2.0.0~rc10: LoadObj loses the fourth `v` value (it swaps the position
// array out before it fills vertex_weights, so the weights come back empty), and its number
// parser is not correctly rounded and reads "nan" / "inf" as 0. We use std::from_chars, which
// gives the same correctly rounded floats as lpref's strtof and keeps NaN and inf.
#include "softgpu/scene/obj_loader.hpp"

#include "softgpu/scene/mtl_loader.hpp"

#include <tiny_obj_loader.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <istream>
#include <limits>
#include <new>
#include <streambuf>
#include <string_view>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "text_tokens.hpp"

namespace softgpu {

namespace {

namespace fs = std::filesystem;

// tinyobjloader stores a face's corner count in an unsigned char.
constexpr std::size_t kMaxFaceCorners = 255;

// Throws LoadError with messages that start with the file's path.
class ErrorReporter {
 public:
  explicit ErrorReporter(const fs::path& path) : prefix_(path.string() + ": ") {}
  [[noreturn]] void fail(const std::string& what) const { throw LoadError(prefix_ + what); }
  [[noreturn]] void failAtLine(std::size_t line, const std::string& what) const {
    fail("line " + std::to_string(line) + ": " + what);
  }

 private:
  std::string prefix_;
};

std::string readWholeFile(const fs::path& path, const ErrorReporter& error) {
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (!fs::exists(status)) error.fail("no such file");
  if (fs::is_directory(status)) error.fail("is a directory, not an OBJ file");
  // Devices and pipes could be endless (/dev/zero); an OBJ is a file.
  if (!fs::is_regular_file(status)) error.fail("not a regular file");

  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (!file) error.fail(std::string("cannot open: ") + std::strerror(errno));
  std::string text;
  const std::uintmax_t size = fs::file_size(path, ec);
  if (!ec) text.reserve(static_cast<std::size_t>(size));
  char chunk[1 << 16];
  std::size_t got = 0;
  while ((got = std::fread(chunk, 1, sizeof chunk, file)) > 0) text.append(chunk, got);
  const bool readFailed = std::ferror(file) != 0;
  const int readErrno = errno;
  std::fclose(file);
  if (readFailed) error.fail(std::string("read error: ") + std::strerror(readErrno));
  return text;
}

// Calls visit(lineNumber, line) for each line, splitting exactly as tinyobjloader does (at
// "\n", "\r\n" and a lone "\r"), so that our line and face counts match its own.
template <class Visit> void forEachLine(std::string_view text, Visit visit) {
  std::size_t lineNumber = 0, start = 0;
  while (start < text.size()) {
    std::size_t end = text.find_first_of("\r\n", start);
    if (end == std::string_view::npos) end = text.size();
    visit(++lineNumber, text.substr(start, end - start));
    start = end + 1;
    if (end < text.size() && text[end] == '\r' && start < text.size() && text[start] == '\n') ++start;
  }
}

using text::isBlank;
using text::splitTokens;

// The whole token must be a number. A value outside float's range becomes +-inf or +-0, as
// strtof (lpref) makes it; from_chars would refuse it.
bool parseFloat(std::string_view token, float& out) {
  if (token.size() > 1 && token[0] == '+' && token[1] != '-') token.remove_prefix(1);
  const char* end = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), end, out);
  if (ec != std::errc::result_out_of_range) return ec == std::errc() && ptr == end;
  long double wide = 0.0L;
  const auto [widePtr, wideEc] = std::from_chars(token.data(), end, wide);
  if (widePtr != end) return false;
  const bool negative = token[0] == '-';
  if (wideEc == std::errc::result_out_of_range) {  // beyond even long double: the exponent's sign tells
    const bool underflow = token.find("e-") != std::string_view::npos || token.find("E-") != std::string_view::npos;
    wide = underflow ? 0.0L : std::numeric_limits<long double>::infinity();
    if (negative) wide = -wide;
  }
  out = static_cast<float>(wide);
  return true;
}

struct VertexData {
  std::vector<vec4> positions;
  std::vector<vec3> normals;
  std::vector<vec2> texcoords;
  std::vector<std::size_t> faceLines;  ///< line number of each `f` line, in order
  /// Where in the text each `vw` line (tinyobjloader's skin weights extension) starts.
  std::vector<std::size_t> skinWeightLines;
  std::size_t firstSkinWeightLine = 0;
  // Materials: `mtllib` lines (line number, arguments), the distinct `usemtl` names, and for
  // each face the index of its name (or Mesh::kDefaultMaterial before any usemtl).
  std::vector<std::pair<std::size_t, std::string>> materialLibraries;
  std::vector<std::string> materialNames;
  std::vector<std::uint32_t> faceMaterialNames;
  /// Filled from faceMaterialNames once the libraries are read: each face's index into Mesh::materials.
  std::vector<std::uint32_t> faceMaterials;
};

std::string trimmed(std::string_view s);

// Reads the numbers of `v`, `vn` and `vt` lines and checks the corner count of `f` lines.
// A line is one of these when, after leading blanks, it starts with the keyword and a blank:
// the test tinyobjloader makes, so our counts and its counts are of the same lines.
VertexData scanVertexData(std::string_view text, const ErrorReporter& error) {
  VertexData data;
  std::uint32_t currentMaterial = Mesh::kDefaultMaterial;
  forEachLine(text, [&](std::size_t lineNumber, std::string_view line) {
    std::size_t i = 0;
    while (i < line.size() && isBlank(line[i])) ++i;
    line.remove_prefix(i);
    auto keyword = [&](std::string_view word) {
      return line.size() > word.size() && line.substr(0, word.size()) == word && isBlank(line[word.size()]);
    };
    auto numbersAfter = [&](std::string_view word, std::size_t required, std::string_view what) {
      const std::vector<std::string_view> tokens = splitTokens(line.substr(word.size()));
      std::vector<float> values;
      for (const std::string_view token : tokens) {
        float value = 0.0f;
        if (!parseFloat(token, value)) break;  // optional trailing values end at the first non-number
        values.push_back(value);
      }
      if (values.size() < required)
        error.failAtLine(lineNumber, "`" + std::string(word) + "` needs " + std::string(what) + ", got \"" +
                                         std::string(line.substr(0, 80)) + "\"");
      return values;
    };
    if (keyword("v")) {
      const std::vector<float> v = numbersAfter("v", 3, "three numbers x y z");
      // x y z w is the OBJ spec; x y z r g b is the vertex-color extension (MeshLab,
      // tinyobjloader), whose fourth number is red, not w.
      const float w = v.size() >= 4 && v.size() != 6 ? v[3] : 1.0f;
      data.positions.emplace_back(v[0], v[1], v[2], w);
    } else if (keyword("vn")) {
      const std::vector<float> n = numbersAfter("vn", 3, "three numbers x y z");
      data.normals.emplace_back(n[0], n[1], n[2]);
    } else if (keyword("vt")) {
      const std::vector<float> t = numbersAfter("vt", 1, "a number u");
      data.texcoords.emplace_back(t[0], t.size() > 1 ? t[1] : 0.0f);  // the spec's default v is 0
    } else if (keyword("f")) {
      const std::size_t corners = splitTokens(line.substr(1)).size();
      if (corners < 3)
        error.failAtLine(lineNumber, "a face needs at least 3 corners, this one has " + std::to_string(corners));
      if (corners > kMaxFaceCorners)
        error.failAtLine(lineNumber, "a face with " + std::to_string(corners) + " corners; at most " +
                                         std::to_string(kMaxFaceCorners) + " are supported (tinyobjloader)");
      data.faceLines.push_back(lineNumber);
      data.faceMaterialNames.push_back(currentMaterial);
    } else if (keyword("vw")) {
      if (data.skinWeightLines.empty()) data.firstSkinWeightLine = lineNumber;
      data.skinWeightLines.push_back(static_cast<std::size_t>(line.data() - text.data()));
    } else if (keyword("mtllib")) {
      data.materialLibraries.emplace_back(lineNumber, trimmed(line.substr(6)));
    } else if (keyword("usemtl") || trimmed(line) == "usemtl") {
      const std::string name = trimmed(line.substr(6));
      if (name.empty()) {
        currentMaterial = Mesh::kDefaultMaterial;
        return;
      }
      const auto known = std::find(data.materialNames.begin(), data.materialNames.end(), name);
      currentMaterial = static_cast<std::uint32_t>(known - data.materialNames.begin());
      if (known == data.materialNames.end()) data.materialNames.push_back(name);
    }
  });
  return data;
}

// A read-only stream over the file text we already hold, so tinyobjloader needs no second copy.
class TextStreambuf : public std::streambuf {
 public:
  explicit TextStreambuf(std::string& text) { setg(text.data(), text.data(), text.data() + text.size()); }
};

std::string trimmed(std::string_view s) { return std::string(text::trimBlanks(s)); }

/// One corner of the file: 0-based indices, -1 for an absent texcoord or normal.
struct CornerKey {
  int position, texcoord, normal;
  bool operator==(const CornerKey&) const = default;
};
struct CornerKeyHash {
  std::size_t operator()(const CornerKey& k) const {
    std::uint64_t h = static_cast<std::uint32_t>(k.position) * 0x9E3779B97F4A7C15ull;
    h ^= static_cast<std::uint32_t>(k.texcoord) * 0xC2B2AE3D27D4EB4Full;
    h ^= static_cast<std::uint32_t>(k.normal) * 0x165667B19E3779F9ull;
    return static_cast<std::size_t>(h ^ (h >> 29));
  }
};

Mesh buildMesh(const VertexData& data, const std::vector<tinyobj::shape_t>& shapes, const ErrorReporter& error) {
  // Pass 1: check every corner, count triangles, and find whether every corner has a texcoord
  // and a normal (only then are they used).
  const int positionCount = static_cast<int>(data.positions.size());
  const int texcoordCount = static_cast<int>(data.texcoords.size());
  const int normalCount = static_cast<int>(data.normals.size());
  bool everyCornerHasTexcoord = true, everyCornerHasNormal = true;
  std::size_t triangleTotal = 0, faceIndex = 0;
  // tinyobjloader has already turned negative (relative) indices into 0-based ones, so a value
  // below 0 reached back before the first element and one >= count was too large in the file.
  auto checkIndex = [&](std::size_t line, int index, int count, const char* kind, const char* keyword) {
    if (index < 0)
      error.failAtLine(line, std::string("a relative ") + kind + " index reaches back before the first `" + keyword +
                                 "` line");
    if (index >= count)
      error.failAtLine(line, std::string(kind) + " index " + std::to_string(static_cast<long long>(index) + 1) +
                                 " is out of range (the file has " + std::to_string(count) + " `" + keyword + "` lines)");
  };
  for (const tinyobj::shape_t& shape : shapes) {
    std::size_t offset = 0;
    for (const unsigned char cornerCount : shape.mesh.num_face_vertices) {
      const std::size_t line = faceIndex < data.faceLines.size() ? data.faceLines[faceIndex] : 0;
      if (offset + cornerCount > shape.mesh.indices.size() || cornerCount < 3)
        error.fail("inconsistent face data from tinyobjloader");
      for (std::size_t c = 0; c < cornerCount; ++c) {
        const tinyobj::index_t& corner = shape.mesh.indices[offset + c];
        checkIndex(line, corner.vertex_index, positionCount, "position", "v");
        // -1 is tinyobjloader's "no vt / no vn" (a relative index landing exactly there reads
        // as absent too: the corner then simply has none).
        if (corner.texcoord_index != -1) checkIndex(line, corner.texcoord_index, texcoordCount, "texcoord", "vt");
        if (corner.normal_index != -1) checkIndex(line, corner.normal_index, normalCount, "normal", "vn");
        everyCornerHasTexcoord &= corner.texcoord_index >= 0;
        everyCornerHasNormal &= corner.normal_index >= 0;
      }
      offset += cornerCount;
      triangleTotal += cornerCount - 2;
      ++faceIndex;
    }
    if (offset != shape.mesh.indices.size()) error.fail("inconsistent face data from tinyobjloader");
  }
  if (faceIndex != data.faceLines.size()) error.fail("inconsistent face count from tinyobjloader");
  if (triangleTotal == 0) error.fail("has no faces (`f` lines), so nothing to draw: is it an OBJ file?");
  if (triangleTotal > std::numeric_limits<std::uint32_t>::max() / 3)
    error.fail("too many triangles (" + std::to_string(triangleTotal) + ") for 32-bit indices");

  // Pass 2: fan-split each polygon (0, i, i+1) in face order, as lpref does, and give every
  // distinct (v, vt, vn) corner one vertex. An unused vt or vn is left out of the key so that it
  // does not split vertices for nothing.
  Mesh mesh;
  mesh.indices.reserve(triangleTotal * 3);
  std::vector<std::uint32_t> positionOfVertex;  // the OBJ position index of each vertex
  std::unordered_map<CornerKey, std::uint32_t, CornerKeyHash> vertexOfCorner;
  auto vertexFor = [&](const tinyobj::index_t& corner) {
    const CornerKey key{corner.vertex_index, everyCornerHasTexcoord ? corner.texcoord_index : -1,
                        everyCornerHasNormal ? corner.normal_index : -1};
    auto [it, inserted] = vertexOfCorner.try_emplace(key, static_cast<std::uint32_t>(mesh.positions.size()));
    if (inserted) {
      mesh.positions.push_back(data.positions[key.position]);
      positionOfVertex.push_back(static_cast<std::uint32_t>(key.position));
      if (everyCornerHasTexcoord) mesh.texcoords.push_back(data.texcoords[key.texcoord]);
      if (everyCornerHasNormal) mesh.normals.push_back(data.normals[key.normal]);
    }
    return it->second;
  };
  const bool anyMaterial = std::any_of(data.faceMaterials.begin(), data.faceMaterials.end(),
                                       [](std::uint32_t m) { return m != Mesh::kDefaultMaterial; });
  if (anyMaterial) mesh.triangleMaterials.reserve(triangleTotal);
  std::size_t face = 0;
  for (const tinyobj::shape_t& shape : shapes) {
    MeshGroup group{trimmed(shape.name), static_cast<std::uint32_t>(mesh.triangleCount()), 0};
    std::size_t offset = 0;
    for (const unsigned char cornerCount : shape.mesh.num_face_vertices) {
      if (anyMaterial) mesh.triangleMaterials.insert(mesh.triangleMaterials.end(), cornerCount - 2u, data.faceMaterials[face]);
      ++face;
      const tinyobj::index_t* corners = &shape.mesh.indices[offset];
      const std::uint32_t first = vertexFor(corners[0]);
      std::uint32_t previous = vertexFor(corners[1]);
      for (std::size_t c = 2; c < cornerCount; ++c) {
        const std::uint32_t current = vertexFor(corners[c]);
        mesh.indices.insert(mesh.indices.end(), {first, previous, current});
        previous = current;
      }
      offset += cornerCount;
    }
    group.triangleCount = static_cast<std::uint32_t>(mesh.triangleCount()) - group.firstTriangle;
    if (group.triangleCount > 0) mesh.groups.push_back(std::move(group));
  }
  // lpref sums face normals per OBJ position, not per (v, vt, vn) corner: do the same, so that
  // a texture seam does not become a shading seam and both renderers shade alike.
  if (everyCornerHasNormal) {
    normalizeNormals(mesh);
  } else {
    computeSmoothNormals(mesh, positionOfVertex);
  }
  return mesh;
}

/// The libraries a `mtllib` line names, relative to the OBJ's directory: several names separated
/// by blanks (the OBJ specification), or one name with blanks in it when that file exists.
std::vector<fs::path> libraryPaths(const fs::path& directory, const std::string& arguments) {
  std::error_code ec;
  if (fs::exists(directory / arguments, ec)) return {directory / arguments};
  std::vector<fs::path> paths;
  for (const std::string_view name : splitTokens(arguments)) paths.push_back(directory / std::string(name));
  return paths;
}

/// Reads the OBJ's material libraries into `materials` and maps each face's usemtl name to its
/// index there (the first material of that name), warning about what is missing.
void resolveMaterials(VertexData& data, const fs::path& objPath, std::vector<Material>& materials,
                      std::vector<std::string>& warnings) {
  std::unordered_set<std::string> readLibraries;
  for (const auto& [line, arguments] : data.materialLibraries) {
    for (const fs::path& library : libraryPaths(objPath.parent_path(), arguments)) {
      if (!readLibraries.insert(library.lexically_normal().string()).second) continue;
      std::error_code ec;
      if (!fs::exists(library, ec)) {
        warnings.push_back(objPath.string() + ": line " + std::to_string(line) + ": the material library " +
                           library.string() + " does not exist; its materials get the default material");
        continue;
      }
      std::vector<Material> more = loadMtl(library, warnings);
      materials.insert(materials.end(), std::make_move_iterator(more.begin()), std::make_move_iterator(more.end()));
    }
  }
  std::unordered_map<std::string, std::uint32_t> indexOfName;
  for (std::size_t i = 0; i < materials.size(); ++i) indexOfName.try_emplace(materials[i].name, static_cast<std::uint32_t>(i));
  std::vector<std::uint32_t> materialOfName(data.materialNames.size(), Mesh::kDefaultMaterial);
  for (std::size_t n = 0; n < data.materialNames.size(); ++n) {
    const auto found = indexOfName.find(data.materialNames[n]);
    if (found != indexOfName.end()) {
      materialOfName[n] = found->second;
    } else {
      warnings.push_back(objPath.string() + ": usemtl " + data.materialNames[n] +
                         ": no such material in the material libraries; its faces get the default material");
    }
  }
  data.faceMaterials.resize(data.faceMaterialNames.size());
  for (std::size_t f = 0; f < data.faceMaterialNames.size(); ++f)
    data.faceMaterials[f] =
        data.faceMaterialNames[f] == Mesh::kDefaultMaterial ? Mesh::kDefaultMaterial : materialOfName[data.faceMaterialNames[f]];
}

Mesh loadObjText(std::string& text, const ErrorReporter& error, const fs::path& path,
                 std::vector<std::string>& warnings) {
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) error.fail("is empty");
  if (const void* nul = std::memchr(text.data(), '\0', text.size()))
    error.fail("binary data (a NUL byte at offset " + std::to_string(static_cast<const char*>(nul) - text.data()) +
               "): not an OBJ text file");
  VertexData data = scanVertexData(text, error);
  std::vector<Material> mtlMaterials;
  resolveMaterials(data, path, mtlMaterials, warnings);

  // Skin weights are not OBJ and softgpu takes none from it; tinyobjloader would convert each
  // joint id to int unchecked (undefined for 1e10, found by fuzz_obj_mtl), so it reads them
  // as comments.
  for (const std::size_t start : data.skinWeightLines) text[start] = '#';
  if (!data.skinWeightLines.empty())
    warnings.push_back(path.string() + ": line " + std::to_string(data.firstSkinWeightLine) + ": " +
                       std::to_string(data.skinWeightLines.size()) +
                       " `vw` lines (skin weights, a tinyobjloader extension) are ignored");

  TextStreambuf buffer(text);
  std::istream stream(&buffer);
  tinyobj::attrib_t attrib;
  std::vector<tinyobj::shape_t> shapes;
  std::vector<tinyobj::material_t> materials;
  std::string warning, parseError;
  // No material reader: `mtllib` and `usemtl` are read by our own scan and loadMtl, which
  // report lines and missing files as we want them. triangulate = false, because
  // tinyobjloader would split quads along their shorter diagonal and change triangle order.
  const bool parsed = tinyobj::LoadObj(&attrib, &shapes, &materials, &warning, &parseError, &stream,
                                       /*readMatFn=*/nullptr, /*triangulate=*/false,
                                       /*default_vcols_fallback=*/false);
  if (!parsed) error.fail(trimmed(parseError.empty() ? std::string("tinyobjloader failed") : parseError));
  // The warnings that matter (short faces, indices out of range) are checked by us with line
  // numbers; the rest (missing materials) do not affect geometry.
  if (attrib.vertices.size() != data.positions.size() * 3 || attrib.normals.size() != data.normals.size() * 3 ||
      attrib.texcoords.size() != data.texcoords.size() * 2)
    error.fail("inconsistent vertex counts from tinyobjloader");
  Mesh mesh = buildMesh(data, shapes, error);
  mesh.materials = std::move(mtlMaterials);
  return mesh;
}

}  // namespace

Mesh loadObj(const std::filesystem::path& path) {
  std::vector<std::string> ignored;
  return loadObj(path, ignored);
}

Mesh loadObj(const std::filesystem::path& path, std::vector<std::string>& warnings) {
  const ErrorReporter error(path);
  try {
    std::string text = readWholeFile(path, error);
    return loadObjText(text, error, path, warnings);
  } catch (const std::bad_alloc&) {
    error.fail("out of memory while loading (is the file too large?)");
  } catch (const std::length_error&) {
    error.fail("out of memory while loading (is the file too large?)");
  }
}

}  // namespace softgpu

// `softgpu export`: MODEL -> Mesh -> OBJ text, streamed into an AtomicFile.
//
// The file holds only the vertices that triangles use, numbered in order of first use, with
// the same index for v, vt and vn of a corner; softgpu's loadObj (and lpref's loader) then
// rebuild the same vertices in the same order, so exporting the exported file gives the same
// bytes again (up to the last bit of a normal, which loading renormalizes). Numbers are the
// shortest decimal that reads back as the same float (std::to_chars), so positions survive the
// round trip exactly.
#include "export_command.hpp"

#include <charconv>
#include <cstddef>
#include <cstdint>
#include <iostream>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "atomic_file.hpp"
#include "model_source.hpp"
#include "softgpu/scene/mesh.hpp"

namespace softgpu::cli {
namespace {

constexpr std::uint32_t kUnused = std::numeric_limits<std::uint32_t>::max();

/// Text appended in memory and handed to the file in large pieces.
class ObjWriter {
 public:
  explicit ObjWriter(AtomicFile& file) : file_(file) { text_.reserve(kFlushBytes + 4096); }

  void line(std::string_view keyword, std::span<const float> values) {
    text_ += keyword;
    for (const float value : values) {
      char digits[32];
      // Shortest round-trip form: from_chars and strtof read back exactly this float.
      const std::to_chars_result r = std::to_chars(digits, digits + sizeof digits, value);
      text_ += ' ';
      text_.append(digits, r.ptr);
    }
    endLine();
  }

  void face(const std::uint32_t (&corners)[3], bool withTexcoords) {
    text_ += 'f';
    for (const std::uint32_t corner : corners) {
      const std::string index = std::to_string(corner + 1);  // OBJ indices start at 1
      text_ += ' ';
      text_ += index;
      text_ += withTexcoords ? "/" : "//";
      if (withTexcoords) {
        text_ += index;
        text_ += '/';
      }
      text_ += index;
    }
    endLine();
  }

  void raw(std::string_view text) {
    text_ += text;
    endLine();
  }

  void flush() {
    file_.write(std::as_bytes(std::span(text_.data(), text_.size())));
    text_.clear();
  }

 private:
  static constexpr std::size_t kFlushBytes = std::size_t{1} << 20;

  void endLine() {
    text_ += '\n';
    if (text_.size() >= kFlushBytes) flush();
  }

  AtomicFile& file_;
  std::string text_;
};

/// For each vertex, its 0-based number in the file (kUnused if no triangle uses it), and the
/// vertices in file order.
struct VertexOrder {
  std::vector<std::uint32_t> fileIndex;
  std::vector<std::uint32_t> vertices;
};

VertexOrder orderOfFirstUse(const Mesh& mesh) {
  VertexOrder order;
  order.fileIndex.assign(mesh.positions.size(), kUnused);
  for (const std::uint32_t v : mesh.indices) {
    if (v >= mesh.positions.size())
      throw std::runtime_error("the mesh has a vertex index " + std::to_string(v) + " out of range");
    if (order.fileIndex[v] == kUnused) {
      order.fileIndex[v] = static_cast<std::uint32_t>(order.vertices.size());
      order.vertices.push_back(v);
    }
  }
  return order;
}

std::string describe(const ExportOptions& o) {
  std::string what = o.model;
  if (o.tessellation) what += " (tessellation " + std::to_string(*o.tessellation) + ")";
  return what;
}

void writeObj(const Mesh& mesh, const ExportOptions& o, AtomicFile& file) {
  const VertexOrder order = orderOfFirstUse(mesh);
  const bool withTexcoords = mesh.texcoords.size() == mesh.positions.size();
  if (mesh.normals.size() != mesh.positions.size())
    throw std::runtime_error("the mesh of " + o.model + " has no normal per vertex");
  ObjWriter out(file);
  out.raw("# " + describe(o) + ", written by softgpu export: " + std::to_string(mesh.triangleCount()) +
          " triangles, " + std::to_string(order.vertices.size()) + " vertices");
  out.raw("# face i is the mesh's triangle i (softgpu and lpref --shading id write i + 1)");
  for (const std::uint32_t v : order.vertices) {
    const vec4& p = mesh.positions[v];
    // w only when it is not the default 1, as the OBJ spec has it.
    const float xyzw[4] = {p.x, p.y, p.z, p.w};
    out.line("v", std::span(xyzw, p.w == 1.0f ? 3 : 4));
  }
  if (withTexcoords) {
    for (const std::uint32_t v : order.vertices) {
      const float uv[2] = {mesh.texcoords[v].x, mesh.texcoords[v].y};
      out.line("vt", uv);
    }
  }
  for (const std::uint32_t v : order.vertices) {
    const float n[3] = {mesh.normals[v].x, mesh.normals[v].y, mesh.normals[v].z};
    out.line("vn", n);
  }
  // A `g` line where each group starts; groups are consecutive runs of triangles.
  std::size_t nextGroup = 0;
  for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
    while (nextGroup < mesh.groups.size() && mesh.groups[nextGroup].firstTriangle <= t) {
      if (mesh.groups[nextGroup].firstTriangle == t && !mesh.groups[nextGroup].name.empty())
        out.raw("g " + mesh.groups[nextGroup].name);
      ++nextGroup;
    }
    const std::uint32_t corners[3] = {order.fileIndex[mesh.indices[3 * t]], order.fileIndex[mesh.indices[3 * t + 1]],
                                      order.fileIndex[mesh.indices[3 * t + 2]]};
    out.face(corners, withTexcoords);
  }
  out.flush();
}

}  // namespace

CLI::App& addExportCommand(CLI::App& app, ExportOptions& o) {
  CLI::App& cmd = *app.add_subcommand(
      "export", "Write a model as an OBJ file (v, vt, vn; faces in the mesh's triangle order), e.g. for lpref");
  cmd.add_option("model", o.model,
                 "built-in model (" + builtinNameList() + "), or an OBJ file, written as softgpu loads it")
      ->type_name("MODEL")
      ->required();
  cmd.add_option("-o,--output", o.output, "the OBJ file to write")->type_name("FILE.obj")->required();
  // The range depends on the model, so runExport checks it; here only that N is an integer.
  cmd.add_option_function<int>(
         "--tessellation", [&o](int n) { o.tessellation = n; },
         "for teapot (N x N quads per patch, default 12, at most 256), sphere (2N slices, N stacks, default 32, "
         "at most 2048) and plane (N x N quads, default 1, at most 4096)")
      ->type_name("N");
  return cmd;
}

int runExport(const ExportOptions& o) {
  if (o.tessellation) {
    // A file of that name wins over the built-in, as in `softgpu render`.
    const std::optional<TessellationRange> range =
        isModelFile(o.model) ? std::nullopt : tessellationRange(o.model);
    if (!range)
      throw CLI::ValidationError("--tessellation", "applies only to the built-in teapot, sphere and plane, not to " +
                                                       o.model);
    if (*o.tessellation < range->lo || *o.tessellation > range->hi)
      throw CLI::ValidationError("--tessellation", "for the " + o.model + " it must be from " +
                                                       std::to_string(range->lo) + " to " + std::to_string(range->hi) +
                                                       " (" + range->meaning + "), got " +
                                                       std::to_string(*o.tessellation));
  }
  const Mesh mesh = loadModel(o.model, o.tessellation);
  AtomicFile file(o.output);
  writeObj(mesh, o, file);
  file.commit();
  std::cout << "wrote " << o.output << " (" << mesh.triangleCount() << " triangles)\n";
  return 0;
}

}  // namespace softgpu::cli

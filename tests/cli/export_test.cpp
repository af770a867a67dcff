// End-to-end tests of `softgpu export MODEL -o FILE.obj`: the OBJ holds the mesh's triangles in
// the mesh's order (v, vt, vn, one index per corner), it round-trips through softgpu's own
// loader (exporting the exported file, and rendering it, give the same triangles and positions
// as the built-in), --tessellation reaches the generators, and failures leave no file behind.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "cli_harness.hpp"

namespace softgpu::clitest {
namespace {

constexpr int kRuntimeError = 1;
constexpr int kUsageError = 2;

/// The parts of an OBJ file that export writes. Numbers are kept as their text too, so that
/// "the same position" can be checked exactly.
struct ObjFile {
  std::vector<std::vector<std::string>> v, vt, vn;  ///< the numbers of each line, as text
  std::vector<std::array<std::array<int, 3>, 3>> faces;  ///< per face and corner: v, vt, vn (1-based, 0 if absent)
  std::vector<std::string> groups;
  bool onlyTriangles = true;
};

ObjFile parseObj(const std::string& text) {
  ObjFile obj;
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    std::istringstream in(line);
    std::string keyword, token;
    in >> keyword;
    std::vector<std::string> tokens;
    while (in >> token) tokens.push_back(token);
    if (keyword == "v") obj.v.push_back(tokens);
    if (keyword == "vt") obj.vt.push_back(tokens);
    if (keyword == "vn") obj.vn.push_back(tokens);
    if (keyword == "g") obj.groups.push_back(tokens.empty() ? "" : tokens[0]);
    if (keyword == "f") {
      obj.onlyTriangles &= tokens.size() == 3;
      std::array<std::array<int, 3>, 3> face{};
      for (std::size_t c = 0; c < 3 && c < tokens.size(); ++c) {
        std::istringstream corner(tokens[c]);
        std::string part;
        for (int k = 0; k < 3 && std::getline(corner, part, '/'); ++k) face[c][k] = part.empty() ? 0 : std::atoi(part.c_str());
      }
      obj.faces.push_back(face);
    }
  }
  return obj;
}

float number(const std::string& text) { return std::strtof(text.c_str(), nullptr); }

class ExportTest : public CliTest {
 protected:
  /// Exports and parses; fails the test when the export fails.
  ObjFile exported(std::vector<std::string> args, const std::string& file) {
    args.insert(args.begin(), "export");
    args.insert(args.end(), {"-o", file});
    const RunResult r = run(args);
    EXPECT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.out.find("wrote " + file), std::string::npos) << r.out;
    return parseObj(readFile(dir / file));
  }

  /// The "triangles" field of `render ARGS --stats`, and the PNG it wrote.
  std::pair<long long, RgbImage> rendered(std::vector<std::string> args, const std::string& png) {
    args.insert(args.begin(), "render");
    args.insert(args.end(), {"-o", png, "--stats", "--size", "200x150", "--threads", "1"});
    const RunResult r = run(args);
    EXPECT_EQ(r.exitCode, 0) << r.err;
    const std::size_t at = r.out.find("\"triangles\":");
    const long long triangles = at == std::string::npos ? -1 : std::atoll(r.out.c_str() + at + 12);
    return {triangles, readPng(dir / png)};
  }
};

TEST_F(ExportTest, TeapotIsWrittenAsIndexedTrianglesWithTexcoordsAndNormals) {
  const ObjFile obj = exported({"teapot"}, "teapot.obj");
  EXPECT_EQ(obj.faces.size(), 9120u);  // 64 n^2 - 8 n with the default n = 12
  EXPECT_TRUE(obj.onlyTriangles);
  ASSERT_FALSE(obj.v.empty());
  EXPECT_EQ(obj.vt.size(), obj.v.size());
  EXPECT_EQ(obj.vn.size(), obj.v.size());
  // Every corner uses one index for v, vt and vn; every vertex is used, and first used in order.
  int nextNew = 1;
  std::size_t badCorners = 0;
  for (const auto& face : obj.faces) {
    for (const auto& corner : face) {
      badCorners += corner[0] != corner[1] || corner[0] != corner[2] || corner[0] < 1 || corner[0] > nextNew;
      if (corner[0] == nextNew) ++nextNew;
    }
  }
  EXPECT_EQ(badCorners, 0u);
  EXPECT_EQ(static_cast<std::size_t>(nextNew - 1), obj.v.size());
  std::size_t notUnit = 0;
  for (const auto& n : obj.vn) {
    ASSERT_EQ(n.size(), 3u);
    const double length = std::hypot(number(n[0]), number(n[1]), number(n[2]));
    notUnit += std::abs(length - 1.0) > 1e-5;
  }
  EXPECT_EQ(notUnit, 0u);
  for (const auto& p : obj.v) EXPECT_EQ(p.size(), 3u);  // w = 1 is left out
  EXPECT_EQ(obj.groups.size(), 6u);  // rim, body, handle, spout, lid, bottom
}

TEST_F(ExportTest, RoundTripThroughLoadObjKeepsTrianglesAndPositions) {
  const ObjFile original = exported({"teapot"}, "a.obj");
  // A file MODEL is read by softgpu's loadObj, so this is the mesh loadObj made of a.obj.
  const ObjFile reloaded = exported({"a.obj"}, "b.obj");
  ASSERT_EQ(reloaded.faces.size(), original.faces.size());
  ASSERT_EQ(reloaded.v.size(), original.v.size());
  // Same vertices in the same order, so the same corner indices and exactly the same numbers.
  EXPECT_EQ(reloaded.faces, original.faces);
  EXPECT_EQ(reloaded.v, original.v);
  EXPECT_EQ(reloaded.vt, original.vt);
  EXPECT_EQ(reloaded.groups, original.groups);
  ASSERT_EQ(reloaded.vn.size(), original.vn.size());
  // Loading renormalizes normals, which may change their last bit.
  double worst = 0.0;
  for (std::size_t i = 0; i < original.vn.size(); ++i)
    for (int k = 0; k < 3; ++k) worst = std::max(worst, double(std::abs(number(reloaded.vn[i][k]) - number(original.vn[i][k]))));
  EXPECT_LE(worst, 1e-6);

  // Rendering the file draws the built-in's triangles: the same count, and (same positions, so
  // the same bounds and default camera) the same id image, pixel for pixel.
  const auto [builtinTriangles, builtinIds] = rendered({"teapot", "--shading", "id"}, "builtin.png");
  const auto [fileTriangles, fileIds] = rendered({"a.obj", "--shading", "id"}, "file.png");
  EXPECT_EQ(builtinTriangles, 9120);
  EXPECT_EQ(fileTriangles, builtinTriangles);
  ASSERT_FALSE(builtinIds.empty());
  EXPECT_GT(builtinIds.countNot(0, 0, 0), 1000u);
  EXPECT_TRUE(fileIds.rgb == builtinIds.rgb) << "the id images differ";
}

TEST_F(ExportTest, TessellationReachesTheGenerators) {
  EXPECT_EQ(exported({"teapot", "--tessellation", "4"}, "t.obj").faces.size(), 992u);  // 64 * 16 - 8 * 4
  EXPECT_EQ(exported({"sphere", "--tessellation", "8"}, "s.obj").faces.size(), 224u);  // 2 * 16 slices * 7
  EXPECT_EQ(exported({"sphere"}, "s64.obj").faces.size(), 3968u);                      // 2 * 64 * 31
  EXPECT_EQ(exported({"plane", "--tessellation", "3"}, "p.obj").faces.size(), 18u);
  const ObjFile cube = exported({"cube"}, "c.obj");
  EXPECT_EQ(cube.faces.size(), 12u);
  EXPECT_EQ(cube.v.size(), 24u);
}

TEST_F(ExportTest, FileModelsAreFanSplitAndKeepW) {
  // A clip-space quad with w = 2 and no normals: loadObj fan-splits it and computes normals.
  writeFile(dir / "quad.obj", "v -1 -1 0.5 2\nv 1 -1 0.5 2\nv 1 1 0.5 2\nv -1 1 0.5 2\nf 1 2 3 4\n");
  const ObjFile obj = exported({"quad.obj"}, "out.obj");
  ASSERT_EQ(obj.faces.size(), 2u);
  EXPECT_EQ(obj.faces[0][0][0], 1);
  EXPECT_EQ(obj.faces[0][2][0], 3);
  EXPECT_EQ(obj.faces[1][1][0], 3);
  EXPECT_EQ(obj.faces[1][2][0], 4);
  ASSERT_EQ(obj.v.size(), 4u);
  EXPECT_EQ(obj.v[0], (std::vector<std::string>{"-1", "-1", "0.5", "2"}));
  EXPECT_TRUE(obj.vt.empty());
  EXPECT_EQ(obj.faces[0][0][1], 0);  // f v//vn
  ASSERT_EQ(obj.vn.size(), 4u);
  EXPECT_EQ(obj.vn[0], (std::vector<std::string>{"0", "0", "1"}));
}

struct ExportErrorCase {
  const char* label;
  std::vector<std::string> args;
  std::string mentions;  ///< what the message must name
  int exitCode;
};

void PrintTo(const ExportErrorCase& c, std::ostream* out) { *out << c.label; }

class ExportErrorTest : public CliTest, public ::testing::WithParamInterface<ExportErrorCase> {};

const std::string kExisting = "an existing output file, which a failed export must not touch";

TEST_P(ExportErrorTest, FailsWithoutTouchingTheOutput) {
  const ExportErrorCase& c = GetParam();
  writeFile(dir / "out.obj", kExisting);
  writeFile(dir / "bad.obj", "v 1 2\nf 1 2 3\n");
  std::vector<std::string> args{"export"};
  args.insert(args.end(), c.args.begin(), c.args.end());
  const RunResult r = run(args);
  EXPECT_EQ(r.exitCode, c.exitCode) << r.err;
  EXPECT_NE(r.err.find(c.mentions), std::string::npos) << "stderr does not name " << c.mentions << ":\n" << r.err;
  EXPECT_EQ(listDirectory(dir), (std::vector<std::string>{"bad.obj", "out.obj"}));
  EXPECT_EQ(readFile(dir / "out.obj"), kExisting);
}

INSTANTIATE_TEST_SUITE_P(
    Errors, ExportErrorTest,
    ::testing::Values(
        ExportErrorCase{"no_output", {"teapot"}, "--output", kUsageError},
        ExportErrorCase{"no_model", {"-o", "out.obj"}, "model", kUsageError},
        ExportErrorCase{"tessellation_of_cube", {"cube", "-o", "out.obj", "--tessellation", "4"}, "--tessellation",
                        kUsageError},
        ExportErrorCase{"tessellation_of_file", {"bad.obj", "-o", "out.obj", "--tessellation", "4"}, "--tessellation",
                        kUsageError},
        ExportErrorCase{"tessellation_zero", {"teapot", "-o", "out.obj", "--tessellation", "0"}, "--tessellation",
                        kUsageError},
        ExportErrorCase{"teapot_tessellation_too_large", {"teapot", "-o", "out.obj", "--tessellation", "257"},
                        "256", kUsageError},
        ExportErrorCase{"sphere_tessellation_one", {"sphere", "-o", "out.obj", "--tessellation", "1"},
                        "--tessellation", kUsageError},
        ExportErrorCase{"tessellation_not_a_number", {"plane", "-o", "out.obj", "--tessellation", "many"},
                        "--tessellation", kUsageError},
        ExportErrorCase{"unknown_model", {"nosuch", "-o", "out.obj"}, "nosuch", kRuntimeError},
        ExportErrorCase{"malformed_file", {"bad.obj", "-o", "out.obj"}, "bad.obj", kRuntimeError},
        ExportErrorCase{"output_directory_missing", {"cube", "-o", "nodir/out.obj"}, "nodir/out.obj", kRuntimeError},
        ExportErrorCase{"output_is_a_directory", {"cube", "-o", "."}, "cannot write", kRuntimeError}),
    [](const ::testing::TestParamInfo<ExportErrorCase>& info) { return std::string(info.param.label); });

}  // namespace
}  // namespace softgpu::clitest

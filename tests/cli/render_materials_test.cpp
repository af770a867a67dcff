// End-to-end tests of OBJ materials in `softgpu render`: what is missing (an MTL file, a
// texture) is a warning on stderr naming it, and the model still renders; a malformed MTL
// line is a runtime error naming the file and line, and writes nothing.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "cli_harness.hpp"

namespace softgpu::clitest {
namespace {

constexpr int kRuntimeError = 1;
const std::string kTriangle = "v -1 -1 0\nv 1 -1 0\nv 0 1 0\nusemtl red\nf 1 2 3\n";

TEST_F(CliTest, MissingMaterialFilesAreWarningsAndTheModelRenders) {
  writeFile(dir / "lib.mtl", "newmtl red\nKd 1 0 0\nmap_Kd no_such_texture.png\n");
  writeFile(dir / "a.obj", "mtllib lib.mtl\nmtllib no_such_library.mtl\n" + kTriangle);
  const RunResult r = run({"render", "a.obj", "--size", "32x32", "-o", "a.png"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.err.find("warning"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("no_such_texture.png"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("no_such_library.mtl"), std::string::npos) << r.err;
  EXPECT_FALSE(readPng(dir / "a.png").empty());
}

TEST_F(CliTest, MalformedMtlLineIsAnErrorNamingFileAndLine) {
  writeFile(dir / "lib.mtl", "newmtl red\nKd 1 zero 0\n");
  writeFile(dir / "a.obj", "mtllib lib.mtl\n" + kTriangle);
  const RunResult r = run({"render", "a.obj", "--size", "32x32", "-o", "a.png"});
  EXPECT_EQ(r.exitCode, kRuntimeError);
  EXPECT_NE(r.err.find("lib.mtl: line 2:"), std::string::npos) << r.err;
  EXPECT_EQ(listDirectory(dir), (std::vector<std::string>{"a.obj", "lib.mtl"}));
}

}  // namespace
}  // namespace softgpu::clitest

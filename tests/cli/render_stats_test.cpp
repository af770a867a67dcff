// End-to-end tests of `softgpu render --repeat N --stats`: one JSON line on stdout with the
// frame times (and their frontend and backend parts), the frame's size and work, and the last
// frame's pipeline statistics.
#include <gtest/gtest.h>

#include <cctype>
#include <cstdlib>
#include <map>
#include <optional>
#include <string>

#include "cli_harness.hpp"

namespace softgpu::clitest {
namespace {

/// A flat JSON object of numbers and plain strings, as --stats prints it: field -> value text
/// (strings without their quotes). nullopt when the text is not such an object.
std::optional<std::map<std::string, std::string>> parseFlatJson(const std::string& text) {
  std::map<std::string, std::string> fields;
  std::size_t i = 0;
  const auto expect = [&](char c) { return i < text.size() && text[i++] == c; };
  const auto string = [&]() -> std::optional<std::string> {
    if (!expect('"')) return std::nullopt;
    const std::size_t end = text.find('"', i);
    if (end == std::string::npos) return std::nullopt;
    std::string value = text.substr(i, end - i);
    i = end + 1;
    return value;
  };
  if (!expect('{')) return std::nullopt;
  while (true) {
    const std::optional<std::string> name = string();
    if (!name || !expect(':')) return std::nullopt;
    std::optional<std::string> value;
    if (i < text.size() && text[i] == '"') {
      value = string();
    } else {
      const std::size_t end = text.find_first_of(",}", i);
      if (end == std::string::npos) return std::nullopt;
      value = text.substr(i, end - i);
      char* parsedEnd = nullptr;
      std::strtod(value->c_str(), &parsedEnd);
      if (value->empty() || *parsedEnd != '\0') return std::nullopt;
      i = end;
    }
    if (!value || !fields.emplace(*name, *value).second) return std::nullopt;
    if (i < text.size() && text[i] == '}') break;
    if (!expect(',')) return std::nullopt;
  }
  return i + 1 == text.size() ? std::optional(fields) : std::nullopt;
}

TEST_F(CliTest, StatsPrintOneJsonLineWithTimesSizeAndPipelineStatistics) {
  const RunResult r = run({"render", "cube", "--size", "96x64", "--repeat", "3", "--stats", "--threads", "1"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  // Only the JSON line goes to stdout (so it can be piped); the "wrote" note goes to stderr.
  ASSERT_FALSE(r.out.empty());
  ASSERT_EQ(r.out.back(), '\n');
  const std::string line = r.out.substr(0, r.out.size() - 1);
  ASSERT_EQ(line.find('\n'), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("wrote cube.png (96x64)"), std::string::npos) << r.err;
  EXPECT_EQ(readPng(dir / "cube.png").width, 96);

  const std::optional<std::map<std::string, std::string>> json = parseFlatJson(line);
  ASSERT_TRUE(json) << line;
  const auto number = [&](const std::string& field) {
    EXPECT_TRUE(json->contains(field)) << field << " missing in " << line;
    return json->contains(field) ? std::stod(json->at(field)) : -1.0;
  };
  EXPECT_EQ(number("frames"), 3);
  const double median = number("median_ms"), minimum = number("min_ms"), maximum = number("max_ms");
  EXPECT_GE(minimum, 0.0);
  EXPECT_LE(minimum, median);
  EXPECT_LE(median, maximum);
  // Medians of each frame's frontend and backend times. The executor times the two one after
  // the other inside the frame, so each frame's sum is at most its frame time. With an odd
  // number of frames some frame has both parts at or above their medians (two majorities of
  // the frames meet), so the sum of the medians is at most that frame's time: at most max_ms.
  // (No timing assertion: this holds however slow the machine is. 0.002 allows for the
  // rounding of each printed value to 0.001 ms.)
  const double frontend = number("frontend_ms"), backend = number("backend_ms");
  EXPECT_GE(frontend, 0.0);
  EXPECT_GE(backend, 0.0);
  EXPECT_LE(frontend + backend, maximum + 0.002) << line;
  EXPECT_EQ(number("width"), 96);
  EXPECT_EQ(number("height"), 64);
  EXPECT_EQ(number("triangles"), 12);  // the cube's six faces
  EXPECT_EQ(number("threads"), 1);
  EXPECT_EQ(json->at("shading"), "phong");
  // One draw of the whole cube; every field of PipelineStatistics, in snake_case.
  EXPECT_EQ(number("vertices_in"), 36);
  EXPECT_EQ(number("primitives_in"), 12);
  EXPECT_GT(number("vertex_shader_invocations"), 0);
  EXPECT_EQ(number("primitives_invalid"), 0);
  EXPECT_GE(number("primitives_clipped"), 0);
  EXPECT_GE(number("primitives_culled"), 0);
  EXPECT_GT(number("primitives_rasterized"), 0);
  EXPECT_GT(number("fragments_shaded"), 0);
  EXPECT_GT(number("depth_test_passes"), 0);
  EXPECT_GE(number("hiz_rejected_blocks"), 0);
  // Hidden surface removal shades at most what passed the depth test.
  EXPECT_LE(number("fragments_shaded"), number("depth_test_passes"));
  EXPECT_EQ(json->size(), 21u) << line;
}

TEST_F(CliTest, StatsWithoutRepeatTimeTheOneFrame) {
  const RunResult r = run({"render", "sphere", "--size", "64x64", "--stats", "--shading", "id"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const std::optional<std::map<std::string, std::string>> json = parseFlatJson(r.out.substr(0, r.out.size() - 1));
  ASSERT_TRUE(json) << r.out;
  EXPECT_EQ(json->at("frames"), "1");
  EXPECT_EQ(json->at("min_ms"), json->at("max_ms"));
  EXPECT_EQ(json->at("shading"), "id");
}

TEST_F(CliTest, CullOptionReachesThePipeline) {
  const auto culled = [this](const std::string& mode) {
    const RunResult r = run({"render", "teapot", "--size", "64x64", "--stats", "--cull", mode});
    EXPECT_EQ(r.exitCode, 0) << r.err;
    const auto json = parseFlatJson(r.out.substr(0, r.out.size() - 1));
    EXPECT_TRUE(json && json->contains("primitives_culled")) << r.out;
    return json && json->contains("primitives_culled") ? std::stoll(json->at("primitives_culled")) : -1;
  };
  // Without culling only triangles off screen or of zero area are culled; each face mode adds
  // the teapot's triangles that face away from (back) or towards (front) the camera.
  const long long none = culled("none");
  EXPECT_GT(culled("back"), none);
  EXPECT_GT(culled("front"), none);
}

}  // namespace
}  // namespace softgpu::clitest

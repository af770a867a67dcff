// End-to-end tests of failing `softgpu` runs: each bad option value, bad combination, missing
// or malformed model and failed write exits non-zero (2 for usage, 1 at run time) with a
// message naming the culprit, and leaves the directory as it was: no new file, no temporary
// file, and an existing output file untouched byte for byte.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "cli_harness.hpp"

namespace softgpu::clitest {
namespace {

constexpr int kRuntimeError = 1;
constexpr int kUsageError = 2;
const std::string kExisting = "an existing output file, which a failed run must not touch";

struct ErrorCase {
  const char* label;
  std::vector<std::string> args;
  std::string mentions;  ///< what the message must name: the option, value or file
  int exitCode;
};

void PrintTo(const ErrorCase& c, std::ostream* out) { *out << c.label; }

class ErrorTest : public CliTest, public ::testing::WithParamInterface<ErrorCase> {
 protected:
  /// Runs a failing command in a directory that holds only out.png and checks the failure.
  void expectFailure(const ErrorCase& c) {
    writeFile(dir / "out.png", kExisting);
    const RunResult r = run(c.args);
    EXPECT_EQ(r.exitCode, c.exitCode) << r.err;
    EXPECT_NE(r.err.find(c.mentions), std::string::npos) << "stderr does not name " << c.mentions << ":\n" << r.err;
    EXPECT_EQ(listDirectory(dir), std::vector<std::string>{"out.png"});
    EXPECT_EQ(readFile(dir / "out.png"), kExisting);
  }
};

TEST_P(ErrorTest, FailsWithoutTouchingTheOutput) { expectFailure(GetParam()); }

std::vector<std::string> render(std::vector<std::string> options) {
  std::vector<std::string> args{"render", "cube", "-o", "out.png"};
  args.insert(args.end(), options.begin(), options.end());
  return args;
}

INSTANTIATE_TEST_SUITE_P(
    UsageErrors, ErrorTest,
    ::testing::Values(
        ErrorCase{"size_zero", render({"--size", "0x0"}), "--size", kUsageError},
        ErrorCase{"size_one_number", render({"--size", "10"}), "--size", kUsageError},
        ErrorCase{"size_side_too_large", render({"--size", "20000x10"}), "--size", kUsageError},
        ErrorCase{"size_too_many_pixels", render({"--size", "16384x16384"}), "--size", kUsageError},
        ErrorCase{"size_negative", render({"--size", "-4x4"}), "--size", kUsageError},
        ErrorCase{"msaa_three", render({"--msaa", "3"}), "--msaa", kUsageError},
        ErrorCase{"msaa_thirty_two", render({"--msaa", "32"}), "--msaa", kUsageError},
        ErrorCase{"msaa_word", render({"--msaa", "four"}), "--msaa", kUsageError},
        ErrorCase{"fov_too_large", render({"--fov", "200"}), "--fov", kUsageError},
        ErrorCase{"fov_zero", render({"--fov", "0"}), "--fov", kUsageError},
        ErrorCase{"fov_nan", render({"--fov", "nan"}), "--fov", kUsageError},
        ErrorCase{"near_zero", render({"--near", "0"}), "--near", kUsageError},
        ErrorCase{"near_negative", render({"--near", "-1"}), "--near", kUsageError},
        ErrorCase{"far_not_beyond_near", render({"--near", "2", "--far", "1"}), "--far", kUsageError},
        ErrorCase{"far_equal_to_near", render({"--near", "2", "--far", "2"}), "--far", kUsageError},
        ErrorCase{"far_before_default_near", render({"--far", "0.001"}), "--far", kUsageError},
        ErrorCase{"near_beyond_default_far", render({"--near", "1000"}), "--near", kUsageError},
        ErrorCase{"color_two_values", render({"--color", "1,2"}), "--color", kUsageError},
        ErrorCase{"color_out_of_range", render({"--color", "2,0,0"}), "--color", kUsageError},
        ErrorCase{"color_nan", render({"--color", "1,nan,0"}), "--color", kUsageError},
        ErrorCase{"background_four_values", render({"--background", "0,0,0,0"}), "--background", kUsageError},
        ErrorCase{"eye_inf", render({"--eye", "1,inf,0"}), "--eye", kUsageError},
        ErrorCase{"eye_at_target", render({"--eye", "1,1,1", "--target", "1,1,1"}), "--eye", kUsageError},
        ErrorCase{"target_not_numbers", render({"--target", "a,b,c"}), "--target", kUsageError},
        ErrorCase{"up_along_view", render({"--up", "0,0,1"}), "--up", kUsageError},
        ErrorCase{"up_zero", render({"--up", "0,0,0"}), "--up", kUsageError},
        ErrorCase{"light_zero", render({"--light", "0,0,0"}), "--light", kUsageError},
        ErrorCase{"shading_unknown", render({"--shading", "foo"}), "foo", kUsageError},
        ErrorCase{"shading_named", render({"--shading", "foo"}), "--shading", kUsageError},
        ErrorCase{"cull_unknown", render({"--cull", "sideways"}), "--cull", kUsageError},
        ErrorCase{"depth_test_unknown", render({"--depth-test", "maybe"}), "--depth-test", kUsageError},
        ErrorCase{"polygon_mode_unknown", render({"--polygon-mode", "wire"}), "--polygon-mode", kUsageError},
        ErrorCase{"polygon_mode_value_named", render({"--polygon-mode", "wire"}), "wire", kUsageError},
        ErrorCase{"line_width_zero", render({"--line-width", "0"}), "--line-width", kUsageError},
        ErrorCase{"line_width_too_large", render({"--line-width", "65"}), "--line-width", kUsageError},
        ErrorCase{"line_width_nan", render({"--line-width", "nan"}), "--line-width", kUsageError},
        ErrorCase{"point_size_negative", render({"--point-size", "-1"}), "--point-size", kUsageError},
        ErrorCase{"point_size_too_large", render({"--point-size", "1000"}), "--point-size", kUsageError},
        ErrorCase{"point_size_not_a_number", render({"--point-size", "big"}), "big", kUsageError},
        ErrorCase{"hsr_unknown", render({"--hidden-surface-removal", "1"}), "--hidden-surface-removal", kUsageError},
        ErrorCase{"repeat_negative", render({"--repeat", "-1"}), "--repeat", kUsageError},
        ErrorCase{"repeat_not_a_number", render({"--repeat", "many"}), "--repeat", kUsageError},
        ErrorCase{"threads_negative", render({"--threads", "-2"}), "--threads", kUsageError},
        ErrorCase{"threads_too_many", render({"--threads", "100000"}), "--threads", kUsageError},
        ErrorCase{"unknown_option", render({"--bogus"}), "--bogus", kUsageError},
        ErrorCase{"option_missing_value", render({"--size"}), "--size", kUsageError},
        ErrorCase{"option_twice", render({"--fov", "30", "--fov", "40"}), "--fov", kUsageError},
        ErrorCase{"camera_with_clip_space", render({"--clip-space", "--eye", "0,0,1"}), "--clip-space", kUsageError},
        ErrorCase{"depth_out_without_depth_shading", render({"--depth-out", "d.f32"}), "--depth-out", kUsageError},
        ErrorCase{"depth_out_is_the_png", render({"--shading", "depth", "--depth-out", "out.png"}), "--depth-out",
                  kUsageError},
        ErrorCase{"two_models", render({"sphere"}), "sphere", kUsageError},
        ErrorCase{"unknown_subcommand", {"paint"}, "paint", kUsageError},
        ErrorCase{"no_subcommand", {}, "subcommand", kUsageError}),
    [](const ::testing::TestParamInfo<ErrorCase>& info) { return std::string(info.param.label); });

INSTANTIATE_TEST_SUITE_P(
    RuntimeErrors, ErrorTest,
    ::testing::Values(ErrorCase{"missing_model", {"render", "no_such_model.obj", "-o", "out.png"}, "no_such_model.obj",
                                kRuntimeError},
                      ErrorCase{"missing_model_directory", {"render", "nodir/model.obj", "-o", "out.png"},
                                "nodir/model.obj", kRuntimeError},
                      ErrorCase{"model_is_a_directory", {"render", ".", "-o", "out.png"}, "directory", kRuntimeError},
                      ErrorCase{"output_directory_missing", {"render", "cube", "-o", "nodir/out.png"}, "nodir",
                                kRuntimeError}),
    [](const ::testing::TestParamInfo<ErrorCase>& info) { return std::string(info.param.label); });

TEST_F(ErrorTest, MissingModelWritesNoDefaultOutput) {
  const RunResult r = run({"render", "missing.obj"});
  EXPECT_EQ(r.exitCode, kRuntimeError);
  EXPECT_NE(r.err.find("missing.obj"), std::string::npos) << r.err;
  EXPECT_TRUE(listDirectory(dir).empty());
}

TEST_F(ErrorTest, MalformedObjReportsTheLoadError) {
  // Face index 7 of a file with three positions: tinyobjloader alone would accept it.
  writeFile(dir / "bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n");
  const RunResult r = run({"render", "bad.obj"});
  EXPECT_EQ(r.exitCode, kRuntimeError);
  EXPECT_NE(r.err.find("bad.obj"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("line 4"), std::string::npos) << r.err;
  EXPECT_EQ(listDirectory(dir), std::vector<std::string>{"bad.obj"});
}

TEST_F(ErrorTest, ObjWithoutFacesIsAnError) {
  writeFile(dir / "points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
  writeFile(dir / "out.png", kExisting);
  const RunResult r = run({"render", "points.obj", "-o", "out.png"});
  EXPECT_EQ(r.exitCode, kRuntimeError);
  EXPECT_NE(r.err.find("points.obj"), std::string::npos) << r.err;
  EXPECT_EQ(readFile(dir / "out.png"), kExisting);
}

TEST_F(ErrorTest, FailedRenameLeavesNoTemporaryFile) {
  // The output path is a directory: the temporary file is written, the rename fails.
  std::filesystem::create_directory(dir / "taken.png");
  const RunResult r = run({"render", "cube", "--size", "16x16", "-o", "taken.png"});
  EXPECT_EQ(r.exitCode, kRuntimeError);
  EXPECT_NE(r.err.find("taken.png"), std::string::npos) << r.err;
  EXPECT_EQ(listDirectory(dir), std::vector<std::string>{"taken.png"});
  EXPECT_TRUE(std::filesystem::is_empty(dir / "taken.png"));
}

TEST_F(ErrorTest, FailedDepthWriteKeepsThePngUntouchedToo) {
  // Both outputs are complete before either is renamed, so a bad --depth-out path leaves out.png.
  writeFile(dir / "out.png", kExisting);
  const RunResult r = run({"render", "cube", "--size", "16x16", "--shading", "depth", "-o", "out.png",
                           "--depth-out", "nodir/depth.f32"});
  EXPECT_EQ(r.exitCode, kRuntimeError);
  EXPECT_NE(r.err.find("nodir"), std::string::npos) << r.err;
  EXPECT_EQ(listDirectory(dir), std::vector<std::string>{"out.png"});
  EXPECT_EQ(readFile(dir / "out.png"), kExisting);
}

}  // namespace
}  // namespace softgpu::clitest

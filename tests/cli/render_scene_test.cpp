// End-to-end tests of `softgpu render SCENE.gltf`: the glTF samples render, the scene
// options (--camera, --time, --frames, --fps, --depth-mode) work and are validated, numbered
// frames and --stats, and the options a scene rules out are refused with a message.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "cli_harness.hpp"

namespace softgpu::clitest {
namespace {

namespace fs = std::filesystem;

constexpr int kUsageError = 2;
constexpr int kRuntimeError = 1;

/// The shared glTF samples (SOFTGPU_SHARED_MODELS, a CMake cache path).
fs::path sample(const std::string& name) { return fs::path(SOFTGPU_SHARED_MODELS) / "gltf" / name; }

#define REQUIRE_SCENES()                                                                         \
  do {                                                                                           \
    if (!fs::exists(sample("Box/Box.gltf"))) GTEST_SKIP() << "no shared models at " SOFTGPU_SHARED_MODELS; \
  } while (0)

using RenderScene = CliTest;

// --- validation (before any file is read) ------------------------------------------------------

struct BadScene {
  const char* label;
  std::vector<std::string> args;
  std::string mentions;
  int exitCode = kUsageError;
};
void PrintTo(const BadScene& c, std::ostream* out) { *out << c.label; }

class RenderSceneErrors : public CliTest, public ::testing::WithParamInterface<BadScene> {};

TEST_P(RenderSceneErrors, FailsNamingTheOptionAndWritesNothing) {
  const BadScene& c = GetParam();
  const RunResult r = run(c.args);
  EXPECT_EQ(r.exitCode, c.exitCode) << r.err;
  EXPECT_NE(r.err.find(c.mentions), std::string::npos) << "stderr does not name " << c.mentions << ":\n" << r.err;
  EXPECT_TRUE(listDirectory(dir).empty());
}

std::vector<std::string> scene(std::vector<std::string> options) {
  std::vector<std::string> args{"render", "scene.gltf"};
  args.insert(args.end(), options.begin(), options.end());
  return args;
}

INSTANTIATE_TEST_SUITE_P(
    Options, RenderSceneErrors,
    ::testing::Values(
        BadScene{"camera_negative", scene({"--camera", "-1"}), "--camera"},
        BadScene{"camera_word", scene({"--camera", "first"}), "--camera"},
        BadScene{"time_negative", scene({"--time", "-2"}), "--time"},
        BadScene{"time_nan", scene({"--time", "nan"}), "--time"},
        BadScene{"frames_backwards", scene({"--frames", "5-2"}), "--frames"},
        BadScene{"frames_open", scene({"--frames", "3-"}), "--frames"},
        BadScene{"frames_word", scene({"--frames", "all"}), "--frames"},
        BadScene{"frames_with_time", scene({"--frames", "0-3", "--time", "1"}), "--time"},
        BadScene{"fps_zero", scene({"--frames", "0-3", "--fps", "0"}), "--fps"},
        BadScene{"fps_without_frames", scene({"--fps", "30"}), "--fps"},
        BadScene{"depth_mode_word", scene({"--depth-mode", "inverse"}), "--depth-mode"},
        BadScene{"pattern_missing", scene({"--frames", "0-3", "-o", "out.png"}), "frame number"},
        BadScene{"pattern_twice", scene({"--frames", "0-3", "-o", "out_%d_%d.png"}), "exactly one"},
        BadScene{"pattern_stray_percent", scene({"--frames", "0-3", "-o", "out_%s_%d.png"}), "%"},
        BadScene{"depth_out_many_frames",
                 scene({"--frames", "0-3", "--shading", "depth", "--depth-out", "d.f32", "-o", "f%d.png"}),
                 "--depth-out"},
        BadScene{"camera_with_eye", scene({"--camera", "0", "--eye", "1,2,3"}), "--camera"},
        BadScene{"texture_option", scene({"--texture", "t.png"}), "--texture"},
        BadScene{"cull_option", scene({"--cull", "back"}), "--cull"},
        BadScene{"blend_option", scene({"--blend", "alpha"}), "--blend"},
        BadScene{"clip_space", scene({"--clip-space"}), "--clip-space"},
        BadScene{"camera_for_obj", {"render", "cube", "--camera", "0", "-o", "o.png"}, "--camera"},
        BadScene{"frames_for_obj", {"render", "cube", "--frames", "0-2", "-o", "o%d.png"}, "--frames"},
        BadScene{"depth_mode_for_obj", {"render", "cube", "--depth-mode", "standard"}, "--depth-mode"},
        BadScene{"shadows_word", scene({"--shadows", "yes"}), "--shadows"},
        BadScene{"shadows_for_obj", {"render", "cube", "--shadows", "on"}, "--shadows"},
        BadScene{"fog_word", scene({"--fog", "thick"}), "--fog"},
        BadScene{"fog_start_word", scene({"--fog", "linear", "--fog-end", "5", "--fog-start", "near"}), "--fog-start"},
        BadScene{"fog_end_not_past_start", scene({"--fog", "linear", "--fog-start", "5", "--fog-end", "5"}), "--fog-end"},
        BadScene{"fog_linear_without_end", scene({"--fog", "linear"}), "--fog-end"},
        BadScene{"fog_density_negative", scene({"--fog", "exp", "--fog-density", "-1"}), "--fog-density"},
        BadScene{"fog_density_nan", scene({"--fog", "exp2", "--fog-density", "nan"}), "--fog-density"},
        BadScene{"fog_density_for_linear", scene({"--fog", "linear", "--fog-end", "9", "--fog-density", "1"}),
                 "--fog-density"},
        BadScene{"fog_color_range", scene({"--fog", "exp", "--fog-color", "2,0,0"}), "--fog-color"},
        BadScene{"fog_color_short", scene({"--fog", "exp", "--fog-color", "0.5,0.5"}), "--fog-color"},
        BadScene{"fog_color_without_fog", scene({"--fog-color", "0.5,0.5,0.5"}), "--fog-color"},
        BadScene{"fog_for_obj", {"render", "cube", "--fog", "exp"}, "--fog"},
        BadScene{"motion_blur_even", scene({"--motion-blur", "4"}), "--motion-blur"},
        BadScene{"motion_blur_one", scene({"--motion-blur", "1"}), "--motion-blur"},
        BadScene{"motion_blur_word", scene({"--motion-blur", "many"}), "--motion-blur"},
        BadScene{"shutter_negative", scene({"--motion-blur", "5", "--shutter", "-0.1"}), "--shutter"},
        BadScene{"shutter_inf", scene({"--motion-blur", "5", "--shutter", "inf"}), "--shutter"},
        BadScene{"shutter_without_blur", scene({"--shutter", "0.1"}), "--shutter"},
        BadScene{"motion_blur_for_obj", {"render", "cube", "--motion-blur", "3"}, "--motion-blur"},
        BadScene{"missing_scene", scene({"-o", "out.png"}), "scene.gltf", kRuntimeError}),
    [](const auto& info) { return std::string(info.param.label); });

// --- rendering ----------------------------------------------------------------------------------

TEST_F(RenderScene, EverySharedSampleRenders) {
  REQUIRE_SCENES();
  // Every mode on the small samples; the helmet (5 large JPEG textures to decode) once.
  std::vector<std::pair<std::string, std::string>> runs{{"DamagedHelmet/DamagedHelmet.gltf", "phong"}};
  for (const char* model : {"Box/Box.gltf", "BoxTextured/BoxTextured.gltf"})
    for (const char* shading : {"phong", "gouraud", "unlit", "texture", "normal", "depth", "id", "flat"})
      runs.push_back({model, shading});
  for (const auto& [model, shading] : runs) {
      const RunResult r = run({"render", sample(model).string(), "--size", "96x64", "--shading", shading, "-o", "out.png"});
      ASSERT_EQ(r.exitCode, 0) << model << " " << shading << ": " << r.err;
      const RgbImage image = readPng(dir / "out.png");
      ASSERT_EQ(image.width, 96);
      ASSERT_EQ(image.height, 64);
      EXPECT_GT(image.countNot(0, 0, 0), 96u * 64u / 50u) << model << " " << shading << " is (almost) empty";
    }
}

TEST_F(RenderScene, StatsReportTheFlattening) {
  REQUIRE_SCENES();
  const RunResult r = run({"render", sample("Box/Box.gltf").string(), "--size", "64x64", "--stats", "-o", "b.png"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("\"scene_draws\":1"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"scene_culled\":0"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"scene_state_changes\":2"), std::string::npos) << r.out;  // one pipeline, one material
  EXPECT_NE(r.out.find("\"triangles\":12"), std::string::npos) << r.out;
  // Looking away from the box culls it.
  const RunResult away = run({"render", sample("Box/Box.gltf").string(), "--size", "64x64", "--stats", "--eye",
                              "0,0,5", "--target", "0,0,10", "-o", "b.png"});
  ASSERT_EQ(away.exitCode, 0) << away.err;
  EXPECT_NE(away.out.find("\"scene_culled\":1"), std::string::npos) << away.out;
  EXPECT_NE(away.out.find("\"scene_draws\":0"), std::string::npos) << away.out;
}

TEST_F(RenderScene, FramesWriteNumberedFilesWithPlainProgressLines) {
  REQUIRE_SCENES();
  const RunResult r = run({"render", sample("Box/Box.gltf").string(), "--size", "32x32", "--frames", "3-5", "--fps",
                           "10", "-o", "f_%03d.png"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(listDirectory(dir), (std::vector<std::string>{"f_003.png", "f_004.png", "f_005.png"}));
  // stderr is a pipe here, so one plain line per frame instead of a bar.
  EXPECT_NE(r.err.find("frame 4 (2/3) -> f_004.png"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find('\r'), std::string::npos);
  // The box is not animated: every frame is the same image.
  EXPECT_EQ(readFile(dir / "f_003.png"), readFile(dir / "f_005.png"));
}

TEST_F(RenderScene, DefaultSequenceNameAndOneFrameWithoutPattern) {
  REQUIRE_SCENES();
  ASSERT_EQ(run({"render", sample("Box/Box.gltf").string(), "--size", "16x16", "--frames", "0-1"}).exitCode, 0);
  EXPECT_EQ(listDirectory(dir), (std::vector<std::string>{"Box_0000.png", "Box_0001.png"}));
  ASSERT_EQ(run({"render", sample("Box/Box.gltf").string(), "--size", "16x16", "--frames", "7", "-o", "one.png"}).exitCode,
            0);
  EXPECT_TRUE(fs::exists(dir / "one.png"));
}

TEST_F(RenderScene, DepthModesAgreeOnAnOrdinaryScene) {
  REQUIRE_SCENES();
  const std::string box = sample("Box/Box.gltf").string();
  ASSERT_EQ(run({"render", box, "--size", "64x64", "--shading", "id", "-o", "r.png"}).exitCode, 0);
  ASSERT_EQ(run({"render", box, "--size", "64x64", "--shading", "id", "--depth-mode", "standard", "-o", "s.png"}).exitCode,
            0);
  EXPECT_EQ(readPng(dir / "r.png").rgb, readPng(dir / "s.png").rgb);
}

TEST_F(RenderScene, ExistingOptionsKeepWorking) {
  REQUIRE_SCENES();
  const std::string helmet = sample("BoxTextured/BoxTextured.gltf").string();
  const RunResult r = run({"render", helmet, "--size", "64x48", "--msaa", "4", "--threads", "1", "-o", "h.exr"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir / "h.exr"));
  // Bit-identical for any thread count.
  ASSERT_EQ(run({"render", helmet, "--size", "64x48", "--threads", "1", "-o", "a.png"}).exitCode, 0);
  ASSERT_EQ(run({"render", helmet, "--size", "64x48", "--threads", "3", "-o", "b.png"}).exitCode, 0);
  EXPECT_EQ(readFile(dir / "a.png"), readFile(dir / "b.png"));
}

TEST_F(RenderScene, CameraOutOfRangeNamesTheCount) {
  REQUIRE_SCENES();
  const RunResult r = run({"render", sample("Box/Box.gltf").string(), "--camera", "2", "-o", "x.png"});
  EXPECT_EQ(r.exitCode, kUsageError);
  EXPECT_NE(r.err.find("no cameras"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "x.png"));
}

}  // namespace
}  // namespace softgpu::clitest

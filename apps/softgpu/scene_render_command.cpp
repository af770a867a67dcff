// `softgpu render` for glTF scenes: options -> SceneRenderSettings, then per frame pose,
// camera, render and write (scene_render_command.hpp).
#include "scene_render_command.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "atomic_file.hpp"
#include "softgpu/device.hpp"
#include "softgpu/io/image_file.hpp"
#include "softgpu/render/environment.hpp"
#include "softgpu/render/motion_blur.hpp"
#include "softgpu/render/scene_flattening.hpp"
#include "softgpu/render/scene_renderer.hpp"
#include "softgpu/scene/animation.hpp"
#include "softgpu/scene/gltf_loader.hpp"
#include "stats_json.hpp"

namespace softgpu::cli {
namespace {

namespace fs = std::filesystem;

constexpr int kMaxCameraIndex = 1'000'000;
constexpr float kMaxTime = 1e7f;  // seconds; far beyond any animation, still exact to ~1 ms
constexpr float kMaxFps = 10'000.0f;

constexpr std::array<Choice<DepthMode>, 2> kDepthModeChoices{
    {{"reverse", DepthMode::Reverse}, {"standard", DepthMode::Standard}}};
constexpr std::array<Choice<render::ToneMapOperator>, 3> kToneMapChoices{{{"aces", render::ToneMapOperator::AcesHill},
                                                                          {"neutral", render::ToneMapOperator::KhronosPbrNeutral},
                                                                          {"none", render::ToneMapOperator::None}}};
constexpr float kMaxExposure = 1e6f;

/// The environment of --env (empty: the built-in sky), prefiltered once per process: building
/// one takes about a second, and every frame and renderer of the run shares it.
const render::Environment& sharedEnvironment(const std::string& path) {
  static std::map<std::string, render::Environment> cache;
  auto it = cache.find(path);
  if (it != cache.end()) return it->second;
  if (!path.empty() && !fs::is_regular_file(path))
    throw CLI::ValidationError("--env", path + ": no such file (expected an equirectangular .hdr or .exr image)");
  render::Environment environment = [&] {
    if (path.empty()) return render::Environment::defaultSky();
    try {
      return render::Environment::fromFile(path);
    } catch (const std::exception& e) {
      throw CLI::ValidationError("--env", e.what());
    }
  }();
  return cache.emplace(path, std::move(environment)).first->second;
}

constexpr std::array<Choice<FogMode>, 4> kFogChoices{
    {{"none", FogMode::None}, {"linear", FogMode::Linear}, {"exp", FogMode::Exp}, {"exp2", FogMode::Exp2}}};
constexpr float kMaxFogDistance = 1e30f;
constexpr int kMaxMotionBlurSamples = 1025;

int parseMotionBlurSamples(std::string_view text) {
  const int n = parseIntBetween(text, 3, kMaxMotionBlurSamples);
  if (n % 2 == 0) throw std::invalid_argument("expected an odd number of samples (Simpson's rule), got " + std::string(text));
  return n;
}

double parseShutter(std::string_view text) {
  const float s = parseFloatBetween(text, -1.0f, kMaxTime);
  if (s < 0.0f) throw std::invalid_argument("expected a shutter of at least 0 seconds, got '" + std::string(text) + "'");
  return s;
}

/// The scene's fog from the options; the fog parameters need the fog mode that reads them.
FogSettings sceneFog(const RenderOptions& o) {
  FogSettings fog;
  fog.mode = o.fogMode;
  const bool linear = o.fogMode == FogMode::Linear, exponential = o.fogMode == FogMode::Exp || o.fogMode == FogMode::Exp2;
  if (o.fogStart && !linear) throw CLI::ValidationError("--fog-start", "needs --fog linear");
  if (o.fogEnd && !linear) throw CLI::ValidationError("--fog-end", "needs --fog linear");
  if (o.fogDensity && !exponential) throw CLI::ValidationError("--fog-density", "needs --fog exp or exp2");
  if (o.fogColor && o.fogMode == FogMode::None) throw CLI::ValidationError("--fog-color", "needs --fog");
  if (linear && !o.fogEnd) throw CLI::ValidationError("--fog", "linear needs --fog-end (and optionally --fog-start, default 0)");
  fog.start = o.fogStart.value_or(0.0f);
  fog.end = o.fogEnd.value_or(1.0f);
  if (linear && !(fog.end > fog.start))
    throw CLI::ValidationError("--fog-end", "must be greater than --fog-start (" + std::to_string(fog.start) + "), got " +
                                                std::to_string(fog.end));
  fog.density = o.fogDensity.value_or(1.0f);
  fog.color = o.fogColor.value_or(vec3{0.5f});
  return fog;
}

template <class Out, class Parse>
void addParsed(CLI::App& cmd, const std::string& name, Out& out, Parse parse, const std::string& typeName,
               const std::string& help) {
  cmd.add_option_function<std::string>(name, [&out, parse](const std::string& value) { out = parse(value); }, help)
      ->check(validatorFor([parse](std::string_view value) { parse(value); }))
      ->type_name(typeName);
}

/// Options of the OBJ path that a glTF scene's materials decide instead.
void rejectMeshOnlyOptions(const RenderOptions& o) {
  const MeshRenderSettings defaults;
  const auto meshOnly = [](const char* option, const std::string& why) {
    throw CLI::ValidationError(option, "applies to OBJ models and built-ins, not glTF scenes: " + why);
  };
  if (!o.texture.empty()) meshOnly("--texture", "the scene's materials name their textures");
  if (o.settings.clipSpace) meshOnly("--clip-space", "a scene has cameras");
  if (o.settings.cull != defaults.cull) meshOnly("--cull", "each material's doubleSided decides back-face culling");
  if (o.settings.blend != defaults.blend) meshOnly("--blend", "each material's alphaMode decides blending");
  if (o.settings.opacity != defaults.opacity) meshOnly("--opacity", "the materials give alpha");
  if (o.settings.color != defaults.color) meshOnly("--color", "the materials give base colors");
  if (o.settings.polygonMode != defaults.polygonMode) meshOnly("--polygon-mode", "scenes draw filled triangles");
  if (!o.settings.depthTest) meshOnly("--depth-test", "scenes always test depth");
}

float parseTime(std::string_view text) {
  const float t = parseFloatBetween(text, -kMaxTime, kMaxTime);
  if (t < 0.0f) throw std::invalid_argument("expected a time of at least 0 seconds, got '" + std::string(text) + "'");
  return t;
}

bool anyCameraPart(const RenderOptions& o) { return o.eye || o.target || o.up || o.fovYDegrees || o.zNear || o.zFar; }

/// The scene's nodes posed at time t by its animations (the rest pose without animations).
std::vector<scene::Node> poseAt(const scene::Scene& s, float t) {
  if (s.animations.empty()) return s.nodes;
  scene::Scene pose;
  pose.nodes = s.nodes;
  for (const scene::Animation& a : s.animations) scene::applyAnimation(pose, a, t);
  return std::move(pose.nodes);
}

/// The view of frame `pose`: the chosen scene camera, or the framing camera.
render::SceneViewCamera frameCamera(const RenderOptions& o, const scene::Scene& s, std::span<const scene::Node> pose,
                                    const std::optional<Camera>& framing) {
  if (framing) return render::lookAtViewCamera(*framing);
  render::FlatScene flat;
  render::SceneFlattener(s).flatten({mat4{}, mat4{}, false}, flat, pose);
  const int index = o.camera.value_or(0);
  if (index >= static_cast<int>(flat.cameras.size()))
    throw CLI::ValidationError("--camera", std::to_string(index) + " is out of range: the scene has " +
                                               std::to_string(flat.cameras.size()) + " camera node" +
                                               (flat.cameras.size() == 1 ? "" : "s") + " (0.." +
                                               std::to_string(flat.cameras.size() - 1) + ")");
  render::SceneViewCamera camera = render::sceneViewCamera(s, flat.cameras[static_cast<std::size_t>(index)]);
  camera.lens.aspectRatio = 0.0f;  // the image's size decides (it follows the camera's unless --size)
  return camera;
}

/// Writes progress to stderr: a bar redrawn in place on a terminal, a line per frame otherwise.
class Progress {
 public:
  Progress(int total, bool enabled) : total_(total), enabled_(enabled), terminal_(isatty(STDERR_FILENO) == 1) {}
  void frameDone(int done, int frame, const std::string& path) const {
    if (!enabled_) return;
    if (terminal_) {
      constexpr int kWidth = 30;
      const int filled = done * kWidth / total_;
      std::cerr << "\r[" << std::string(static_cast<std::size_t>(filled), '#')
                << std::string(static_cast<std::size_t>(kWidth - filled), ' ') << "] " << done << "/" << total_
                << " frames" << (done == total_ ? "\n" : "") << std::flush;
    } else {
      std::cerr << "softgpu: frame " << frame << " (" << done << "/" << total_ << ") -> " << path << '\n';
    }
  }

 private:
  int total_;
  bool enabled_;
  bool terminal_;
};

std::size_t sceneTriangles(const scene::Scene& s) {
  std::size_t n = 0;
  render::FlatScene flat;
  render::SceneFlattener(s).flatten({mat4{}, mat4{}, false}, flat);
  for (const auto* list : {&flat.opaque, &flat.transparent})
    for (const render::DrawItem& d : *list) n += d.triangleCount;
  return n;
}

}  // namespace

void addSceneOptions(CLI::App& cmd, RenderOptions& o) {
  addParsed(
      cmd, "--camera", o.camera, [](std::string_view v) { return parseIntBetween(v, 0, kMaxCameraIndex); }, "N",
      "glTF scenes: look through the N-th camera node of the depth-first walk (default 0, the first; scenes "
      "without cameras are framed like OBJ models)");
  CLI::Option* time = cmd.add_option_function<std::string>(
                             "--time", [&o](const std::string& v) { o.time = parseTime(v); },
                             "glTF scenes: sample the animations at T seconds, T >= 0 (default 0)")
                          ->check(validatorFor([](std::string_view v) { parseTime(v); }))
                          ->type_name("T");
  CLI::Option* frames =
      cmd.add_option_function<std::string>(
             "--frames", [&o](const std::string& v) { o.frames = parseFrameRange(v); },
             "glTF scenes: render frames A to B, frame f at time f / FPS, into numbered files (-o out_%04d.png; "
             "default MODEL_%04d.png)")
          ->check(validatorFor([](std::string_view v) { parseFrameRange(v); }))
          ->type_name("A-B");
  time->excludes(frames);
  addParsed(
      cmd, "--fps", o.fps, [](std::string_view v) { return parseFloatAboveUpTo(v, 0.0f, kMaxFps); }, "FPS",
      "frames per second of --frames (default 24)");
  addParsed(
      cmd, "--depth-mode", o.depthMode,
      [](std::string_view v) { return parseChoice<DepthMode>(v, kDepthModeChoices); }, "reverse|standard",
      "glTF scenes: reverse = reverse-Z, 32-bit float depth, compare greater (default); standard = 24-bit depth, "
      "compare less");
  cmd.add_option("--env", o.environment,
                 "glTF scenes, pbr shading: image-based light from an equirectangular .hdr or .exr image (default: "
                 "the built-in sky)")
      ->type_name("FILE");
  addParsed(
      cmd, "--exposure", o.exposure, [](std::string_view v) { return parseFloatAboveUpTo(v, 0.0f, kMaxExposure); },
      "E", "glTF scenes, pbr shading: linear exposure multiplier before tone mapping, > 0 (default 1)");
  addParsed(
      cmd, "--tone-map", o.toneMap,
      [](std::string_view v) { return parseChoice<render::ToneMapOperator>(v, kToneMapChoices); }, "aces|neutral|none",
      "glTF scenes, pbr shading: tone curve (default neutral = Khronos PBR Neutral; aces = Hill's ACES fit; none = "
      "clamp)");
  addParsed(
      cmd, "--shadows", o.shadows, [](std::string_view v) { return parseOnOff(v); }, "on|off",
      "glTF scenes, pbr, phong and flat shading: shadow map of the scene's first light (default on when the scene has "
      "a KHR_lights_punctual light; on without one shadows the default --light light in phong and flat)");
  addParsed(
      cmd, "--fog", o.fogMode, [](std::string_view v) { return parseChoice<FogMode>(v, kFogChoices); },
      "none|linear|exp|exp2", "glTF scenes, lit modes (pbr, phong, flat, gouraud): fog over the distance to the eye (default none)");
  addParsed(
      cmd, "--fog-start", o.fogStart, [](std::string_view v) { return parseFloatBetween(v, -kMaxFogDistance, kMaxFogDistance); },
      "D", "--fog linear: no fog up to distance D (default 0)");
  addParsed(
      cmd, "--fog-end", o.fogEnd, [](std::string_view v) { return parseFloatBetween(v, -kMaxFogDistance, kMaxFogDistance); },
      "D", "--fog linear: only fog from distance D on (required, > --fog-start)");
  addParsed(
      cmd, "--fog-density", o.fogDensity,
      [](std::string_view v) {
        const float d = parseFloatBetween(v, -1.0f, kMaxFogDistance);
        if (d < 0.0f) throw std::invalid_argument("expected a density of at least 0, got '" + std::string(v) + "'");
        return d;
      },
      "K", "--fog exp|exp2: density per unit of distance, >= 0 (default 1)");
  addParsed(
      cmd, "--fog-color", o.fogColor, [](std::string_view v) { return parseColor(v); }, "R,G,B",
      "fog color, each channel 0 to 1 (default 0.5,0.5,0.5)");
  addParsed(
      cmd, "--motion-blur", o.motionBlurSamples, [](std::string_view v) { return parseMotionBlurSamples(v); },
      "SAMPLES", "glTF scenes: average SAMPLES sub-frames (odd, 3 to 1025) over [t, t + S] with Simpson's rule");
  addParsed(
      cmd, "--shutter", o.shutter, [](std::string_view v) { return parseShutter(v); }, "S",
      "--motion-blur: shutter interval in seconds, S >= 0 (default 0.5 / FPS with --frames, else 1 / 48)");
}

int runSceneRender(const RenderOptions& o) {
  rejectMeshOnlyOptions(o);
  if (o.camera && anyCameraPart(o))
    throw CLI::ValidationError("--camera", "picks a scene camera; --eye, --target, --up, --fov, --near and --far "
                                           "frame the scene instead, so give one or the other");
  if (!o.depthOut.empty() && o.settings.shading != ShadingMode::Depth)
    throw CLI::ValidationError("--depth-out", "needs --shading depth");
  if (o.fps != 24.0f && !o.frames) throw CLI::ValidationError("--fps", "needs --frames");
  const bool pbr = o.pbrShading.value_or(true);
  if (!pbr) {
    const auto pbrOnly = [](const char* option) { throw CLI::ValidationError(option, "needs --shading pbr"); };
    if (!o.environment.empty()) pbrOnly("--env");
    if (o.exposure) pbrOnly("--exposure");
    if (o.toneMap) pbrOnly("--tone-map");
  }
  if (o.shutter && !o.motionBlurSamples) throw CLI::ValidationError("--shutter", "needs --motion-blur");
  const FogSettings fog = sceneFog(o);
  const FrameRange range = o.frames.value_or(FrameRange{0, 0});
  const bool sequence = o.frames.has_value();
  if (!o.depthOut.empty() && range.count() > 1)
    throw CLI::ValidationError("--depth-out", "writes one frame's depth; --frames gives " +
                                                  std::to_string(range.count()));

  // Output: one file, or a pattern with a frame number for a sequence.
  std::string pattern = o.output;
  if (pattern.empty())
    pattern = fs::path(o.model).filename().replace_extension(sequence ? "" : ".png").string() +
              (sequence ? "_%04d.png" : "");
  const bool numbered = sequence && (range.count() > 1 || hasFramePattern(pattern));
  if (numbered) {
    try {
      checkFramePattern(pattern);
    } catch (const std::invalid_argument& e) {
      throw CLI::ValidationError("--output", e.what());
    }
  }
  const auto pathOf = [&](int frame) { return fs::path(numbered ? formatFramePath(pattern, frame) : pattern); };
  ImageOutputFormat outputFormat{};
  try {
    outputFormat = imageOutputFormatFor(pathOf(range.first));
  } catch (const IoError& e) {
    throw CLI::ValidationError("--output", e.what());
  }
  if (!o.depthOut.empty() && fs::path(o.depthOut).lexically_normal() == pathOf(range.first).lexically_normal())
    throw CLI::ValidationError("--depth-out", o.depthOut + " is also the image output");

  std::vector<std::string> warnings;
  const scene::Scene s = scene::loadGltf(o.model, warnings);
  for (const std::string& w : warnings) std::cerr << "softgpu: warning: " << w << '\n';

  // The camera: a scene camera unless the command line frames the scene or it has none.
  render::FlatScene rest;
  render::SceneFlattener(s).flatten({mat4{}, mat4{}, false}, rest);
  std::optional<Camera> framing;
  if (anyCameraPart(o) || (rest.cameras.empty() && !o.camera)) {
    const Bounds bounds = render::sceneBounds(s);
    if (!(bounds.min.x <= bounds.max.x))
      throw std::runtime_error("cannot frame " + o.model + ": its default scene draws nothing");
    framing = resolveCamera(o, bounds);
  } else if (o.camera && rest.cameras.empty()) {
    throw CLI::ValidationError("--camera", "the scene " + o.model + " has no cameras");
  } else if (o.camera && *o.camera >= static_cast<int>(rest.cameras.size())) {
    throw CLI::ValidationError("--camera", std::to_string(*o.camera) + " is out of range: the scene has " +
                                               std::to_string(rest.cameras.size()) + " camera node" +
                                               (rest.cameras.size() == 1 ? "" : "s") + " (0.." +
                                               std::to_string(rest.cameras.size() - 1) + ")");
  }

  render::SceneRenderSettings settings;
  settings.shading = o.settings.shading;
  settings.depthMode = o.depthMode.value_or(DepthMode::Reverse);
  settings.samples = o.settings.samples;
  settings.keepDepth = !o.depthOut.empty();  // nothing else reads it
  settings.background = o.settings.background;
  settings.lightDir = o.settings.lightDir;
  settings.pbr.enabled = pbr;
  if (pbr) {
    settings.pbr.environment = &sharedEnvironment(o.environment);
    settings.pbr.exposure = o.exposure.value_or(1.0f);
    settings.pbr.toneMap = o.toneMap.value_or(render::ToneMapOperator::KhronosPbrNeutral);
  }
  if (o.shadows) settings.shadows = *o.shadows ? render::SceneRenderSettings::Shadows::On : render::SceneRenderSettings::Shadows::Off;
  settings.fog = fog;
  if (o.size) {
    settings.width = o.size->width;
    settings.height = o.size->height;
  } else if (!framing) {
    // The scene camera's aspect ratio, when it gives one, shapes the default image.
    const float aspect = s.cameras[static_cast<std::size_t>(rest.cameras[static_cast<std::size_t>(o.camera.value_or(0))].camera)].aspectRatio;
    if (aspect > 0.0f && std::isfinite(aspect))
      settings.height = std::clamp(static_cast<int>(std::lround(settings.width / aspect)), 1, kMaxSide);
  }

  Device device{DeviceOptions{.threads = o.threads, .hiddenSurfaceRemoval = o.hiddenSurfaceRemoval}};
  render::SceneRenderer renderer(device, s, settings);
  const std::size_t triangles = sceneTriangles(s);
  const Progress progress(range.count(), sequence);
  std::ostream& log = o.stats ? std::cerr : std::cout;
  const std::string size = std::to_string(settings.width) + "x" + std::to_string(settings.height);

  // Motion blur: sub-frames posed and framed at times across [t, t + S], Simpson-weighted.
  std::optional<MotionBlur> blur;
  Image blurred;
  if (o.motionBlurSamples) {
    const double shutter = o.shutter.value_or(sequence ? 0.5 / o.fps : 1.0 / 48.0);
    blur.emplace(settings.width, settings.height, MotionBlurSettings{.samples = *o.motionBlurSamples, .shutter = shutter});
    blurred = Image(Format::RGBA8_UNORM, settings.width, settings.height);
  }
  const auto renderAt = [&](float t) -> const Image& {
    if (!blur) {
      const std::vector<scene::Node> pose = poseAt(s, t);
      renderer.renderFrame(frameCamera(o, s, pose, framing), pose);
      return renderer.color();
    }
    const Image& sum = blur->render(t, [&](double time) -> const Image& {
      const std::vector<scene::Node> pose = poseAt(s, static_cast<float>(time));
      renderer.renderFrame(frameCamera(o, s, pose, framing), pose);
      return renderer.color();
    });
    for (int y = 0; y < sum.height(); ++y)
      for (int x = 0; x < sum.width(); ++x) {
        vec4 c;
        std::memcpy(&c, sum.texel(x, y), sizeof c);
        encodeColor(Format::RGBA8_UNORM, c, blurred.texel(x, y));
      }
    return blurred;
  };

  for (int frame = range.first; frame <= range.last; ++frame) {
    const float t = sequence ? static_cast<float>(frame) / o.fps : o.time.value_or(0.0f);
    std::vector<double> frameMs;
    std::vector<StageTimings> stageMs;
    const Image* frameColor = nullptr;
    for (int i = 0; i <= o.repeat; ++i) {
      const auto start = std::chrono::steady_clock::now();
      frameColor = &renderAt(t);
      const auto end = std::chrono::steady_clock::now();
      // With --repeat the first frame only warms up, as for meshes.
      if (i == 0 && o.repeat > 0) continue;
      frameMs.push_back(std::chrono::duration<double, std::milli>(end - start).count());
      stageMs.push_back(renderer.stageTimings());
    }
    const fs::path output = pathOf(frame);
    AtomicFile image(output);
    image.write(encodeImage(*frameColor, outputFormat, output, {.pngBits = o.pngBits, .alpha = false}));
    std::optional<AtomicFile> depth;
    if (!o.depthOut.empty()) {
      const std::vector<float> values = renderer.depth().readFloats();
      depth.emplace(o.depthOut);
      depth->write(std::as_bytes(std::span(values)));
    }
    image.commit();
    if (depth) depth->commit();
    progress.frameDone(frame - range.first + 1, frame, output.string());
    if (!sequence) log << "wrote " << output.string() << " (" << size << ")\n";
    if (depth) log << "wrote " << o.depthOut << " (" << size << " float32 depth)\n";
    if (o.stats)
      std::cout << formatStatsJson({.frameMs = frameMs,
                                    .stageMs = stageMs,
                                    .width = settings.width,
                                    .height = settings.height,
                                    .triangles = triangles,
                                    .threads = device.threadCount(),
                                    .shading = pbr ? std::string_view("pbr") : shadingModeName(settings.shading),
                                    .statistics = renderer.statistics(),
                                    .scene = &renderer.sceneStatistics(),
                                    .frame = sequence ? frame : -1})
                << '\n';
  }
  if (sequence)
    log << "wrote " << range.count() << " frame" << (range.count() == 1 ? "" : "s") << " " << pathOf(range.first).string()
        << (range.count() > 1 ? " .. " + pathOf(range.last).string() : std::string()) << " (" << size << ")\n";
  return 0;
}

}  // namespace softgpu::cli

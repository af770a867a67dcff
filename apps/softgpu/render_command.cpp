// `softgpu render`: options -> MeshRenderSettings, then load, render, time and write.
#include "render_command.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <limits>
#include <map>
#include <numbers>
#include <span>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "atomic_file.hpp"
#include "model_source.hpp"
#include "scene_render_command.hpp"
#include "softgpu/device.hpp"
#include "softgpu/io/image_file.hpp"
#include "softgpu/math/condition.hpp"
#include "softgpu/math/projection.hpp"
#include "stats_json.hpp"

namespace softgpu::cli {
namespace {

namespace fs = std::filesystem;

constexpr int kMaxThreads = 1024;
constexpr int kMaxRepeat = 1'000'000;
constexpr float kInfinity = std::numeric_limits<float>::infinity();

std::span<const Choice<ShadingMode>> shadingChoices() {
  // Built from the library's names, so the CLI accepts exactly what the renderer calls its modes.
  static const std::array<Choice<ShadingMode>, 8> choices = [] {
    const std::array modes{ShadingMode::Phong,  ShadingMode::Gouraud, ShadingMode::Flat, ShadingMode::Unlit,
                           ShadingMode::Normal, ShadingMode::Depth,   ShadingMode::Id,   ShadingMode::Texture};
    std::array<Choice<ShadingMode>, 8> table{};
    for (std::size_t i = 0; i < table.size(); ++i) table[i] = {shadingModeName(modes[i]), modes[i]};
    return table;
  }();
  return choices;
}

constexpr std::array<Choice<int>, 5> kMsaaChoices{{{"1", 1}, {"2", 2}, {"4", 4}, {"8", 8}, {"16", 16}}};

constexpr std::array<Choice<BlendMode>, 3> kBlendChoices{
    {{"off", BlendMode::Off}, {"alpha", BlendMode::Alpha}, {"additive", BlendMode::Additive}}};
constexpr std::array<Choice<int>, 2> kPngBitsChoices{{{"8", 8}, {"16", 16}}};

constexpr std::array<Choice<CullMode>, 3> kCullChoices{
    {{"none", CullMode::None}, {"back", CullMode::Back}, {"front", CullMode::Front}}};

constexpr std::array<Choice<PolygonMode>, 3> kPolygonModeChoices{
    {{"fill", PolygonMode::Fill}, {"line", PolygonMode::Line}, {"point", PolygonMode::Point}}};

template <class Names> std::string joined(const Names& names, std::string_view separator) {
  std::string list;
  for (std::string_view name : names) {
    if (!list.empty()) list += separator;
    list += name;
  }
  return list;
}

std::string text(float value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

std::string text(const vec3& v) { return text(v.x) + "," + text(v.y) + "," + text(v.z); }

/// Adds an option whose value `parse` checks while CLI11 parses (so a bad one is a usage error
/// naming the option) and whose parsed value goes to `out`.
template <class Out, class Parse>
CLI::Option* addParsedOption(CLI::App& cmd, const std::string& name, Out& out, Parse parse,
                             const std::string& typeName, const std::string& help) {
  return cmd
      .add_option_function<std::string>(
          name, [&out, parse](const std::string& value) { out = parse(value); }, help)
      ->check(validatorFor([parse](std::string_view value) { parse(value); }))
      ->type_name(typeName);
}

fs::path outputPath(const RenderOptions& o) {
  if (!o.output.empty()) return o.output;
  // The model's name without its directory: output lands where we run, as a compiler's does.
  return o.model.empty() ? fs::path("teapot.png") : fs::path(o.model).filename().replace_extension(".png");
}

}  // namespace

Camera resolveCamera(const RenderOptions& o, const Bounds& bounds) {
  Camera camera = frameBounds(bounds);
  if (o.eye) camera.eye = *o.eye;
  if (o.target) camera.target = *o.target;
  if (o.up) camera.up = *o.up;
  if (o.fovYDegrees) camera.fovYDegrees = *o.fovYDegrees;
  if (o.zNear) camera.zNear = *o.zNear;
  if (o.zFar) camera.zFar = *o.zFar;

  if (!(camera.zNear > 0.0f))
    throw CLI::ValidationError("--near",
                               "the model has no extent, so the default near plane is 0: give --near and --far");
  if (!(camera.zFar > camera.zNear)) {
    // Name the option the user gave: the other plane is the model's default.
    throw CLI::ValidationError(o.zFar ? "--far" : "--near", "the far plane " + text(camera.zFar) +
                                                                 " must be farther than the near plane " +
                                                                 text(camera.zNear));
  }
  const vec3 view = camera.target - camera.eye;
  if (view == vec3{0.0f})
    throw CLI::ValidationError(o.eye ? "--eye" : "--target", "the eye " + text(camera.eye) + " is at the target");
  // lookAt needs a side vector cross(view, up); below this sine of the angle between the two
  // it is mostly float rounding, and the picture would turn arbitrarily.
  constexpr float kMinSine = 1e-5f;
  if (!(length(cross(normalize(view), normalize(camera.up))) > kMinSine))
    throw CLI::ValidationError("--up", "the up direction " + text(camera.up) + " is parallel to the view direction " +
                                           text(view));
  return camera;
}

namespace {

/// Warns when the camera's view-projection matrix stretches some direction far more than
/// another: float rounding of positions is then amplified by that ratio, so 1e5 leaves fewer
/// than about two correct digits (1e5 x 2^-24 ~ 0.6%) of the least-stretched coordinate.
void warnIfIllConditioned(const Camera& camera, int width, int height) {
  constexpr double kWorstCondition = 1e5;
  const auto d = [](const vec3& v) { return dvec3(v); };
  const dmat4 viewProjection =
      perspective<double>(camera.fovYDegrees * std::numbers::pi / 180.0, double(width) / height, camera.zNear,
                          camera.zFar) *
      lookAt(d(camera.eye), d(camera.target), d(camera.up));
  const double condition = conditionNumber(viewProjection);
  if (condition > kWorstCondition)
    std::cerr << "softgpu: warning: the camera's view-projection matrix is badly conditioned (condition number "
              << condition << "), so vertex positions lose precision; is --fov very small?\n";
}

/// Wall time and stage times of each measured frame.
struct FrameTimes {
  std::vector<double> frameMs;
  std::vector<StageTimings> stageMs;
};

FrameTimes renderTimedFrames(MeshRenderer& renderer, int repeat) {
  FrameTimes times;
  const auto timeFrame = [&renderer, &times] {
    const auto start = std::chrono::steady_clock::now();
    renderer.renderFrame();
    const auto end = std::chrono::steady_clock::now();
    times.frameMs.push_back(std::chrono::duration<double, std::milli>(end - start).count());
    times.stageMs.push_back(renderer.stageTimings());
  };
  timeFrame();
  // The first frame warms caches and the thread pool; it is the measurement only if it is alone.
  if (repeat == 0) return times;
  times.frameMs.clear();
  times.stageMs.clear();
  times.frameMs.reserve(static_cast<std::size_t>(repeat));
  times.stageMs.reserve(static_cast<std::size_t>(repeat));
  for (int i = 0; i < repeat; ++i) timeFrame();
  return times;
}

std::span<const std::byte> depthBytes(const std::vector<float>& depth) {
  // The depth file is specified as little-endian float32, which is the in-memory layout here.
  static_assert(std::endian::native == std::endian::little);
  return std::as_bytes(std::span(depth));
}

}  // namespace

CLI::App& addRenderCommand(CLI::App& app, RenderOptions& o) {
  const MeshRenderSettings defaults;
  CLI::App& cmd = *app.add_subcommand("render", "Render a mesh or a glTF scene to an image");
  cmd.add_option("model", o.model,
                 "OBJ file, glTF scene (.gltf or .glb), or a built-in model when no such file exists: " + builtinNameList() +
                     " (default: the teapot)")
      ->type_name("MODEL");
  cmd.add_option("-o,--output", o.output,
                 "output image, by extension: .png (8-bit RGB) or .exr (float RGB) (default: MODEL's name with .png, "
                 "in the current directory)")
      ->type_name("FILE");
  addParsedOption(
      cmd, "--png-bits", o.pngBits,
      [](std::string_view value) { return parseChoice<int>(value, kPngBitsChoices); },
      "8|16", "bits per channel of a PNG output (default 8)");
  addParsedOption(cmd, "--size", o.size, parseSize, "WxH",
                  "image size (default " + std::to_string(defaults.width) + "x" + std::to_string(defaults.height) +
                      ")");

  // Without camera options the camera frames the model; each one replaces just its part.
  const std::vector<CLI::Option*> camera{
      addParsedOption(cmd, "--eye", o.eye, parseVec3, "X,Y,Z",
                      "camera position (default: the bounding box center + (0, 0, 2.5 r), r = half its diagonal)"),
      addParsedOption(cmd, "--target", o.target, parseVec3, "X,Y,Z",
                      "point looked at (default: the bounding box center)"),
      addParsedOption(cmd, "--up", o.up, parseDirection, "X,Y,Z", "camera up direction (default 0,1,0)"),
      addParsedOption(
          cmd, "--fov", o.fovYDegrees, [](std::string_view value) { return parseFloatBetween(value, 0.0f, 180.0f); },
          "DEG", "vertical field of view in degrees (default 45)"),
      addParsedOption(
          cmd, "--near", o.zNear, [](std::string_view value) { return parseFloatBetween(value, 0.0f, kInfinity); },
          "N", "near plane distance, > 0 (default 0.1 r)"),
      addParsedOption(
          cmd, "--far", o.zFar, [](std::string_view value) { return parseFloatBetween(value, 0.0f, kInfinity); },
          "F", "far plane distance, > near (default 10 r)"),
  };

  // pbr is a scene mode (SceneRenderSettings::pbr), the others are MeshRenderer's ShadingMode.
  const auto parseShading = [](std::string_view value) {
    return value == "pbr" ? std::optional<ShadingMode>() : std::optional(parseChoice(value, shadingChoices()));
  };
  cmd.add_option_function<std::string>(
         "--shading",
         [&o, parseShading](const std::string& value) {
           const std::optional<ShadingMode> mode = parseShading(value);
           o.pbrShading = !mode;
           if (mode) o.settings.shading = *mode;
         },
         "shading mode (default pbr for glTF scenes, " + std::string(shadingModeName(defaults.shading)) +
             " for OBJ models); pbr is glTF only; id writes triangle index + 1 as 24-bit RGB, depth a gray preview")
      ->check(validatorFor([parseShading](std::string_view value) { parseShading(value); }))
      ->type_name("pbr|" + joined(choiceNames(shadingChoices()), "|"));
  addParsedOption(
      cmd, "--cull", o.settings.cull,
      [](std::string_view value) { return parseChoice<CullMode>(value, kCullChoices); }, joined(choiceNames<CullMode>(kCullChoices), "|"),
      "faces to discard (default none)");
  addParsedOption(
      cmd, "--polygon-mode", o.settings.polygonMode,
      [](std::string_view value) { return parseChoice<PolygonMode>(value, kPolygonModeChoices); },
      joined(choiceNames<PolygonMode>(kPolygonModeChoices), "|"),
      "draw triangles filled, as wireframe (line) or as their vertices (point) (default fill)");
  addParsedOption(
      cmd, "--line-width", o.settings.lineWidth,
      [](std::string_view value) { return parseFloatAboveUpTo(value, 0.0f, kMaxLineWidth); }, "W",
      "line width in pixels for --polygon-mode line, 0 < W <= " + text(kMaxLineWidth) + " (default 1)");
  addParsedOption(
      cmd, "--point-size", o.settings.pointSize,
      [](std::string_view value) { return parseFloatAboveUpTo(value, 0.0f, kMaxPointSize); }, "S",
      "point size in pixels for --polygon-mode point, 0 < S <= " + text(kMaxPointSize) + " (default 1)");
  addParsedOption(cmd, "--depth-test", o.settings.depthTest, parseOnOff, "on|off", "depth test (default on)");
  addParsedOption(
      cmd, "--blend", o.settings.blend,
      [](std::string_view value) { return parseChoice<BlendMode>(value, kBlendChoices); },
      joined(choiceNames<BlendMode>(kBlendChoices), "|"),
      "blend triangles in face order onto the background: alpha = src_alpha, one_minus_src_alpha; additive = "
      "one, one (default off); the depth test stays as set");
  addParsedOption(cmd, "--opacity", o.settings.opacity, parseUnitFloat, "A",
                  "alpha of every fragment, 0..1 (default 1); matters with --blend");
  addParsedOption(
      cmd, "--msaa", o.settings.samples,
      [](std::string_view value) { return parseChoice<int>(value, kMsaaChoices); }, "1|2|4|8|16",
      "samples per pixel, resolved (averaged) before writing (default 1)");
  addParsedOption(cmd, "--color", o.settings.color, parseColor, "R,G,B",
                  "material color, 0..1 (default " + text(defaults.color) + ")");
  addParsedOption(cmd, "--background", o.settings.background, parseColor, "R,G,B",
                  "background color, 0..1 (default " + text(defaults.background) + ")");
  addParsedOption(cmd, "--light", o.settings.lightDir, parseDirection, "X,Y,Z",
                  "view-space direction towards the light (default " + text(defaults.lightDir) + ")");
  cmd.add_option("--texture", o.texture,
                 "image file (PNG, JPEG, TGA, BMP, ...) as the model's base color texture (of the triangles whose "
                 "MTL material names no map_Kd); OBJ v = 0 is the image's bottom row. Needed by --shading "
                 "texture unless the materials name a map_Kd; phong and gouraud multiply by it")
      ->type_name("FILE");
  addParsedOption(
      cmd, "--filter", o.filter, [](std::string_view value) { return parseChoice(value, textureFilterChoices()); },
      joined(choiceNames(textureFilterChoices()), "|"),
      "texture filter (default trilinear; nearest and linear read the base level only)");
  addParsedOption(
      cmd, "--wrap", o.wrap, [](std::string_view value) { return parseChoice(value, textureWrapChoices()); },
      joined(choiceNames(textureWrapChoices()), "|"), "texture address mode for u and v (default repeat)");
  CLI::Option* clipSpace = cmd.add_flag("--clip-space", o.settings.clipSpace,
                                        "MODEL's positions are clip-space x, y, z and optional w: no camera");
  for (CLI::Option* option : camera) clipSpace->excludes(option);

  addParsedOption(
      cmd, "--threads", o.threads, [](std::string_view value) { return parseIntBetween(value, 0, kMaxThreads); },
      "N", "worker threads (default 0: one per core)");
  addParsedOption(cmd, "--hidden-surface-removal", o.hiddenSurfaceRemoval, parseOnOff, "on|off",
                  "shade only the fragments that stay visible in a tile (default on; the image is the same)");
  cmd.add_option("--depth-out", o.depthOut,
                 "with --shading depth: also write the window depth as W*H little-endian float32, row 0 = top")
      ->type_name("FILE");
  addParsedOption(
      cmd, "--repeat", o.repeat, [](std::string_view value) { return parseIntBetween(value, 0, kMaxRepeat); }, "N",
      "render N more frames after the first, which then only warms up (default 0)");
  cmd.add_flag("--stats", o.stats,
               "print one JSON line of frame times (of the repeated frames) and pipeline statistics to stdout");
  addSceneOptions(cmd, o);
  return cmd;
}

bool isSceneModel(const std::string& model) {
  std::string extension = fs::path(model).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return extension == ".gltf" || extension == ".glb";
}

int runRender(const RenderOptions& o) {
  if (isSceneModel(o.model)) return runSceneRender(o);
  // The scene options mean nothing for a single mesh: say so rather than ignore them.
  const auto sceneOnly = [](const char* option) {
    throw CLI::ValidationError(option, "applies to glTF scenes (.gltf or .glb) only");
  };
  if (o.camera) sceneOnly("--camera");
  if (o.time) sceneOnly("--time");
  if (o.frames) sceneOnly("--frames");
  if (o.depthMode) sceneOnly("--depth-mode");
  if (o.pbrShading.value_or(false)) throw CLI::ValidationError("--shading", "pbr applies to glTF scenes (.gltf or .glb) only");
  if (!o.environment.empty()) sceneOnly("--env");
  if (o.exposure) sceneOnly("--exposure");
  if (o.toneMap) sceneOnly("--tone-map");
  if (o.shadows) sceneOnly("--shadows");
  if (o.fogMode != FogMode::None || o.fogStart || o.fogEnd || o.fogDensity || o.fogColor) sceneOnly("--fog");
  if (o.motionBlurSamples || o.shutter) sceneOnly("--motion-blur");
  if (!o.depthOut.empty() && o.settings.shading != ShadingMode::Depth)
    throw CLI::ValidationError("--depth-out", "needs --shading depth");
  const fs::path output = outputPath(o);
  ImageOutputFormat outputFormat{};
  try {
    outputFormat = imageOutputFormatFor(output);
  } catch (const IoError& e) {
    throw CLI::ValidationError("--output", e.what());
  }
  if (!o.depthOut.empty() && fs::path(o.depthOut).lexically_normal() == output.lexically_normal())
    throw CLI::ValidationError("--depth-out", o.depthOut + " is also the PNG output");

  const Mesh mesh = loadModel(o.model);
  MeshRenderSettings settings = o.settings;
  settings.keepDepth = !o.depthOut.empty();  // nothing else reads it
  const bool usesTexture = settings.shading == ShadingMode::Texture || settings.shading == ShadingMode::Phong ||
                           settings.shading == ShadingMode::Flat || settings.shading == ShadingMode::Gouraud;
  const bool hasTexcoords = mesh.texcoords.size() == mesh.positions.size();
  const std::string modelName = o.model.empty() ? std::string("teapot") : o.model;
  // Each material's map_Kd is its own texture; --texture is the texture of every triangle
  // whose material names none (and of triangles without material).
  if (usesTexture && std::any_of(mesh.materials.begin(), mesh.materials.end(),
                                 [](const Material& m) { return !m.diffuseTexture.empty(); })) {
    if (!hasTexcoords) {
      std::cerr << "softgpu: warning: " << modelName
                << " has no texture coordinates (every face corner needs a vt): its materials' map_Kd are not used\n";
    } else {
      std::map<std::filesystem::path, std::shared_ptr<const Texture>> loaded;  // each file once
      settings.materialTextures.resize(mesh.materials.size());
      for (std::size_t i = 0; i < mesh.materials.size(); ++i) {
        const std::filesystem::path& file = mesh.materials[i].diffuseTexture;
        if (file.empty()) continue;
        auto& texture = loaded[file];
        if (!texture) texture = loadTextureFile(file.string());
        settings.materialTextures[i] = texture;
      }
    }
  }
  if (settings.shading == ShadingMode::Texture && o.texture.empty() && settings.materialTextures.empty())
    throw CLI::ValidationError("--shading", "texture needs --texture FILE (the model's materials name no map_Kd)");
  if (!o.texture.empty()) {
    if (usesTexture && !hasTexcoords)
      throw CLI::ValidationError("--texture", "the model " + modelName +
                                                  " has no texture coordinates (every face corner needs a vt)");
    settings.texture = loadTextureFile(o.texture);
  }
  if (!o.texture.empty() || !settings.materialTextures.empty()) settings.sampler = textureSampler(o.filter, o.wrap);
  if (o.size) {
    settings.width = o.size->width;
    settings.height = o.size->height;
  }
  if (!settings.clipSpace) {
    settings.camera = resolveCamera(o, computeBounds(mesh));
    warnIfIllConditioned(settings.camera, settings.width, settings.height);
  }

  Device device{DeviceOptions{.threads = o.threads, .hiddenSurfaceRemoval = o.hiddenSurfaceRemoval}};
  MeshRenderer renderer(device, mesh, settings);
  const FrameTimes times = renderTimedFrames(renderer, o.repeat);

  // Both files are complete on disk before either replaces its target.
  // RGB only, as lpref writes its images.
  AtomicFile image(output);
  image.write(encodeImage(renderer.color(), outputFormat, output, {.pngBits = o.pngBits, .alpha = false}));
  std::optional<AtomicFile> depth;
  if (!o.depthOut.empty()) {
    const std::vector<float> depthValues = renderer.depth().readFloats();
    depth.emplace(o.depthOut);
    depth->write(depthBytes(depthValues));
  }
  image.commit();
  if (depth) depth->commit();

  // With --stats stdout carries only the JSON line, so that it can be piped as is.
  std::ostream& log = o.stats ? std::cerr : std::cout;
  const std::string size = std::to_string(settings.width) + "x" + std::to_string(settings.height);
  log << "wrote " << output.string() << " (" << size << ")\n";
  if (depth) log << "wrote " << o.depthOut << " (" << size << " float32 depth)\n";
  if (o.stats) {
    std::cout << formatStatsJson({.frameMs = times.frameMs,
                                  .stageMs = times.stageMs,
                                  .width = settings.width,
                                  .height = settings.height,
                                  .triangles = mesh.triangleCount(),
                                  .threads = device.threadCount(),
                                  .shading = shadingModeName(settings.shading),
                                  .statistics = renderer.statistics()})
              << '\n';
  }
  return 0;
}

}  // namespace softgpu::cli

// Wavefront MTL files -> Materials. Statements follow the MTL specification (Wavefront
// "Advanced Visualizer" manual, appendix B1 "Material Library File (.mtl)"): one per line,
// `#` comments, `newmtl` starting a material, then its statements. We keep the diffuse ones.
#include "softgpu/scene/mtl_loader.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <optional>
#include <string_view>

#include "text_tokens.hpp"

namespace softgpu {
namespace {

namespace fs = std::filesystem;

class MtlErrors {
 public:
  explicit MtlErrors(const fs::path& path) : path_(path) {}
  [[noreturn]] void fail(const std::string& what) const { throw LoadError(path_.string() + ": " + what); }
  [[noreturn]] void failAtLine(std::size_t line, const std::string& what) const {
    fail("line " + std::to_string(line) + ": " + what);
  }

 private:
  const fs::path& path_;
};

std::string readMtlFile(const fs::path& path, const MtlErrors& errors) {
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (!fs::exists(status)) errors.fail("no such file");
  if (!fs::is_regular_file(status)) errors.fail("not a regular file");
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (!file) errors.fail(std::string("cannot open: ") + std::strerror(errno));
  std::string text;
  char chunk[1 << 16];
  std::size_t got = 0;
  while ((got = std::fread(chunk, 1, sizeof chunk, file)) > 0) text.append(chunk, got);
  const bool failed = std::ferror(file) != 0;
  const int readErrno = errno;
  std::fclose(file);
  if (failed) errors.fail(std::string("read error: ") + std::strerror(readErrno));
  if (text.find('\0') != std::string::npos) errors.fail("binary data (a NUL byte): not an MTL text file");
  return text;
}

using text::splitTokens;
constexpr auto trim = text::trimBlanks;

std::optional<float> finiteNumber(std::string_view token) {
  float value = 0.0f;
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  if (ec != std::errc() || end != token.data() + token.size() || !std::isfinite(value)) return std::nullopt;
  return value;
}

/// The file name of a map_Kd statement's arguments: what follows the options (MTL
/// specification, "Texture map statements"), spaces kept. -o, -s and -t take one to three
/// numbers, -mm two, the others one value.
std::string_view textureFileName(std::string_view arguments, std::size_t line, const MtlErrors& errors) {
  constexpr std::array<std::string_view, 9> kOneValue{"-blendu", "-blendv", "-bm",     "-boost", "-cc",
                                                      "-clamp",  "-imfchan", "-texres", "-type"};
  std::string_view rest = trim(arguments);
  const auto take = [&] {
    const std::size_t end = std::min(rest.find_first_of(" \t"), rest.size());
    const std::string_view token = rest.substr(0, end);
    rest = trim(rest.substr(end));
    return token;
  };
  const auto peekIsNumber = [&] {
    const std::size_t end = std::min(rest.find_first_of(" \t"), rest.size());
    return finiteNumber(rest.substr(0, end)).has_value();
  };
  while (!rest.empty() && rest.front() == '-') {
    const std::string_view option = take();
    const bool vector = option == "-o" || option == "-s" || option == "-t";
    if (vector || option == "-mm") {
      const int required = vector ? 1 : 2, allowed = vector ? 3 : 2;
      for (int i = 0; i < allowed; ++i) {
        if (i >= required && !peekIsNumber()) break;
        if (!peekIsNumber())
          errors.failAtLine(line, "map_Kd option " + std::string(option) + " needs " + std::to_string(required) +
                                      (required == 1 ? " number" : " numbers"));
        take();
      }
    } else if (std::find(kOneValue.begin(), kOneValue.end(), option) != kOneValue.end()) {
      if (take().empty()) errors.failAtLine(line, "map_Kd option " + std::string(option) + " needs a value");
    } else {
      errors.failAtLine(line, "unknown map_Kd option " + std::string(option));
    }
  }
  if (rest.empty()) errors.failAtLine(line, "map_Kd needs a file name");
  return rest;
}

/// The texture file named relative to the MTL's directory; exporters on Windows write `\`.
std::optional<fs::path> findTexture(const fs::path& mtlDirectory, std::string_view name) {
  std::error_code ec;
  const fs::path direct = mtlDirectory / fs::path(std::string(name));
  if (fs::is_regular_file(direct, ec)) return direct;
  std::string slashes(name);
  std::replace(slashes.begin(), slashes.end(), '\\', '/');
  const fs::path converted = mtlDirectory / fs::path(slashes);
  if (slashes != name && fs::is_regular_file(converted, ec)) return converted;
  return std::nullopt;
}

}  // namespace

std::vector<Material> loadMtl(const fs::path& path, std::vector<std::string>& warnings) {
  const MtlErrors errors(path);
  const std::string text = readMtlFile(path, errors);
  std::vector<Material> materials;
  std::size_t lineNumber = 0, start = 0;
  while (start <= text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    ++lineNumber;
    std::string_view line = trim(std::string_view(text).substr(start, end - start));
    start = end + 1;
    if (line.empty() || line.front() == '#') continue;
    const std::size_t keywordEnd = std::min(line.find_first_of(" \t"), line.size());
    const std::string_view keyword = line.substr(0, keywordEnd);
    const std::string_view arguments = trim(line.substr(keywordEnd));
    const std::vector<std::string_view> values = splitTokens(arguments);

    const auto current = [&]() -> Material& {
      if (materials.empty()) errors.failAtLine(lineNumber, std::string(keyword) + " before any newmtl");
      return materials.back();
    };
    const auto number = [&](std::string_view token) {
      const std::optional<float> v = finiteNumber(token);
      if (!v)
        errors.failAtLine(lineNumber, std::string(keyword) + " needs finite numbers, got \"" + std::string(token) + "\"");
      return *v;
    };
    if (keyword == "newmtl") {
      if (arguments.empty()) errors.failAtLine(lineNumber, "newmtl needs a material name");
      materials.emplace_back().name = arguments;
    } else if (keyword == "Kd") {
      Material& material = current();
      // "Kd spectral file" and "Kd xyz x y z" are other color forms, which we do not read.
      if (values.empty() || values.size() == 2 || values.size() > 3)
        errors.failAtLine(lineNumber, "Kd needs one or three numbers r [g b], got \"" + std::string(arguments) + "\"");
      const float r = number(values[0]);
      // With one value, g and b equal r (MTL specification, "Ka r g b").
      material.diffuse = values.size() == 3 ? vec3{r, number(values[1]), number(values[2])} : vec3{r};
    } else if (keyword == "d" || keyword == "Tr") {
      Material& material = current();
      const bool halo = keyword == "d" && !values.empty() && values[0] == "-halo";
      if (values.size() != (halo ? 2u : 1u))
        errors.failAtLine(lineNumber, std::string(keyword) + " needs one number, got \"" + std::string(arguments) + "\"");
      const float v = std::clamp(number(values.back()), 0.0f, 1.0f);
      material.opacity = keyword == "d" ? v : 1.0f - v;
    } else if (keyword == "map_Kd") {
      Material& material = current();
      const std::string_view name = textureFileName(arguments, lineNumber, errors);
      if (const std::optional<fs::path> texture = findTexture(path.parent_path(), name)) {
        material.diffuseTexture = *texture;
      } else {
        material.diffuseTexture.clear();
        warnings.push_back(path.string() + ": line " + std::to_string(lineNumber) + ": the texture " +
                           std::string(name) + " of material " + material.name +
                           " does not exist; its diffuse color is used instead");
      }
    }
  }
  return materials;
}

}  // namespace softgpu

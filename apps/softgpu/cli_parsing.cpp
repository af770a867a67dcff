// Option value parsers of the softgpu command line and the CLI11 validators made from them.
#include "cli_parsing.hpp"

#include <charconv>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <system_error>

namespace softgpu::cli {
namespace {

std::string quoted(std::string_view text) { return "'" + std::string(text) + "'"; }

[[noreturn]] void fail(std::string_view expected, std::string_view text) {
  throw std::invalid_argument("expected " + std::string(expected) + ", got " + quoted(text));
}

/// The whole of `text` as a T, or nullopt (from_chars: no locale, no leading space or '+').
template <class T> std::optional<T> parseNumber(std::string_view text) {
  T value{};
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc{} || end != text.data() + text.size()) return std::nullopt;
  return value;
}

/// "x,y,z" with three finite floats, or nullopt.
std::optional<vec3> threeFloats(std::string_view text) {
  float xyz[3];
  for (int i = 0; i < 3; ++i) {
    const std::size_t comma = text.find(',');
    // The first two numbers end at a comma, the last at the end of the text.
    if ((i == 2) != (comma == std::string_view::npos)) return std::nullopt;
    const std::optional<float> value = parseNumber<float>(text.substr(0, comma));
    if (!value || !std::isfinite(*value)) return std::nullopt;
    xyz[i] = *value;
    if (i < 2) text.remove_prefix(comma + 1);
  }
  return vec3{xyz[0], xyz[1], xyz[2]};
}

float parseFiniteFloat(std::string_view text) {
  const std::optional<float> value = parseNumber<float>(text);
  if (!value || !std::isfinite(*value)) fail("a finite number", text);
  return *value;
}

std::string numberText(double value) {
  std::string text = std::to_string(value);
  // to_string prints six decimals; the bounds we print read better without the trailing zeros.
  text.erase(text.find_last_not_of('0') + 1);
  if (text.back() == '.') text.pop_back();
  return text;
}

}  // namespace

float parseFloatBetween(std::string_view text, float lo, float hi) {
  const float value = parseFiniteFloat(text);
  if (!(value > lo && value < hi)) {
    const std::string range = std::isinf(hi) ? "a number > " + numberText(lo)
                                             : "a number with " + numberText(lo) + " < value < " + numberText(hi);
    fail(range, text);
  }
  return value;
}

float parseUnitFloat(std::string_view text) {
  const std::optional<float> value = parseNumber<float>(text);
  if (!value || !(*value >= 0.0f && *value <= 1.0f)) fail("a number from 0 to 1", text);
  return *value;
}

int parseIntBetween(std::string_view text, int lo, int hi) {
  const std::optional<int> value = parseNumber<int>(text);
  if (!value || *value < lo || *value > hi)
    fail("an integer from " + std::to_string(lo) + " to " + std::to_string(hi), text);
  return *value;
}

vec3 parseVec3(std::string_view text) {
  const std::optional<vec3> v = threeFloats(text);
  if (!v) fail("three finite numbers x,y,z", text);
  return *v;
}

vec3 parseColor(std::string_view text) {
  const std::optional<vec3> rgb = threeFloats(text);
  if (!rgb || rgb->x < 0.0f || rgb->x > 1.0f || rgb->y < 0.0f || rgb->y > 1.0f || rgb->z < 0.0f || rgb->z > 1.0f)
    fail("three numbers r,g,b from 0 to 1", text);
  return *rgb;
}

vec3 parseDirection(std::string_view text) {
  const std::optional<vec3> direction = threeFloats(text);
  if (!direction || *direction == vec3{0.0f}) fail("a non-zero direction x,y,z of finite numbers", text);
  return *direction;
}

bool parseOnOff(std::string_view text) {
  if (text == "on") return true;
  if (text == "off") return false;
  fail("on or off", text);
}

float parseFloatAboveUpTo(std::string_view text, float lo, float hi) {
  const float value = parseFiniteFloat(text);
  if (!(value > lo && value <= hi)) fail("a number with " + numberText(lo) + " < value <= " + numberText(hi), text);
  return value;
}

Size parseSize(std::string_view text) {
  const std::size_t x = text.find('x');
  const std::optional<int> width = x == std::string_view::npos ? std::nullopt : parseNumber<int>(text.substr(0, x));
  const std::optional<int> height =
      x == std::string_view::npos ? std::nullopt : parseNumber<int>(text.substr(x + 1));
  if (!width || !height) fail("WIDTHxHEIGHT, e.g. 1280x720", text);
  const std::string sides = "each side from 1 to " + std::to_string(kMaxSide);
  if (*width < 1 || *width > kMaxSide || *height < 1 || *height > kMaxSide) fail(sides, text);
  if (std::int64_t{*width} * *height > kMaxPixels)
    fail("at most " + std::to_string(kMaxPixels) + " pixels (e.g. 8192x8192)", text);
  return {*width, *height};
}

void throwNotOneOf(std::string_view text, std::span<const std::string_view> names) {
  std::string list;
  for (std::size_t i = 0; i < names.size(); ++i)
    list += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + std::string(names[i]);
  fail("one of " + list, text);
}

CLI::Validator validatorFor(std::function<void(std::string_view)> parse) {
  return CLI::Validator(
      [parse = std::move(parse)](std::string& text) -> std::string {
        try {
          parse(text);
          return {};
        } catch (const std::invalid_argument& e) {
          return e.what();
        }
      },
      "");
}

}  // namespace softgpu::cli

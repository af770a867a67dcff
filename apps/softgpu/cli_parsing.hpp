// Parsers for the option values of the softgpu command line ("x,y,z", "WxH", on|off, numbers
// in a range, names from a list) and the CLI11 validators built from them, so that a bad value
// is rejected while parsing, with a message that names the option and says what was expected.
#pragma once

#include <CLI/CLI.hpp>

#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "softgpu/image.hpp"
#include "softgpu/math/vec.hpp"

namespace softgpu::cli {

/// Every parser throws std::invalid_argument with a message saying what it expected and what it
/// got; CLI11 prefixes the option name when it reports the message.

/// A finite decimal float with lo < value < hi (NaN and infinities are rejected: no option of
/// ours means them).
float parseFloatBetween(std::string_view text, float lo, float hi);
/// A finite decimal float from 0 to 1, both included.
float parseUnitFloat(std::string_view text);
/// A decimal integer with lo <= value <= hi.
int parseIntBetween(std::string_view text, int lo, int hi);
/// Three finite floats "x,y,z".
vec3 parseVec3(std::string_view text);
/// Three floats "r,g,b", each from 0 to 1.
vec3 parseColor(std::string_view text);
/// Three finite floats "x,y,z", not all zero (the vector gets normalized).
vec3 parseDirection(std::string_view text);
/// on -> true, off -> false.
bool parseOnOff(std::string_view text);
/// A finite decimal float with lo < value <= hi.
float parseFloatAboveUpTo(std::string_view text, float lo, float hi);

struct Size {
  int width = 0;
  int height = 0;
};
/// Largest side, and largest pixel count: 16384^2 / 4 pixels keep the color and depth images of
/// a frame at 512 MiB, enough for any picture and small enough to allocate.
inline constexpr int kMaxSide = Image::kMaxDimension;
inline constexpr std::int64_t kMaxPixels = std::int64_t{kMaxSide} * kMaxSide / 4;
/// "WxH" with 1 <= W, H <= kMaxSide and W * H <= kMaxPixels.
Size parseSize(std::string_view text);

/// A name an option accepts and the value it stands for.
template <class E> struct Choice {
  std::string_view name;
  E value;
};
/// Throws the message for a `text` that is none of `names`, listing them.
[[noreturn]] void throwNotOneOf(std::string_view text, std::span<const std::string_view> names);
template <class E> std::vector<std::string_view> choiceNames(std::span<const Choice<E>> choices) {
  std::vector<std::string_view> names;
  for (const Choice<E>& choice : choices) names.push_back(choice.name);
  return names;
}
/// The value of the choice named `text`.
template <class E> E parseChoice(std::string_view text, std::span<const Choice<E>> choices) {
  for (const Choice<E>& choice : choices)
    if (choice.name == text) return choice.value;
  throwNotOneOf(text, choiceNames(choices));
}

/// A CLI11 validator accepting what `parse` accepts, with its message as the error. It has no
/// description, so the help shows just the option's type name (e.g. "X,Y,Z").
CLI::Validator validatorFor(std::function<void(std::string_view)> parse);

}  // namespace softgpu::cli

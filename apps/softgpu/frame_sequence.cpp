// Frame ranges and numbered output patterns (frame_sequence.hpp).
#include "frame_sequence.hpp"

#include <charconv>
#include <cstdio>
#include <optional>
#include <stdexcept>

namespace softgpu::cli {
namespace {

std::optional<int> frameNumber(std::string_view text) {
  int value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || error != std::errc{} || end != text.data() + text.size() || value < 0 || value > kMaxFrame)
    return std::nullopt;
  return value;
}

/// One conversion at pattern[i] == '%': its length, or 0 when it is not %d, %Nd or %0Nd.
std::size_t conversionLength(std::string_view p, std::size_t i) {
  std::size_t j = i + 1;
  if (j < p.size() && p[j] == '0') ++j;
  if (j < p.size() && p[j] >= '1' && p[j] <= '9') ++j;
  return j < p.size() && p[j] == 'd' ? j + 1 - i : 0;
}

/// Counts conversions; throws for a stray '%'.
int countConversions(std::string_view p, bool throwOnStray) {
  int count = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p[i] != '%') continue;
    if (i + 1 < p.size() && p[i + 1] == '%') {
      ++i;
      continue;
    }
    const std::size_t n = conversionLength(p, i);
    if (n == 0) {
      if (throwOnStray)
        throw std::invalid_argument("the output pattern '" + std::string(p) +
                                    "' has a '%' that is not %d, %0Nd or %% (use %% for a percent sign)");
      continue;
    }
    ++count;
    i += n - 1;
  }
  return count;
}

}  // namespace

FrameRange parseFrameRange(std::string_view text) {
  const std::size_t dash = text.find('-');
  const std::optional<int> first = frameNumber(text.substr(0, dash));
  const std::optional<int> last = dash == std::string_view::npos ? first : frameNumber(text.substr(dash + 1));
  const std::string expected = "frames A-B (or one frame N) with 0 <= A <= B <= " + std::to_string(kMaxFrame);
  if (!first || !last) throw std::invalid_argument("expected " + expected + ", got '" + std::string(text) + "'");
  if (*first > *last)
    throw std::invalid_argument("the range '" + std::string(text) + "' ends before it starts (expected " + expected + ")");
  return {*first, *last};
}

bool hasFramePattern(std::string_view pattern) { return countConversions(pattern, false) > 0; }

void checkFramePattern(std::string_view pattern) {
  const int n = countConversions(pattern, true);
  if (n == 0)
    throw std::invalid_argument("the output '" + std::string(pattern) +
                                "' has no frame number: give a pattern such as out_%04d.png for several frames");
  if (n > 1)
    throw std::invalid_argument("the output pattern '" + std::string(pattern) + "' has " + std::to_string(n) +
                                " frame conversions; it needs exactly one");
}

std::string formatFramePath(std::string_view p, int frame) {
  std::string out;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p[i] != '%') {
      out += p[i];
      continue;
    }
    if (i + 1 < p.size() && p[i + 1] == '%') {
      out += '%';
      ++i;
      continue;
    }
    const std::size_t n = conversionLength(p, i);
    if (n == 0) {
      out += '%';
      continue;
    }
    const bool zeros = n >= 3 && p[i + 1] == '0';
    const int width = n >= 3 ? p[i + n - 2] - '0' : 0;
    std::string digits = std::to_string(frame);
    if (static_cast<int>(digits.size()) < width)
      digits.insert(0, static_cast<std::size_t>(width) - digits.size(), zeros ? '0' : ' ');
    out += digits;
    i += n - 1;
  }
  return out;
}

}  // namespace softgpu::cli

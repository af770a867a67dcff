// Numbered frames of `softgpu render --frames A-B`: the range option, and output patterns with
// one printf-style integer conversion (out_%04d.png) that turn a frame number into a file name.
#pragma once

#include <string>
#include <string_view>

namespace softgpu::cli {

/// Frames first..last, both included.
struct FrameRange {
  int first = 0;
  int last = 0;
  int count() const { return last - first + 1; }
};

/// Largest frame number --frames takes.
inline constexpr int kMaxFrame = 9'999'999;

/// "A-B" with 0 <= A <= B <= kMaxFrame, or "N" for the one frame N. Throws
/// std::invalid_argument saying what was expected.
FrameRange parseFrameRange(std::string_view text);

/// Whether `pattern` holds a frame conversion: %d, or %0Nd / %Nd with a width N of 1 to 9
/// ("%%" is a literal percent sign).
bool hasFramePattern(std::string_view pattern);

/// Throws std::invalid_argument unless `pattern` has exactly one frame conversion and no other
/// '%' than "%%".
void checkFramePattern(std::string_view pattern);

/// The pattern with its conversion replaced by `frame` (zero- or space-padded to its width)
/// and "%%" by '%'. The pattern must pass checkFramePattern.
std::string formatFramePath(std::string_view pattern, int frame);

}  // namespace softgpu::cli

// Multisample resolve (see resolve.hpp). RGBA8 UNORM, the common case, averages in exact
// integer arithmetic (round to nearest, ties to even, as encodeColor rounds); the other
// formats decode to linear float, combine and encode again, so sRGB averages in linear space.
#include "resolve.hpp"

#include <algorithm>
#include <cstring>

namespace softgpu::detail {

namespace {

constexpr int kRowsPerTask = 16;

/// sum / n rounded to nearest, ties to even.
std::uint32_t roundedQuotient(std::uint32_t sum, std::uint32_t n) {
  const std::uint32_t q = sum / n, r = sum % n;
  return q + (2 * r > n || (2 * r == n && (q & 1u)) ? 1u : 0u);
}

void averageRowRGBA8(const Image& src, Image& dst, int y) {
  const int samples = src.samples();
  const std::size_t bytes = static_cast<std::size_t>(src.width()) * 4;
  std::byte* out = dst.texel(0, y);
  for (std::size_t i = 0; i < bytes; ++i) {
    std::uint32_t sum = 0;
    for (int s = 0; s < samples; ++s) sum += static_cast<std::uint32_t>(src.texel(0, y, s)[i]);
    out[i] = static_cast<std::byte>(roundedQuotient(sum, samples));
  }
}

void resolveRowColor(const Image& src, Image& dst, int y) {
  const int samples = src.samples();
  const Format f = src.format();
  for (int x = 0; x < src.width(); ++x) {
    vec4 sum{0.0f};
    for (int s = 0; s < samples; ++s) sum = sum + decodeColor(f, src.texel(x, y, s));
    encodeColor(f, sum / static_cast<float>(samples), dst.texel(x, y));
  }
}

void resolveRowDepth(const Image& src, Image& dst, int y, ResolveMode mode) {
  const int samples = src.samples();
  const Format f = src.format();
  const auto sampleDepth = [&](int x, int s) {
    if (f != Format::D32_FLOAT) return decodeDepth(f, src.texel(x, y, s));
    float d;
    std::memcpy(&d, src.texel(x, y, s), sizeof d);
    return d;
  };
  for (int x = 0; x < src.width(); ++x) {
    float v = sampleDepth(x, 0);
    for (int s = 1; s < samples; ++s) {
      const float d = sampleDepth(x, s);
      if (mode == ResolveMode::Average) v += d;
      else if (mode == ResolveMode::Min) v = std::min(v, d);
      else v = std::max(v, d);
    }
    if (mode == ResolveMode::Average) v /= static_cast<float>(samples);
    encodeDepth(f, v, dst.texel(x, y));
  }
}

}  // namespace

void resolveImage(const command::ResolveImage& resolve, ThreadPool& pool) {
  const Image& src = *resolve.source;
  Image& dst = *resolve.destination;
  const int height = src.height();
  const std::size_t rowBytes = static_cast<std::size_t>(src.width()) * src.texelSize();
  const bool depth = isDepthFormat(src.format());
  const int tasks = (height + kRowsPerTask - 1) / kRowsPerTask;
  pool.parallelFor(tasks, [&](int task, int) {
    const int y1 = std::min(height, (task + 1) * kRowsPerTask);
    for (int y = task * kRowsPerTask; y < y1; ++y) {
      if (resolve.mode == ResolveMode::SampleZero) std::memcpy(dst.texel(0, y), src.texel(0, y, 0), rowBytes);
      else if (depth) resolveRowDepth(src, dst, y, resolve.mode);
      else if (src.format() == Format::RGBA8_UNORM) averageRowRGBA8(src, dst, y);
      else resolveRowColor(src, dst, y);
    }
  });
}

}  // namespace softgpu::detail

// Images: 2D arrays of texels in one Format, used as render-target attachments and read back
// by the application. Row 0 is the top of the image. A multisampled image holds `samples`
// planes, sample-major: plane s holds sample s of every pixel and is laid out like a
// 1-sample image, directly below plane s - 1 (sample s of (x, y) is row y + s * height of
// one tall image), so the backend's quad loads and stores work on a plane unchanged.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "softgpu/detail/huge_page_allocator.hpp"
#include "softgpu/format.hpp"
#include "softgpu/multisample.hpp"

namespace softgpu {

class Image {
 public:
  /// Largest accepted width or height; larger (or non-positive) sizes throw ApiError.
  static constexpr int kMaxDimension = 16384;

  Image() = default;
  /// `samples` is 1, 2, 4, 8 or 16 (others throw ApiError).
  Image(Format format, int width, int height, int samples = 1);

  Format format() const { return format_; }
  int width() const { return width_; }
  int height() const { return height_; }
  std::size_t rowPitch() const { return pitch_; }
  std::size_t texelSize() const { return texelSize_; }
  int samples() const { return samples_; }

  /// Sample `sample` of pixel (x, y): row y + sample * height of the plane stack.
  std::byte* texel(int x, int y, int sample = 0) { return data_.data() + offset(x, y, sample); }
  const std::byte* texel(int x, int y, int sample = 0) const { return data_.data() + offset(x, y, sample); }
  /// The texels, row by row (row 0 = top), tightly packed; plane after plane when multisampled.
  std::span<std::byte> bytes() { return {data_.data(), pitch_ * height_ * samples_}; }
  std::span<const std::byte> bytes() const { return {data_.data(), pitch_ * height_ * samples_}; }

  /// Fills every texel (every sample): color formats take linear RGBA, depth formats take
  /// color.x as depth.
  void clear(const vec4& value);
  /// Depth formats: sets the depth of every texel (a stencil aspect keeps its values).
  void clearDepth(float depth);
  /// Formats with stencil (hasStencil): sets the stencil of every texel to the low 8 bits of
  /// `stencil`, keeping depth. Other formats throw ApiError.
  void clearStencil(std::uint32_t stencil);

  /// Lets this image stand for a window of a larger one whose pixel (x0, y0) it stores first:
  /// texel(), readColor() and the other per-pixel calls then take the larger image's
  /// coordinates, and the whole-image clears and readbacks cover the window. The backend's
  /// tile memory holds each attachment's tile this way; (0, 0), the default, is a plain image.
  void setOrigin(int x0, int y0) {
    originX_ = x0;
    originY_ = y0;
  }

  /// Readback helpers (row 0 = top), of one sample.
  vec4 readColor(int x, int y, int sample = 0) const;
  /// Integer (UINT) formats: the stored integers (missing channels 0, alpha 1); ApiError otherwise.
  std::array<std::uint32_t, 4> readUint(int x, int y, int sample = 0) const;
  float readDepth(int x, int y, int sample = 0) const;
  /// The stencil value at (x, y); formats without stencil throw ApiError.
  std::uint8_t readStencil(int x, int y) const;
  /// Every stencil value, row 0 = top; formats without stencil throw ApiError.
  std::vector<std::uint8_t> readStencils() const;
  /// One sample plane as tightly packed 8-bit RGBA (sRGB formats keep their encoded bytes,
  /// other formats' decoded values are clamped to [0, 1] and rounded; missing channels 0,
  /// alpha 255).
  std::vector<std::uint8_t> readRGBA8(int sample = 0) const;
  /// One sample plane of a depth or R32F image as floats, row 0 = top.
  std::vector<float> readFloats(int sample = 0) const;

 private:
  std::size_t offset(int x, int y, int sample) const {
    return (static_cast<std::size_t>(sample) * height_ + static_cast<std::size_t>(y - originY_)) * pitch_ +
           static_cast<std::size_t>(x - originX_) * texelSize_;
  }
  void requireSample(const char* what, int sample) const;

  Format format_ = Format::RGBA8_UNORM;
  int width_ = 0, height_ = 0, samples_ = 1;
  int originX_ = 0, originY_ = 0;
  std::size_t texelSize_ = 4, pitch_ = 0;
  // One row more than the texels: the backend reads whole 2x2 quads, whose far row or column
  // may lie one past the edge (those lanes are masked, never written).
  std::vector<std::byte, detail::HugePageAllocator<std::byte>> data_;
};

}  // namespace softgpu

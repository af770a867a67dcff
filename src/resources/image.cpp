// Image storage, clears and readback.
#include "softgpu/image.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include "softgpu/error.hpp"

namespace softgpu {

Image::Image(Format format, int width, int height, int samples)
    : format_(format), width_(width), height_(height), samples_(samples) {
  if (width < 1 || height < 1 || width > kMaxDimension || height > kMaxDimension)
    throw ApiError("Image: size " + std::to_string(width) + "x" + std::to_string(height) +
                   " is outside 1.." + std::to_string(kMaxDimension));
  if (!isValidSampleCount(samples))
    throw ApiError("Image: sample count " + std::to_string(samples) + " is not 1, 2, 4, 8 or 16");
  texelSize_ = bytesPerTexel(format);
  pitch_ = static_cast<std::size_t>(width) * texelSize_;
  data_.resize(pitch_ * (static_cast<std::size_t>(height) * samples + 1) + texelSize_);
}

void Image::requireSample(const char* what, int sample) const {
  if (sample < 0 || sample >= samples_)
    throw ApiError(std::string("Image::") + what + ": sample " + std::to_string(sample) + " is outside 0.." +
                   std::to_string(samples_ - 1));
}

void Image::clear(const vec4& value) {
  if (data_.empty()) return;
  if (isDepthFormat(format_)) return clearDepth(value.x);
  std::byte texel[16];
  encodeColor(format_, value, texel);
  const std::size_t size = pitch_ * height_ * samples_;
  for (std::size_t i = 0; i < size; i += texelSize_) std::memcpy(data_.data() + i, texel, texelSize_);
}

void Image::clearDepth(float depth) {
  if (!isDepthFormat(format_)) throw ApiError("clearDepth: " + std::string(formatName(format_)) + " is not a depth format");
  for (int s = 0; s < samples_; ++s)
    for (int y = 0; y < height_; ++y)
      for (int x = 0; x < width_; ++x) encodeDepth(format_, depth, texel(originX_ + x, originY_ + y, s));
}

namespace {
void requireStencil(Format f, const char* what) {
  if (!hasStencil(f)) throw ApiError(std::string(what) + ": " + std::string(formatName(f)) + " has no stencil");
}
}  // namespace

void Image::clearStencil(std::uint32_t stencil) {
  requireStencil(format_, "clearStencil");
  for (int s = 0; s < samples_; ++s)
    for (int y = 0; y < height_; ++y)
      for (int x = 0; x < width_; ++x)
        encodeStencil(format_, static_cast<std::uint8_t>(stencil), texel(originX_ + x, originY_ + y, s));
}

std::uint8_t Image::readStencil(int x, int y) const {
  requireStencil(format_, "readStencil");
  return decodeStencil(format_, texel(x, y));
}

std::vector<std::uint8_t> Image::readStencils() const {
  requireStencil(format_, "readStencils");
  std::vector<std::uint8_t> out(static_cast<std::size_t>(width_) * height_);
  std::size_t i = 0;
  for (int y = 0; y < height_; ++y)
    for (int x = 0; x < width_; ++x) out[i++] = decodeStencil(format_, texel(originX_ + x, originY_ + y));
  return out;
}

vec4 Image::readColor(int x, int y, int sample) const {
  requireSample("readColor", sample);
  return decodeColor(format_, texel(x, y, sample));
}
std::array<std::uint32_t, 4> Image::readUint(int x, int y, int sample) const {
  requireSample("readUint", sample);
  return decodeUint(format_, texel(x, y, sample));
}
float Image::readDepth(int x, int y, int sample) const {
  requireSample("readDepth", sample);
  return decodeDepth(format_, texel(x, y, sample));
}

std::vector<std::uint8_t> Image::readRGBA8(int sample) const {
  requireSample("readRGBA8", sample);
  std::vector<std::uint8_t> out(static_cast<std::size_t>(width_) * height_ * 4);
  if (format_ == Format::RGBA8_UNORM || format_ == Format::RGBA8_SRGB) {
    std::memcpy(out.data(), texel(originX_, originY_, sample), out.size());
    return out;
  }
  std::size_t i = 0;
  for (int y = 0; y < height_; ++y)
    for (int x = 0; x < width_; ++x) {
      const vec4 c = readColor(originX_ + x, originY_ + y, sample);
      if (formatClass(format_) == FormatClass::Srgb) {
        for (int ch = 0; ch < 4; ++ch)
          out[i++] = ch < 3 && ch < channelCount(format_) ? detail::linearToSrgb8(c[ch])
                                                         : static_cast<std::uint8_t>(std::lrint(c[ch] * 255.0f));
        continue;
      }
      for (int ch = 0; ch < 4; ++ch) {
        const float v = std::clamp(c[ch], 0.0f, 1.0f);
        out[i++] = static_cast<std::uint8_t>(std::lrint(std::isnan(c[ch]) ? 0.0f : v * 255.0f));
      }
    }
  return out;
}

std::vector<float> Image::readFloats(int sample) const {
  requireSample("readFloats", sample);
  std::vector<float> out(static_cast<std::size_t>(width_) * height_);
  std::size_t i = 0;
  for (int y = 0; y < height_; ++y)
    for (int x = 0; x < width_; ++x) out[i++] = readColor(originX_ + x, originY_ + y, sample).x;
  return out;
}

}  // namespace softgpu

// Blending through real draws (Vulkan "Blending"): every blend factor as source and as
// destination factor and every blend op, separately for color and alpha, against the
// closed-form blend equation written here in double, over a grid of source and destination
// values; fixed-point (UNORM, sRGB) attachments clamp inputs to [0, 1], float ones do not;
// sRGB attachments blend in linear space; write masks; MRT with a format and blend state per
// attachment; bit-identical results for 1, 3 and 8 threads with order-dependent blending.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "support/row_draws.hpp"

namespace softgpu::ptest {
namespace {

using Shader1 = UniformColorShader;

struct TwoOutputsDual : UniformColorShaderT<2> {
  static constexpr bool dualSourceBlend = true;
};

const BlendFactor kFactors[] = {
    BlendFactor::Zero,          BlendFactor::One,
    BlendFactor::SrcColor,      BlendFactor::OneMinusSrcColor,
    BlendFactor::DstColor,      BlendFactor::OneMinusDstColor,
    BlendFactor::SrcAlpha,      BlendFactor::OneMinusSrcAlpha,
    BlendFactor::DstAlpha,      BlendFactor::OneMinusDstAlpha,
    BlendFactor::ConstantColor, BlendFactor::OneMinusConstantColor,
    BlendFactor::ConstantAlpha, BlendFactor::OneMinusConstantAlpha,
    BlendFactor::SrcAlphaSaturate, BlendFactor::Src1Color,
    BlendFactor::OneMinusSrc1Color, BlendFactor::Src1Alpha,
    BlendFactor::OneMinusSrc1Alpha,
};
const BlendOp kOps[] = {BlendOp::Add, BlendOp::Subtract, BlendOp::ReverseSubtract, BlendOp::Min, BlendOp::Max};

struct Rgba {
  double v[4];
};

/// The Vulkan factor table, written out: channel ch of the factor (3 = alpha).
double factorOf(BlendFactor f, int ch, const Rgba& s, const Rgba& s1, const Rgba& d, const Rgba& c) {
  switch (f) {
    case BlendFactor::Zero: return 0.0;
    case BlendFactor::One: return 1.0;
    case BlendFactor::SrcColor: return s.v[ch];
    case BlendFactor::OneMinusSrcColor: return 1.0 - s.v[ch];
    case BlendFactor::DstColor: return d.v[ch];
    case BlendFactor::OneMinusDstColor: return 1.0 - d.v[ch];
    case BlendFactor::SrcAlpha: return s.v[3];
    case BlendFactor::OneMinusSrcAlpha: return 1.0 - s.v[3];
    case BlendFactor::DstAlpha: return d.v[3];
    case BlendFactor::OneMinusDstAlpha: return 1.0 - d.v[3];
    case BlendFactor::ConstantColor: return c.v[ch];
    case BlendFactor::OneMinusConstantColor: return 1.0 - c.v[ch];
    case BlendFactor::ConstantAlpha: return c.v[3];
    case BlendFactor::OneMinusConstantAlpha: return 1.0 - c.v[3];
    case BlendFactor::SrcAlphaSaturate: return ch == 3 ? 1.0 : std::min(s.v[3], 1.0 - d.v[3]);
    case BlendFactor::Src1Color: return s1.v[ch];
    case BlendFactor::OneMinusSrc1Color: return 1.0 - s1.v[ch];
    case BlendFactor::Src1Alpha: return s1.v[3];
    case BlendFactor::OneMinusSrc1Alpha: return 1.0 - s1.v[3];
  }
  return 0.0;
}

/// The blend equation in double for one attachment state.
Rgba expectedBlend(const ColorBlendAttachment& a, Rgba s, Rgba s1, Rgba d, Rgba c, bool clampInputs) {
  if (clampInputs)
    for (Rgba* v : {&s, &s1, &d, &c})
      for (double& x : v->v) x = std::clamp(x, 0.0, 1.0);
  Rgba r{};
  for (int ch = 0; ch < 4; ++ch) {
    const BlendOp op = ch == 3 ? a.alphaBlendOp : a.colorBlendOp;
    const double sf = factorOf(ch == 3 ? a.srcAlphaBlendFactor : a.srcColorBlendFactor, ch, s, s1, d, c);
    const double df = factorOf(ch == 3 ? a.dstAlphaBlendFactor : a.dstColorBlendFactor, ch, s, s1, d, c);
    const double x = s.v[ch], y = d.v[ch];
    switch (op) {
      case BlendOp::Add: r.v[ch] = x * sf + y * df; break;
      case BlendOp::Subtract: r.v[ch] = x * sf - y * df; break;
      case BlendOp::ReverseSubtract: r.v[ch] = y * df - x * sf; break;
      case BlendOp::Min: r.v[ch] = std::min(x, y); break;
      case BlendOp::Max: r.v[ch] = std::max(x, y); break;
    }
  }
  return r;
}

Rgba toRgba(const vec4& v) { return {{v.x, v.y, v.z, v.w}}; }

double srgbDecode(double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); }
double srgbEncode(double l) { return l <= 0.0031308 ? l * 12.92 : 1.055 * std::pow(l, 1.0 / 2.4) - 0.055; }

// Source and destination grids: components differ per channel, so a factor that reads the
// wrong channel shows. UNORM destinations are codes / 255 so the stored value is exact.
const vec4 kSources[] = {{0.0f, 0.25f, 0.5f, 1.0f},     {0.8f, 0.3f, 0.1f, 0.6f},  {1.0f, 1.0f, 0.0f, 0.2f},
                         {0.45f, 0.9f, 0.65f, 0.35f}, {0.1f, 0.2f, 0.95f, 0.75f}};
const vec4 kSources1[] = {{0.3f, 0.7f, 0.9f, 0.4f}, {0.55f, 0.05f, 0.35f, 0.85f}, {1.0f, 0.5f, 0.0f, 0.1f},
                          {0.2f, 0.6f, 0.4f, 0.95f}, {0.75f, 0.25f, 0.15f, 0.5f}};
constexpr int kDstCodes[][4] = {{0, 64, 128, 255}, {200, 100, 50, 25},  {255, 255, 255, 0},
                                {17, 238, 99, 180}, {128, 0, 210, 77}, {33, 66, 132, 140},
                                {250, 5, 160, 220}, {90, 180, 45, 1}};
// Out-of-range values that float attachments must keep (and fixed-point ones clamp).
const vec4 kWideSources[] = {{1.5f, -0.5f, 2.0f, 0.5f}, {-1.0f, 0.75f, 3.0f, 1.25f}};
const vec4 kConstants{0.3f, 0.6f, 0.9f, 0.4f};

vec4 dstOf(int i) {
  return {kDstCodes[i][0] / 255.0f, kDstCodes[i][1] / 255.0f, kDstCodes[i][2] / 255.0f, kDstCodes[i][3] / 255.0f};
}

/// A grid target: column x holds destination x (kDstCodes), each row one source.
Image gridTarget(Format format, int rows) {
  Image image(format, static_cast<int>(std::size(kDstCodes)), rows);
  for (int y = 0; y < rows; ++y)
    for (int x = 0; x < image.width(); ++x) encodeColor(format, dstOf(x), image.texel(x, y));
  return image;
}

/// The destination as the format stores it (RGBA16F and RGB10A2 round dstOf).
vec4 storedDst(Format format, int x) { return gridTarget(format, 1).readColor(x, 0); }

/// Draws, for each state, one row per source (one draw per state); returns the image. Row of
/// state i, source j: i * nSources + j.
Image blendGrid(Format format, const std::vector<ColorBlendAttachment>& states, std::span<const vec4> sources,
                const vec4& constants = kConstants) {
  const int nSources = static_cast<int>(sources.size());
  EXPECT_LE(nSources, RowColorShader::kMaxRows);
  Image image = gridTarget(format, static_cast<int>(states.size()) * nSources);
  std::vector<Pipeline<RowColorShader>> pipelines;
  pipelines.reserve(states.size());
  for (const ColorBlendAttachment& a : states)
    pipelines.push_back(sharedDevice().createPipeline<RowColorShader>(blendState(a, constants)));
  RowColorShader shader;
  for (int j = 0; j < nSources; ++j) {
    shader.sources[j] = sources[j];
    shader.sources1[j] = kSources1[j % std::size(kSources1)];
  }
  std::vector<RowDraw<RowColorShader>> draws;
  for (std::size_t i = 0; i < states.size(); ++i)
    draws.push_back({&pipelines[i], shader, static_cast<int>(i) * nSources, nSources});
  drawRows<RowColorShader>(sharedDevice(), image, draws);
  return image;
}

/// Checks an 8-bit code against the exact value v (in [0, 1] after clamping): correct
/// rounding to nearest, with 1e-3 of a code for float evaluation order near a tie.
void expectCode(int code, double exact, const std::string& what) {
  const double target = std::clamp(exact, 0.0, 1.0) * 255.0;
  EXPECT_LE(std::abs(code - target), 0.5 + 1e-3) << what << ": got code " << code << ", exact " << target;
}

std::string describe(const ColorBlendAttachment& a, int src, int dst, int ch) {
  return "factors " + std::to_string(int(a.srcColorBlendFactor)) + "/" + std::to_string(int(a.dstColorBlendFactor)) +
         " alpha " + std::to_string(int(a.srcAlphaBlendFactor)) + "/" + std::to_string(int(a.dstAlphaBlendFactor)) +
         " ops " + std::to_string(int(a.colorBlendOp)) + "/" + std::to_string(int(a.alphaBlendOp)) + " src " +
         std::to_string(src) + " dst " + std::to_string(dst) + " channel " + std::to_string(ch);
}

/// Every (source, destination) factor pair, with the alpha factors a different pair, so
/// each factor appears as color and as alpha factor on both sides.
std::vector<ColorBlendAttachment> everyFactorPair(BlendOp colorOp = BlendOp::Add, BlendOp alphaOp = BlendOp::Add) {
  std::vector<ColorBlendAttachment> states;
  const int n = static_cast<int>(std::size(kFactors));
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      states.push_back({true, kFactors[i], kFactors[j], colorOp, kFactors[(i + 7) % n], kFactors[(j + 3) % n], alphaOp});
  return states;
}

TEST(BlendFactors, EveryFactorPairOnFloatTargetsIsTheUnclampedEquation) {
  const std::vector<ColorBlendAttachment> states = everyFactorPair();
  std::vector<vec4> sources(std::begin(kSources), std::end(kSources));
  sources.insert(sources.end(), std::begin(kWideSources), std::end(kWideSources));
  const Image image = blendGrid(Format::RGBA32_FLOAT, states, sources);
  const int nSources = static_cast<int>(sources.size());
  for (std::size_t i = 0; i < states.size(); ++i)
    for (int j = 0; j < nSources; ++j)
      for (int x = 0; x < image.width(); ++x) {
        const Rgba want = expectedBlend(states[i], toRgba(sources[j]), toRgba(kSources1[j % 5]), toRgba(dstOf(x)),
                                        toRgba(kConstants), false);
        const vec4 got = image.readColor(x, static_cast<int>(i) * nSources + j);
        for (int ch = 0; ch < 4; ++ch)
          ASSERT_NEAR(got[ch], want.v[ch], 2e-6) << describe(states[i], j, x, ch);
      }
}

TEST(BlendFactors, EveryFactorPairOnUnormTargetsClampsInputsAndRounds) {
  const std::vector<ColorBlendAttachment> states = everyFactorPair(BlendOp::Add, BlendOp::ReverseSubtract);
  std::vector<vec4> sources(std::begin(kSources), std::end(kSources));
  sources.insert(sources.end(), std::begin(kWideSources), std::end(kWideSources));
  // A constant outside [0, 1]: fixed-point attachments clamp it too.
  const vec4 constants{1.5f, 0.6f, -0.2f, 0.4f};
  for (Format format : {Format::RGBA8_UNORM, Format::RG8_UNORM}) {
    const Image image = blendGrid(format, states, sources, constants);
    const int nSources = static_cast<int>(sources.size());
    const int channels = channelCount(format);
    for (std::size_t i = 0; i < states.size(); ++i)
      for (int j = 0; j < nSources; ++j)
        for (int x = 0; x < image.width(); ++x) {
          // RG8 has no alpha: the destination's alpha reads as 1 (component substitution).
          Rgba dst = toRgba(dstOf(x));
          for (int ch = channels; ch < 3; ++ch) dst.v[ch] = 0.0;
          if (channels < 4) dst.v[3] = 1.0;
          const Rgba want = expectedBlend(states[i], toRgba(sources[j]), toRgba(kSources1[j % 5]), dst,
                                          toRgba(constants), true);
          const std::byte* texel = image.texel(x, static_cast<int>(i) * nSources + j);
          for (int ch = 0; ch < channels; ++ch)
            expectCode(static_cast<int>(std::to_integer<std::uint8_t>(texel[ch])), want.v[ch],
                       std::string(formatName(format)) + " " + describe(states[i], j, x, ch));
          if (::testing::Test::HasFailure()) return;
        }
  }
}

TEST(BlendOps, EveryOpForColorAndAlphaOnEveryFormatClass) {
  std::vector<ColorBlendAttachment> states;
  const std::pair<BlendFactor, BlendFactor> pairs[] = {{BlendFactor::SrcAlpha, BlendFactor::OneMinusSrcAlpha},
                                                       {BlendFactor::One, BlendFactor::One},
                                                       {BlendFactor::DstColor, BlendFactor::SrcColor}};
  for (BlendOp colorOp : kOps)
    for (BlendOp alphaOp : kOps)
      for (const auto& [sf, df] : pairs) states.push_back({true, sf, df, colorOp, df, sf, alphaOp});
  std::vector<vec4> sources(std::begin(kSources), std::end(kSources));
  const int nSources = static_cast<int>(sources.size());
  for (Format format : {Format::RGBA32_FLOAT, Format::RGBA16_FLOAT, Format::RGBA8_UNORM, Format::RGB10A2_UNORM}) {
    const Image image = blendGrid(format, states, sources);
    const bool fixedPoint = formatClass(format) == FormatClass::Unorm;
    for (std::size_t i = 0; i < states.size(); ++i)
      for (int j = 0; j < nSources; ++j)
        for (int x = 0; x < image.width(); ++x) {
          const Rgba want = expectedBlend(states[i], toRgba(sources[j]), toRgba(kSources1[j]),
                                          toRgba(storedDst(format, x)), toRgba(kConstants), fixedPoint);
          const vec4 got = image.readColor(x, static_cast<int>(i) * nSources + j);
          for (int ch = 0; ch < 4; ++ch) {
            // Tolerance = half a step of the format's precision: 2^-24 relative (float), 2^-11
            // relative (half), half a code (UNORM, after clamping the result).
            const int bits = channelBits(format, ch);
            double tolerance = 2e-6;
            double expected = want.v[ch];
            if (format == Format::RGBA16_FLOAT) tolerance = std::abs(expected) * std::ldexp(1.0, -11) + 1e-7;
            if (fixedPoint) {
              expected = std::clamp(expected, 0.0, 1.0);
              tolerance = (0.5 + 1e-3) / ((1 << bits) - 1);
            }
            ASSERT_NEAR(got[ch], expected, tolerance) << formatName(format) << " " << describe(states[i], j, x, ch);
          }
        }
  }
}

TEST(BlendSrgb, BlendsInLinearSpaceAndEncodesOnWrite) {
  // Destination codes are sRGB-encoded; blending reads them as linear values, and the
  // result is encoded again: 0.5 * linear(d) + 0.5 * s, not 0.5 * d_code + 0.5 * s_code.
  const std::vector<ColorBlendAttachment> states = {ColorBlendAttachment::alpha(), ColorBlendAttachment::additive(),
                                                    {true, BlendFactor::DstColor, BlendFactor::Zero, BlendOp::Add,
                                                     BlendFactor::One, BlendFactor::Zero, BlendOp::Add}};
  std::vector<vec4> sources(std::begin(kSources), std::end(kSources));
  const int nSources = static_cast<int>(sources.size());
  for (Format format : {Format::RGBA8_SRGB, Format::RG8_SRGB, Format::R8_SRGB}) {
    // The grid stores codes: write them as bytes so the destination is exactly known.
    Image image(format, static_cast<int>(std::size(kDstCodes)), static_cast<int>(states.size()) * nSources);
    const int channels = channelCount(format);
    for (int y = 0; y < image.height(); ++y)
      for (int x = 0; x < image.width(); ++x)
        for (int ch = 0; ch < channels; ++ch) image.texel(x, y)[ch] = std::byte(kDstCodes[x][ch]);
    std::vector<Pipeline<Shader1>> pipelines;
    for (const ColorBlendAttachment& a : states)
      pipelines.push_back(sharedDevice().createPipeline<Shader1>(blendState(a)));
    std::vector<RowDraw<Shader1>> draws;
    for (std::size_t i = 0; i < states.size(); ++i)
      for (int j = 0; j < nSources; ++j) {
        Shader1 shader;
        shader.colors[0] = sources[j];
        draws.push_back({&pipelines[i], shader, static_cast<int>(i) * nSources + j});
      }
    drawRows<Shader1>(sharedDevice(), image, draws);
    for (std::size_t i = 0; i < states.size(); ++i)
      for (int j = 0; j < nSources; ++j)
        for (int x = 0; x < image.width(); ++x) {
          Rgba dst{{0.0, 0.0, 0.0, 1.0}};
          for (int ch = 0; ch < channels; ++ch)
            dst.v[ch] = ch < 3 ? srgbDecode(kDstCodes[x][ch] / 255.0) : kDstCodes[x][ch] / 255.0;
          const Rgba want = expectedBlend(states[i], toRgba(sources[j]), {}, dst, toRgba(kConstants), true);
          const std::byte* texel = image.texel(x, static_cast<int>(i) * nSources + j);
          for (int ch = 0; ch < channels; ++ch) {
            const double value = std::clamp(want.v[ch], 0.0, 1.0);
            expectCode(static_cast<int>(std::to_integer<std::uint8_t>(texel[ch])), ch < 3 ? srgbEncode(value) : value,
                       std::string(formatName(format)) + " " + describe(states[i], j, x, ch));
          }
        }
  }
}

TEST(BlendWriteMask, MaskedChannelsKeepTheDestination) {
  // Alpha blending with each of the 16 masks, on the lane path (RGBA8), a per-lane float
  // path and RGB10A2 (channels not byte-aligned).
  for (Format format : {Format::RGBA8_UNORM, Format::RGBA32_FLOAT, Format::RGB10A2_UNORM, Format::RGBA8_SRGB}) {
    for (std::uint8_t mask = 0; mask < 16; ++mask) {
      PipelineState state = blendState(ColorBlendAttachment::alpha());
      state.colorWriteMask[0] = mask;
      const Pipeline<Shader1> pipeline = sharedDevice().createPipeline<Shader1>(state);
      Image image = gridTarget(format, 1);
      Image unmasked = gridTarget(format, 1);
      const Pipeline<Shader1> full = sharedDevice().createPipeline<Shader1>(blendState(ColorBlendAttachment::alpha()));
      Shader1 shader;
      shader.colors[0] = kSources[1];
      const RowDraw<Shader1> draw{&pipeline, shader, 0};
      const RowDraw<Shader1> fullDraw{&full, shader, 0};
      drawRows<Shader1>(sharedDevice(), image, std::span(&draw, 1));
      drawRows<Shader1>(sharedDevice(), unmasked, std::span(&fullDraw, 1));
      const Image original = gridTarget(format, 1);
      for (int x = 0; x < image.width(); ++x) {
        const vec4 got = image.readColor(x, 0), blended = unmasked.readColor(x, 0), old = original.readColor(x, 0);
        for (int ch = 0; ch < 4; ++ch) ASSERT_EQ(got[ch], (mask >> ch) & 1 ? blended[ch] : old[ch])
              << formatName(format) << " mask " << int(mask) << " x " << x << " channel " << ch;
        // and the blended channels really changed somewhere (the test can fail)
      }
      if (mask == RGBA) {
        int changed = 0;
        for (int x = 0; x < image.width(); ++x) changed += !(image.readColor(x, 0) == original.readColor(x, 0));
        EXPECT_GT(changed, 0) << formatName(format);
      }
    }
  }
}

TEST(BlendMrt, EachAttachmentHasItsFormatAndBlendState) {
  using Shader4 = UniformColorShaderT<4>;
  const int w = static_cast<int>(std::size(kDstCodes)), h = 4;
  Image a(Format::RGBA8_UNORM, w, h), b(Format::RGBA16_FLOAT, w, h), c(Format::R32_UINT, w, h),
      d(Format::RGBA8_SRGB, w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      encodeColor(a.format(), dstOf(x), a.texel(x, y));
      encodeColor(b.format(), dstOf(x), b.texel(x, y));
      encodeColor(c.format(), vec4{float(1000 + x)}, c.texel(x, y));
      encodeColor(d.format(), dstOf(x), d.texel(x, y));
    }
  PipelineState state = standardState();
  state.colorBlend.attachments[0] = ColorBlendAttachment::alpha();
  state.colorBlend.attachments[1] = ColorBlendAttachment::additive();
  state.colorBlend.attachments[2] = ColorBlendAttachment::additive();  // ignored: integer format
  state.colorBlend.attachments[3] = {true, BlendFactor::One, BlendFactor::One, BlendOp::Min,
                                     BlendFactor::One, BlendFactor::One, BlendOp::Max};
  const Pipeline<Shader4> pipeline = sharedDevice().createPipeline<Shader4>(state);
  Shader4 shader;
  shader.colors = {kSources[1], kSources[3], vec4{77.0f, 0.0f, 0.0f, 0.0f}, kSources[4]};
  const RowDraw<Shader4> draw{&pipeline, shader, 0, h};
  RenderTarget target;
  target.color = {&a, &b, &c, &d};
  target.colorCount = 4;
  drawRows<Shader4>(sharedDevice(), target, std::span(&draw, 1));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const Rgba dst = toRgba(dstOf(x));
      const Rgba wa = expectedBlend(state.colorBlend.attachments[0], toRgba(shader.colors[0]), {}, dst, {}, true);
      const Rgba wb = expectedBlend(state.colorBlend.attachments[1], toRgba(shader.colors[1]), {}, dst, {}, false);
      for (int ch = 0; ch < 4; ++ch) {
        expectCode(std::to_integer<int>(a.texel(x, y)[ch]), wa.v[ch], "attachment 0");
        EXPECT_NEAR(b.readColor(x, y)[ch], wb.v[ch], std::abs(wb.v[ch]) * std::ldexp(1.0, -11) + 1e-7);
      }
      EXPECT_EQ(c.readUint(x, y)[0], 77u);
    }
  // Attachment 3: min of linear colors, max of alphas, over the sRGB values stored before.
  Image original(Format::RGBA8_SRGB, w, 1);
  for (int x = 0; x < w; ++x) encodeColor(original.format(), dstOf(x), original.texel(x, 0));
  for (int x = 0; x < w; ++x) {
    const vec4 stored = original.readColor(x, 0);
    for (int ch = 0; ch < 4; ++ch) {
      const double linear = ch < 3 ? std::min<double>(stored[ch], kSources[4][ch]) : std::max<double>(stored[ch], kSources[4][ch]);
      expectCode(std::to_integer<int>(d.texel(x, 0)[ch]), ch < 3 ? srgbEncode(linear) : linear, "attachment 3");
    }
  }
}

/// Random overlapping triangles with alpha blending (order matters) into RGBA8.
std::vector<std::uint8_t> renderOverlapping(int threads) {
  constexpr int kSize = 160;
  Device device(DeviceOptions{.threads = threads, .tileSize = 32});
  Rng rng(4242);
  std::vector<Vertex> vertices;
  for (int t = 0; t < 300; ++t)
    for (int k = 0; k < 3; ++k) {
      const dvec2 p = randomGridPoint(rng, -20.0, kSize + 20.0);
      vertices.push_back({windowToClip(p.x, p.y, kSize, kSize),
                          {float(rng.unit()), float(rng.unit()), float(rng.unit()), float(0.2 + 0.6 * rng.unit())}});
    }
  PipelineState state = blendState(ColorBlendAttachment::alpha());
  state.vertexLayout = standardLayout();
  Image color(Format::RGBA8_UNORM, kSize, kSize);
  color.clear({0.1f, 0.2f, 0.3f, 1.0f});
  using Flat = AttributeShaderT<Interpolation::Flat>;
  const Pipeline<Flat> pipeline = device.createPipeline<Flat>(state);
  const Buffer buffer = Buffer::fromVector(vertices);
  CommandBuffer cb;
  cb.beginRendering(RenderTarget::of(&color));
  cb.bindPipeline(pipeline);
  cb.bindVertexBuffer(0, buffer);
  cb.draw(static_cast<std::uint32_t>(vertices.size()));
  cb.endRendering();
  device.queue().submit(cb).wait();
  return color.readRGBA8();
}

TEST(BlendDeterminism, OneAndManyThreadsGiveIdenticalBlendedImages) {
  const std::vector<std::uint8_t> one = renderOverlapping(1);
  EXPECT_EQ(one, renderOverlapping(3));
  EXPECT_EQ(one, renderOverlapping(8));
  // The picture is blended (many distinct colors), not one flat fill.
  std::vector<std::uint32_t> texels(one.size() / 4);
  std::memcpy(texels.data(), one.data(), one.size());
  std::sort(texels.begin(), texels.end());
  EXPECT_GT(std::unique(texels.begin(), texels.end()) - texels.begin(), 500);
}

TEST(BlendOrder, OverlappingTrianglesBlendInSubmissionOrder) {
  // Against a CPU reference: the exact coverage rule, then the blend equation per
  // triangle in order with the 8-bit rounding of each write; +-1 code for float vs double.
  constexpr int kSize = 96;
  Rng rng(7);
  std::vector<WindowTriangle> triangles;
  std::vector<vec4> colors;
  for (int t = 0; t < 40; ++t) {
    WindowTriangle tri;
    for (dvec2& p : tri.v) p = randomGridPoint(rng, -10.0, kSize + 10.0);
    triangles.push_back(tri);
    colors.push_back({float(rng.unit()), float(rng.unit()), float(rng.unit()), float(0.3 + 0.5 * rng.unit())});
  }
  std::vector<Vertex> vertices = toVertices(triangles, kSize, kSize);
  for (std::size_t i = 0; i < vertices.size(); ++i) vertices[i].attribute = colors[i / 3];
  using Flat = AttributeShaderT<Interpolation::Flat>;
  PipelineState state = blendState(ColorBlendAttachment::alpha());
  TargetSpec spec = TargetSpec::sized(kSize, kSize);
  spec.colorFormat = Format::RGBA8_UNORM;
  spec.clearColor = vec4{0.0f, 0.0f, 0.0f, 0.0f};
  const Frame frame = drawVertices(sharedDevice(), spec, state, Flat{}, vertices);
  std::vector<std::array<int, 4>> want(kSize * kSize, {0, 0, 0, 0});
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    const std::vector<std::uint8_t> cover = referenceCoverage(triangles[t], kSize, kSize);
    const double a = colors[t].w;
    for (int i = 0; i < kSize * kSize; ++i) {
      if (!cover[i]) continue;
      for (int ch = 0; ch < 4; ++ch) {
        const double v = colors[t][ch] * a + want[i][ch] / 255.0 * (1.0 - a);
        want[i][ch] = static_cast<int>(std::lrint(std::clamp(v, 0.0, 1.0) * 255.0));
      }
    }
  }
  int mismatches = 0;
  for (int i = 0; i < kSize * kSize; ++i)
    for (int ch = 0; ch < 4; ++ch) {
      const int got = static_cast<int>(std::lrint(frame.color[i][ch] * 255.0f));
      if (std::abs(got - want[i][ch]) > 1) ++mismatches;
    }
  EXPECT_EQ(mismatches, 0);
}

TEST(BlendDualSource, Src1FactorsReadTheShadersSecondColor) {
  // Src1Color as destination factor: d * s1 + s * (1 - s1) (a per-channel "lerp" by s1).
  const ColorBlendAttachment a{true, BlendFactor::OneMinusSrc1Color, BlendFactor::Src1Color, BlendOp::Add,
                               BlendFactor::Src1Alpha, BlendFactor::OneMinusSrc1Alpha, BlendOp::Add};
  const Image image = blendGrid(Format::RGBA32_FLOAT, {a}, std::span(kSources, 1));
  for (int x = 0; x < image.width(); ++x) {
    const vec4 got = image.readColor(x, 0), s = kSources[0], s1 = kSources1[0], d = dstOf(x);
    for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(got[ch], s[ch] * (1.0 - s1[ch]) + d[ch] * s1[ch], 2e-6);
    EXPECT_NEAR(got.w, s.w * s1.w + d.w * (1.0 - s1.w), 2e-6);
  }
}

TEST(BlendValidation, InvalidStatesRaiseApiError) {
  Device& device = sharedDevice();
  const auto withAttachment = [](int index, ColorBlendAttachment a) {
    PipelineState s = standardState();
    s.colorBlend.attachments[index] = a;
    return s;
  };
  ColorBlendAttachment src1{true, BlendFactor::Src1Alpha, BlendFactor::OneMinusSrc1Alpha, BlendOp::Add,
                            BlendFactor::One, BlendFactor::Zero, BlendOp::Add};
  EXPECT_THROW(device.createPipeline<SingleSourceShader>(withAttachment(0, src1)), ApiError);
  EXPECT_NO_THROW(device.createPipeline<Shader1>(withAttachment(0, src1)));
  EXPECT_THROW(device.createPipeline<Shader1>(withAttachment(1, src1)), ApiError);
  // Disabled attachments' factors are not used, so not checked.
  src1.blendEnable = false;
  EXPECT_NO_THROW(device.createPipeline<SingleSourceShader>(withAttachment(0, src1)));

  ColorBlendAttachment bad = ColorBlendAttachment::alpha();
  bad.srcColorBlendFactor = static_cast<BlendFactor>(19);
  EXPECT_THROW(device.createPipeline<Shader1>(withAttachment(2, bad)), ApiError);
  bad = ColorBlendAttachment::alpha();
  bad.dstAlphaBlendFactor = static_cast<BlendFactor>(200);
  EXPECT_THROW(device.createPipeline<Shader1>(withAttachment(0, bad)), ApiError);
  bad = ColorBlendAttachment::alpha();
  bad.alphaBlendOp = static_cast<BlendOp>(5);
  EXPECT_THROW(device.createPipeline<Shader1>(withAttachment(7, bad)), ApiError);

  PipelineState logic = standardState();
  logic.colorBlend.logicOpEnable = true;
  logic.colorBlend.logicOp = static_cast<LogicOp>(16);
  EXPECT_THROW(device.createPipeline<Shader1>(logic), ApiError);

  PipelineState constants = standardState();
  constants.colorBlend.blendConstants = {0.0f, std::nanf(""), 0.0f, 0.0f};
  EXPECT_THROW(device.createPipeline<Shader1>(constants), ApiError);

  // Dual-source blending with more than one color output.
  EXPECT_THROW(device.createPipeline<TwoOutputsDual>(withAttachment(0, ColorBlendAttachment{true, BlendFactor::Src1Color,
                                                                                            BlendFactor::Zero})),
               ApiError);
  try {
    device.createPipeline<SingleSourceShader>(withAttachment(0, ColorBlendAttachment{true, BlendFactor::One,
                                                                                     BlendFactor::Src1Color}));
    FAIL() << "no error";
  } catch (const ApiError& e) {
    EXPECT_NE(std::string(e.what()).find("dstColorBlendFactor"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace softgpu::ptest

// Vertex fetch, through the public API: every VertexFormat decoded as documented (floats
// with missing components 0 and w 1; U8x4_Norm as b / 255; I16 norm as max(-1, v / 32767),
// so -32768 and -32767 both give -1; U32 read bit-exact with VertexInput::u32()), strides,
// attribute offsets and binding offsets, two bindings, stride 0, and robust access (an
// attribute not wholly inside its bound buffer, or with no buffer bound, reads as 0).
// Each vertex is drawn as a 1 px point at pixel (vertexIndex - base) of row 0.., and the
// attribute under test goes to the color as a flat varying.
#include <gtest/gtest.h>

#include <cstring>

#include "support/pipeline_test_util.hpp"

namespace softgpu::ptest {
namespace {

constexpr int kW = 64, kH = 64;

/// Places vertex i at the center of pixel (i - base) % 64, (i - base) / 64 and passes
/// attribute `location` (or, for U32, its low and high 16 bits) on as a flat varying.
struct FetchProbe {
  template <class F> struct Varyings {
    vec4T<F> value;
  };
  static constexpr std::array<Interpolation, 4> interpolation{Interpolation::Flat, Interpolation::Flat,
                                                              Interpolation::Flat, Interpolation::Flat};
  int location = 0;
  bool asU32 = false;
  std::uint32_t base = 0;

  Varyings<float> vertex(const VertexInput& in, vec4& clip) const {
    const std::uint32_t i = in.vertexIndex - base;
    clip = {(2.0f * float(i % kW) + 1.0f) / kW - 1.0f, 1.0f - (2.0f * float(i / kW) + 1.0f) / kH, 0.5f, 1.0f};
    if (asU32) {
      const std::uint32_t u = in.u32(location);
      return {{float(u & 0xFFFFu), float(u >> 16), 0.0f, 1.0f}};
    }
    return {in.attribute(location)};
  }
  template <class F> void fragment(const FragmentInput<F, Varyings<F>>& in, FragmentOutput<F>& out) const {
    out.color[0] = in.varyings.value;
  }
};

/// Fetches attribute `location` of `count` vertices (from firstVertex) and returns it per vertex.
std::vector<vec4> fetch(const VertexLayout& layout, const std::vector<std::pair<std::uint32_t, const Buffer*>>& bound,
                        int location, std::uint32_t count, bool asU32 = false, std::uint32_t firstVertex = 0,
                        std::size_t bindOffset = 0) {
  PipelineState s;
  s.vertexLayout = layout;
  s.topology = Topology::PointList;
  FetchProbe probe;
  probe.location = location;
  probe.asU32 = asU32;
  probe.base = firstVertex;
  const Pipeline<FetchProbe> p = sharedDevice().createPipeline<FetchProbe>(s, probe);
  TargetSpec spec = TargetSpec::sized(kW, kH);
  spec.clearColor = vec4{-9.0f, -9.0f, -9.0f, -9.0f};  // tells "not drawn" from a fetched 0
  const Frame f = runPass(sharedDevice(), spec, [&](CommandBuffer& cb) {
    cb.bindPipeline(p);
    for (const auto& [binding, buffer] : bound) cb.bindVertexBuffer(binding, *buffer, bindOffset);
    cb.draw(count, 1, firstVertex);
  });
  std::vector<vec4> out;
  for (std::uint32_t i = 0; i < count; ++i) out.push_back(f.at(int(i % kW), int(i / kW)));
  return out;
}

/// One record of the all-formats buffer, 80 bytes.
struct Record {
  float f1;          // 0
  float f2[2];       // 4
  float f3[3];       // 12
  float f4[4];       // 24
  std::uint8_t u8[4];    // 40
  std::int16_t i2[2];    // 44
  std::int16_t i3[3];    // 48 (6 bytes)
  std::int16_t pad0;     // 54
  std::int16_t i4[4];    // 56
  std::uint32_t u;       // 64
  std::uint32_t pad1[3]; // 68
};
static_assert(sizeof(Record) == 80);

VertexLayout allFormatsLayout() {
  VertexLayout l;
  l.bindings.push_back({0, sizeof(Record), InputRate::Vertex});
  l.attributes = {{0, 0, VertexFormat::Float1, 0},     {1, 0, VertexFormat::Float2, 4},
                  {2, 0, VertexFormat::Float3, 12},    {3, 0, VertexFormat::Float4, 24},
                  {4, 0, VertexFormat::U8x4_Norm, 40}, {5, 0, VertexFormat::I16x2_Norm, 44},
                  {6, 0, VertexFormat::I16x3_Norm, 48}, {7, 0, VertexFormat::I16x4_Norm, 56},
                  {8, 0, VertexFormat::U32, 64}};
  return l;
}

float snorm(std::int16_t v) { return std::max(-1.0f, float(v) / 32767.0f); }

TEST(PipelineVertexFetch, EveryFormatDecodesAsDocumented) {
  const std::int16_t specials[] = {-32768, -32767, -16384, -1, 0, 1, 16384, 32767};
  const std::uint8_t bytes[] = {0, 1, 127, 128, 254, 255};
  const std::uint32_t words[] = {0u, 1u, 0xDEADBEEFu, 0xFFFFFFFFu, 0x00010000u, 0x7F800001u /* a NaN pattern */};
  Rng rng(3);
  std::vector<Record> records(40);
  for (std::size_t i = 0; i < records.size(); ++i) {
    Record& r = records[i];
    r.f1 = float(rng.uniform(-100, 100));
    for (float& x : r.f2) x = float(rng.uniform(-1e6, 1e6));
    for (float& x : r.f3) x = float(rng.uniform(-1, 1));
    for (float& x : r.f4) x = float(rng.uniform(-5, 5));
    for (int k = 0; k < 4; ++k) r.u8[k] = i < 6 ? bytes[(i + k) % 6] : std::uint8_t(rng.range(0, 255));
    const auto s16 = [&](int k) { return i < 8 ? specials[(i + k) % 8] : std::int16_t(rng.range(-32768, 32767)); };
    for (int k = 0; k < 2; ++k) r.i2[k] = s16(k);
    for (int k = 0; k < 3; ++k) r.i3[k] = s16(k + 2);
    for (int k = 0; k < 4; ++k) r.i4[k] = s16(k + 5);
    r.pad0 = 0x7777;
    r.u = i < 6 ? words[i] : std::uint32_t(rng.range(0, 0xFFFFFFFF));
  }
  const Buffer buffer = Buffer::fromVector(records);
  const VertexLayout layout = allFormatsLayout();
  const auto n = static_cast<std::uint32_t>(records.size());
  const std::vector<std::pair<std::uint32_t, const Buffer*>> bound = {{0, &buffer}};
  const auto check = [&](int location, const std::function<vec4(const Record&)>& want, bool asU32 = false) {
    const std::vector<vec4> got = fetch(layout, bound, location, n, asU32);
    for (std::uint32_t i = 0; i < n; ++i) {
      const vec4 w = want(records[i]);
      for (int ch = 0; ch < 4; ++ch)
        ASSERT_EQ(got[i][ch], w[ch]) << "location " << location << ", vertex " << i << ", component " << ch;
    }
  };
  check(0, [](const Record& r) { return vec4{r.f1, 0, 0, 1}; });
  check(1, [](const Record& r) { return vec4{r.f2[0], r.f2[1], 0, 1}; });
  check(2, [](const Record& r) { return vec4{r.f3[0], r.f3[1], r.f3[2], 1}; });
  check(3, [](const Record& r) { return vec4{r.f4[0], r.f4[1], r.f4[2], r.f4[3]}; });
  check(4, [](const Record& r) { return vec4{r.u8[0] / 255.0f, r.u8[1] / 255.0f, r.u8[2] / 255.0f, r.u8[3] / 255.0f}; });
  check(5, [](const Record& r) { return vec4{snorm(r.i2[0]), snorm(r.i2[1]), 0, 1}; });
  check(6, [](const Record& r) { return vec4{snorm(r.i3[0]), snorm(r.i3[1]), snorm(r.i3[2]), 1}; });
  check(7, [](const Record& r) { return vec4{snorm(r.i4[0]), snorm(r.i4[1]), snorm(r.i4[2]), snorm(r.i4[3])}; });
  check(8, [](const Record& r) { return vec4{float(r.u & 0xFFFFu), float(r.u >> 16), 0, 1}; }, true);
  // The special values themselves, spelled out.
  EXPECT_EQ(snorm(-32768), -1.0f);
  EXPECT_EQ(snorm(-32767), -1.0f);
  EXPECT_EQ(snorm(32767), 1.0f);
  const std::vector<vec4> i2 = fetch(layout, bound, 5, 8);
  for (int i = 0; i < 8; ++i) {
    const float want = specials[i] <= -32767 ? -1.0f : specials[i] == 32767 ? 1.0f : float(specials[i]) / 32767.0f;
    EXPECT_EQ(i2[i].x, want) << "vertex " << i << " holds " << specials[i];
  }
  const std::vector<vec4> u8 = fetch(layout, bound, 4, 6);
  EXPECT_EQ(u8[0].x, 0.0f);
  EXPECT_EQ(u8[5].x, 1.0f);
}

TEST(PipelineVertexFetch, StridesOffsetsAndTwoBindings) {
  // Binding 0: interleaved 24-byte records (Float2 at 0, Float4 at 8); binding 1: a packed
  // array of Float3 (stride 12) read through a binding offset of 12 bytes (one element).
  struct Interleaved {
    float a[2];
    float b[4];
  };
  std::vector<Interleaved> inter(20);
  std::vector<float> packed(3 * 21);
  for (int i = 0; i < 20; ++i) {
    inter[i] = {{float(i), float(-i)}, {float(i) * 0.5f, 2.0f, 3.0f, float(i) + 0.25f}};
  }
  for (int i = 0; i < 21 * 3; ++i) packed[i] = float(i) * 0.125f;
  const Buffer b0 = Buffer::fromVector(inter), b1 = Buffer::fromVector(packed);
  VertexLayout l;
  l.bindings = {{0, sizeof(Interleaved), InputRate::Vertex}, {1, 12, InputRate::Vertex}};
  l.attributes = {{0, 0, VertexFormat::Float2, 0}, {1, 0, VertexFormat::Float4, 8}, {2, 1, VertexFormat::Float3, 0}};
  const auto got0 = fetch(l, {{0, &b0}, {1, &b1}}, 0, 20);
  const auto got1 = fetch(l, {{0, &b0}, {1, &b1}}, 1, 20);
  for (int i = 0; i < 20; ++i) {
    EXPECT_EQ(got0[i], (vec4{float(i), float(-i), 0, 1})) << i;
    EXPECT_EQ(got1[i], (vec4{float(i) * 0.5f, 2.0f, 3.0f, float(i) + 0.25f})) << i;
  }
  // The binding offset applies to every binding bound with it: through offset 12 the packed
  // array starts at its second element.
  PipelineState s;
  s.vertexLayout = l;
  s.topology = Topology::PointList;
  FetchProbe probe;
  probe.location = 2;
  const Pipeline<FetchProbe> p = sharedDevice().createPipeline<FetchProbe>(s, probe);
  const Frame f = runPass(sharedDevice(), TargetSpec::sized(kW, kH), [&](CommandBuffer& cb) {
    cb.bindPipeline(p);
    cb.bindVertexBuffer(0, b0);
    cb.bindVertexBuffer(1, b1, 12);
    cb.draw(20);
  });
  for (int i = 0; i < 20; ++i)
    EXPECT_EQ(f.at(i, 0), (vec4{(3 * i + 3) * 0.125f, (3 * i + 4) * 0.125f, (3 * i + 5) * 0.125f, 1})) << i;
  // Stride 0: every vertex reads the same element.
  VertexLayout same;
  same.bindings = {{0, 0, InputRate::Vertex}};
  same.attributes = {{0, 0, VertexFormat::Float4, 8}};
  const auto constant = fetch(same, {{0, &b0}}, 0, 10);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(constant[i], (vec4{0.0f, 2.0f, 3.0f, 0.25f})) << i;
}

TEST(PipelineVertexFetch, OutOfRangeReadsGiveZero) {
  // 10 records of 16 bytes with a Float4 at offset 0 and a Float2 at offset 12 (its last 4
  // bytes lie in the next record, and past the end for record 9).
  std::vector<float> data(40);
  for (int i = 0; i < 40; ++i) data[i] = float(i + 1);
  const Buffer buffer = Buffer::fromVector(data);
  VertexLayout l;
  l.bindings = {{0, 16, InputRate::Vertex}, {3, 16, InputRate::Vertex}};
  l.attributes = {{0, 0, VertexFormat::Float4, 0}, {1, 0, VertexFormat::Float2, 12}, {2, 3, VertexFormat::Float4, 0}};
  const std::vector<std::pair<std::uint32_t, const Buffer*>> bound = {{0, &buffer}};
  const auto whole = fetch(l, bound, 0, 14);
  for (int i = 0; i < 10; ++i)
    EXPECT_EQ(whole[i], (vec4{float(4 * i + 1), float(4 * i + 2), float(4 * i + 3), float(4 * i + 4)})) << i;
  for (int i = 10; i < 14; ++i) EXPECT_EQ(whole[i], (vec4{0, 0, 0, 0})) << "vertex " << i << " is past the end";
  const auto straddling = fetch(l, bound, 1, 11);
  for (int i = 0; i < 9; ++i) EXPECT_EQ(straddling[i], (vec4{float(4 * i + 4), float(4 * i + 5), 0, 1})) << i;
  EXPECT_EQ(straddling[9], (vec4{0, 0, 0, 0})) << "half inside the buffer: the whole attribute reads 0";
  EXPECT_EQ(straddling[10], (vec4{0, 0, 0, 0}));
  // A declared binding with no buffer bound reads 0.
  const auto unbound = fetch(l, bound, 2, 3);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(unbound[i], (vec4{0, 0, 0, 0})) << i;
  // Huge vertex indices: element * stride far past the end, no wrap-around.
  const auto far = fetch(l, bound, 0, 3, false, 4000000000u);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(far[i], (vec4{0, 0, 0, 0})) << i;
  // A binding offset shifts the end too: through offset 32, record 8 is the last inside.
  const auto shifted = fetch(l, bound, 0, 9, false, 0, 32);
  for (int i = 0; i < 8; ++i) EXPECT_EQ(shifted[i].x, float(4 * (i + 2) + 1)) << i;
  EXPECT_EQ(shifted[8], (vec4{0, 0, 0, 0}));
}

}  // namespace
}  // namespace softgpu::ptest

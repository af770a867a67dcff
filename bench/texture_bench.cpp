// Texture sampling in SIMD lanes, tiled (4x4 blocks) against linear (row by row) storage:
// a 1024x1024 screen walked in 64x64 tiles of 2x2 quads, as the backend walks it, samples a
// 2048x2048 RGBA8 texture with texture() (trilinear, LOD from the quads), unrotated and
// rotated 90 degrees (screen x runs down the texture's columns), at 1:1 and minified 4x.
// Rotated, a linear layout reads a new cache line for nearly every texel row it steps; the
// tiled one keeps each 4x4 footprint in one 64-byte line. docs/performance.md has figures.
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <vector>

#include "softgpu/detail/kernel_inlining.hpp"
#include "softgpu/texture_functions.hpp"

namespace {

using namespace softgpu;

constexpr int kScreen = 1024, kTile = 64, kTexture = 2048;

Texture makeTexture(TextureLayout layout) {
  Texture t({.format = Format::RGBA8_UNORM, .width = kTexture, .height = kTexture, .levels = 0, .layout = layout});
  std::vector<std::uint8_t> texels(std::size_t(kTexture) * kTexture * 4);
  for (std::size_t i = 0; i < texels.size(); ++i) texels[i] = static_cast<std::uint8_t>((i * 2654435761u) >> 24);
  t.upload(0, 0, std::as_bytes(std::span(texels)));
  t.generateMipmaps();
  return t;
}

/// One frame: every quad of the screen, kLaneCount / 4 quads per batch along a tile row.
// noinline: callgrind counts this function alone (--toggle-collect); flattened as the fragment
// kernels are, so that texture() is inlined into the loop as it is into a shader.
// kExplicitLod: textureLod at the LOD texture() computes here (log2 of the scale), which
// times the implicit LOD's chain of derivatives and logarithm that comes first in a sample.
template <bool kExplicitLod>
[[gnu::noinline]] SOFTGPU_FLATTEN float sampleFrame(const SampledTexture& s, bool rotated, float scale) {
  Lanes sum(0.0f);
  alignas(64) std::array<float, kLaneCount> dx{}, dy{};
  for (int lane = 0; lane < kLaneCount; ++lane) {
    dx[lane] = float(2 * (lane / 4) + (lane & 1));
    dy[lane] = float((lane >> 1) & 1);
  }
  const Lanes offX(dx.data(), stdx::vector_aligned), offY(dy.data(), stdx::vector_aligned);
  const float k = scale / kTexture;  // texels per pixel / texture size
  const float lod = std::log2(scale);
  const int quadsPerBatch = kLaneCount / 4;
  for (int ty = 0; ty < kScreen; ty += kTile)
    for (int tx = 0; tx < kScreen; tx += kTile)
      for (int y = ty; y < ty + kTile; y += 2)
        for (int x = tx; x < tx + kTile; x += 2 * quadsPerBatch) {
          const Lanes px = offX + float(x) + 0.5f, py = offY + float(y) + 0.5f;
          const vec2T<Lanes> uv = rotated ? vec2T<Lanes>{py * k, px * k} : vec2T<Lanes>{px * k, py * k};
          // All four channels: with one, the compiler drops the others' unpacking and filtering.
          const vec4T<Lanes> texel = kExplicitLod ? textureLod(s, uv, Lanes(lod)) : texture(s, uv);
          sum += texel.x + texel.y + texel.z + texel.w;
        }
  return stdx::reduce(sum);
}

void textureSampling(benchmark::State& state) {
  const bool tiled = state.range(0) != 0, rotated = state.range(1) != 0;
  const float scale = static_cast<float>(state.range(2));
  const bool explicitLod = state.range(3) != 0;
  const Texture t = makeTexture(tiled ? TextureLayout::Tiled : TextureLayout::Linear);
  const SampledTexture s(t, Sampler(SamplerState::preset(Filter::Linear, true, 1.0f, AddressMode::Repeat)));
  for (auto _ : state)
    benchmark::DoNotOptimize(explicitLod ? sampleFrame<true>(s, rotated, scale) : sampleFrame<false>(s, rotated, scale));
  state.counters["Msamples/s"] =
      benchmark::Counter(double(kScreen) * kScreen * state.iterations() / 1e6, benchmark::Counter::kIsRate);
  state.SetLabel(std::string(tiled ? "tiled" : "linear") + (rotated ? " rotated90" : " unrotated") + " x" +
                 std::to_string(state.range(2)) + (explicitLod ? " textureLod" : ""));
}

// Args: tiled, rotated, texels per pixel, explicit LOD.
BENCHMARK(textureSampling)
    ->Args({1, 0, 1, 0})->Args({0, 0, 1, 0})->Args({1, 1, 1, 0})->Args({0, 1, 1, 0})
    ->Args({1, 1, 4, 0})->Args({0, 1, 4, 0})->Args({1, 0, 3, 0})->Args({1, 0, 3, 1})
    ->Unit(benchmark::kMillisecond);

}  // namespace

// How shaders plug into the pipeline. A shader is a C++ type; a pipeline is instantiated
// for it, so its vertex and fragment functions are inlined into the pipeline's loops (the
// compiler is our JIT, see DESIGN.md). Uniforms are the shader object's members.
//
//   struct Lit {
//     template <class F> struct Varyings { vec3T<F> normal; };   // only F members
//     mat4 mvp; vec3 lightDir;                                    // uniforms
//     Varyings<float> vertex(const VertexInput& in, vec4& clipPosition) const;
//     template <class F> void fragment(const FragmentInput<F, Varyings<F>>& in,
//                                      FragmentOutput<F>& out) const;
//   };
//
// A vertex shader may take a third parameter, `VertexBuiltins& builtins`, to write built-in
// outputs such as the viewport index (the two-parameter form writes none).
//
// Optional static members: `writesDepth` and `mayDiscard` (bool, default false: they decide
// between early and late depth testing), `colorOutputs` (int, default 1) and `interpolation` (a std::array<Interpolation, K>
// giving the qualifier of the first K floats of Varyings; the rest are perspective-correct),
// `dualSourceBlend` (bool, default false: the shader writes FragmentOutput::color1, the
// second source that the Src1* blend factors of attachment 0 read).
#pragma once

#include <array>
#include <cstdint>
#include <cstring>
#include <type_traits>

#include "softgpu/math.hpp"
#include "softgpu/pipeline_state.hpp"

namespace softgpu {

/// Interpolation qualifiers of varyings, as in GLSL: perspective-correct (smooth), linear
/// in window space (noperspective), or the provoking (first) vertex's value (flat).
enum class Interpolation : std::uint8_t { Perspective, NoPerspective, Flat };

/// What a vertex shader invocation reads: the fetched attributes by location (converted to
/// float; missing components read as 0, w as 1) and the vertex and instance indices.
struct VertexInput {
  const vec4* attributes = nullptr;
  std::uint32_t vertexIndex = 0;
  std::uint32_t instanceIndex = 0;

  const vec4& attribute(int location) const { return attributes[location]; }
  vec3 attribute3(int location) const { return attributes[location].xyz(); }
  vec2 attribute2(int location) const { return attributes[location].xy(); }
  /// A VertexFormat::U32 attribute: the integer as fetched (not converted to float).
  std::uint32_t u32(int location) const {
    std::uint32_t v;
    std::memcpy(&v, &attributes[location].x, sizeof v);
    return v;
  }
};

/// What a fragment shader invocation reads. With F = Lanes, each lane is one pixel of a
/// 2x2 quad; all lanes of a batch belong to the same primitive, unless the shader declares
/// `static constexpr bool independentLanes = true`: a promise that fragment() computes each
/// lane from that lane's inputs alone, with no derivatives (dFdx, dFdy, texture samples that
/// choose their level of detail) and without reading primitiveId. The pipeline may then shade
/// the pixels of several primitives of a draw, all of one facing, in one batch (small
/// triangles' pixels share quads), and primitiveId is that of one of them.
template <class F, class V> struct FragmentInput {
  V varyings;
  /// Window x, y of the pixel center (x + 0.5, y + 0.5), window depth z, and 1/w.
  vec4T<F> fragCoord;
  bool frontFacing = true;
  std::uint32_t primitiveId = 0;
  /// Sample shading (MultisampleState): the sample this invocation shades (all lanes of a
  /// batch shade the same sample) and its position in the pixel, in [0, 1)^2 from the
  /// top-left corner; fragCoord and the varyings are then taken at that sample. Shading once
  /// per pixel: sample 0 and the pixel center (0.5, 0.5).
  int sampleId = 0;
  vec2 samplePosition{0.5f, 0.5f};
};

/// What a fragment shader writes: `Colors` colors (one per attachment from attachment 0),
/// optionally depth (only read when the shader declares writesDepth), and which lanes it
/// discards. A shader writing several attachments declares `static constexpr int
/// colorOutputs = N` and takes FragmentOutput<F, N>; writing color[k] for k >= N is out of
/// bounds (the sanitizer builds, with _GLIBCXX_ASSERTIONS, catch it).
template <class F, int Colors = 1> struct FragmentOutput {
  static_assert(Colors >= 1 && Colors <= kMaxColorAttachments);
  std::array<vec4T<F>, Colors> color{};
  /// The second source of attachment 0 for dual-source blending (the Src1* blend factors);
  /// read only when the shader declares `static constexpr bool dualSourceBlend = true`.
  vec4T<F> color1{};
  F depth{};
  Mask<F> discarded{};

  void discard(const Mask<F>& lanes) { discarded = discarded || lanes; }
};

/// Built-in outputs of a vertex shader that declares them (the optional third parameter of
/// vertex()), as GLSL's gl_ViewportIndex.
struct VertexBuiltins {
  /// Selects PipelineState::viewports[viewportIndex] (and its scissor) for the primitives
  /// whose provoking vertex this is; an index past the declared viewports selects viewport 0.
  std::uint32_t viewportIndex = 0;
};

namespace detail {
template <class S> concept VertexWithBuiltins =
    requires(const S& s, const VertexInput& in, vec4& pos, VertexBuiltins& builtins) {
      { s.vertex(in, pos, builtins) } -> std::same_as<typename S::template Varyings<float>>;
    };
template <class S> concept VertexWithoutBuiltins = requires(const S& s, const VertexInput& in, vec4& pos) {
  { s.vertex(in, pos) } -> std::same_as<typename S::template Varyings<float>>;
};
}  // namespace detail

template <class S> concept Shader = std::is_copy_constructible_v<S> && requires {
  typename S::template Varyings<float>;
} && (detail::VertexWithBuiltins<S> || detail::VertexWithoutBuiltins<S>);

namespace detail {
/// Whether the shader's vertex() writes VertexBuiltins.
template <class S> constexpr bool shaderWritesBuiltins() { return VertexWithBuiltins<S>; }
template <class S> constexpr bool shaderWritesDepth() {
  if constexpr (requires { S::writesDepth; }) return S::writesDepth;
  return false;
}
template <class S> constexpr int shaderColorOutputs() {
  if constexpr (requires { S::colorOutputs; }) return S::colorOutputs;
  return 1;
}
template <class S> constexpr bool shaderDualSourceBlend() {
  if constexpr (requires { S::dualSourceBlend; }) return S::dualSourceBlend;
  return false;
}
/// Whether the shader declares independentLanes (see FragmentInput).
template <class S> constexpr bool shaderIndependentLanes() {
  if constexpr (requires { S::independentLanes; }) return S::independentLanes;
  return false;
}
template <class S> constexpr bool shaderMayDiscard() {
  if constexpr (requires { S::mayDiscard; }) return S::mayDiscard;
  return false;
}
/// Whether depth (and stencil) tests may run before the shader: it neither writes depth nor
/// discards, so a fragment's fate is known before it is shaded.
template <class S> constexpr bool hasEarlyFragmentTests() { return !shaderWritesDepth<S>() && !shaderMayDiscard<S>(); }
/// Number of floats in the shader's varyings (an empty struct has none).
template <class S> constexpr int varyingFloatCount() {
  using V = typename S::template Varyings<float>;
  if constexpr (std::is_empty_v<V>) return 0;
  else return static_cast<int>(sizeof(V) / sizeof(float));
}
template <class S> constexpr Interpolation interpolationOf(int floatIndex) {
  if constexpr (requires { S::interpolation; }) {
    if (floatIndex < static_cast<int>(S::interpolation.size())) return S::interpolation[floatIndex];
  }
  return Interpolation::Perspective;
}
}  // namespace detail

}  // namespace softgpu

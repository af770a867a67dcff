// The scene of the PBR and image-based-lighting tests (tests/unit/render_pbr_test.cpp,
// render_environment_test.cpp): the built-in UV sphere (radius 1 at the origin) drawn with
// render::PbrShader into an RGBA32F target through the public pipeline, seen from (0, 0, 3)
// down -z, plus the camera ray of a pixel and its hit on the exact sphere, in double, so the
// tests can compute what each pixel should show independently of the renderer.
#pragma once

#include <cmath>
#include <numbers>
#include <optional>
#include <vector>

#include "softgpu/render/pbr_shader.hpp"
#include "softgpu/softgpu.hpp"
#include "support/pipeline_test_util.hpp"

namespace softgpu::ptest {

struct SphereView {
  int size = 64;                 ///< square target, pixels
  double fovY = 42.0 * std::numbers::pi / 180.0;
  dvec3 eye{0.0, 0.0, 3.0};
  int slices = 128, stacks = 64;  ///< tessellation of the sphere
};

/// The world-space unit ray through the center of pixel (px, py) (row 0 at the top).
inline dvec3 pixelRayDirection(const SphereView& view, int px, int py) {
  const double t = std::tan(view.fovY / 2.0);
  const double nx = (2.0 * (px + 0.5) / view.size - 1.0) * t;
  const double ny = (1.0 - 2.0 * (py + 0.5) / view.size) * t;
  return normalize(dvec3(nx, ny, -1.0));
}

/// Where that ray meets the exact unit sphere first, if it does.
inline std::optional<dvec3> sphereHit(const SphereView& view, int px, int py) {
  const dvec3 d = pixelRayDirection(view, px, py), o = view.eye;
  const double b = dot(o, d), c = dot(o, o) - 1.0;
  const double disc = b * b - c;
  if (disc <= 0.0) return std::nullopt;
  return o + d * (-b - std::sqrt(disc));
}

/// Renders the sphere with `shader` (its transforms are set here) and returns the frame.
/// Defined in pbr_sphere.cpp: the pipeline for PbrShader is instantiated there only once.
Frame renderPbrSphere(const SphereView& view, render::PbrShader shader);

/// Linear output for comparisons: no tone curve, no clamp, no encoding.
inline render::ToneMapping linearOutput() {
  render::ToneMapping t;
  t.op = render::ToneMapOperator::None;
  t.clampToUnit = false;
  return t;
}

}  // namespace softgpu::ptest

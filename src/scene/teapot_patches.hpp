// The Utah teapot's data: Martin Newell's 306 control points and the 32 bicubic Bezier
// patches over them (1975), as published in Crow, "The Origins of the Teapot", IEEE CG&A 7(1),
// 1987. Internal to the scene layer; makeTeapot (teapot.cpp) tessellates it.
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

namespace softgpu::teapot {

/// A control point in Newell's own frame: z up, the spout along +x, the bottom at z = 0.
struct ControlPoint {
  float x, y, z;
};

inline constexpr int kControlPointCount = 306;
inline constexpr int kPatchCount = 32;

/// The 4x4 control net of each patch, row-major, as 1-based indices into kControlPoints (the
/// numbering of the published data). Rows run along the patch's u parameter, columns along v.
extern const std::array<std::array<std::uint16_t, 16>, kPatchCount> kPatches;
extern const std::array<ControlPoint, kControlPointCount> kControlPoints;

/// The part each run of patches belongs to: patches [firstPatch, firstPatch + patchCount).
struct Part {
  std::string_view name;
  int firstPatch, patchCount;
};
inline constexpr std::array<Part, 6> kParts{{
    {"rim", 0, 4},
    {"body", 4, 8},
    {"handle", 12, 4},
    {"spout", 16, 4},
    {"lid", 20, 8},
    {"bottom", 28, 4},
}};

}  // namespace softgpu::teapot

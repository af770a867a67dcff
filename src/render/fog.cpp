// Validation of FogSettings (include/softgpu/render/fog.hpp); the factors are inline there.
#include "softgpu/render/fog.hpp"

#include <cmath>
#include <string>

#include "softgpu/error.hpp"

namespace softgpu {

void FogSettings::validate() const {
  const auto fail = [](const std::string& what) { throw ApiError("FogSettings: " + what); };
  if (static_cast<unsigned>(mode) > static_cast<unsigned>(FogMode::Exp2))
    fail("unknown mode " + std::to_string(static_cast<unsigned>(mode)));
  if (static_cast<unsigned>(distance) > static_cast<unsigned>(FogDistance::Planar))
    fail("unknown distance " + std::to_string(static_cast<unsigned>(distance)));
  if (!std::isfinite(color.x) || !std::isfinite(color.y) || !std::isfinite(color.z)) fail("color must be finite");
  if (!std::isfinite(start) || !std::isfinite(end)) fail("start and end must be finite");
  if (mode == FogMode::Linear && !(end != start)) fail("linear fog needs end != start");
  if (!std::isfinite(density) || density < 0.0f) fail("density must be finite and >= 0");
}

}  // namespace softgpu

// The public lookup of the standard sample locations (see include/softgpu/multisample.hpp).
#include <string>

#include "softgpu/detail/sample_locations.hpp"
#include "softgpu/error.hpp"

namespace softgpu {

vec2 standardSamplePosition(int samples, int index) {
  if (!isValidSampleCount(samples))
    throw ApiError("standardSamplePosition: sample count " + std::to_string(samples) + " is not 1, 2, 4, 8 or 16");
  if (index < 0 || index >= samples)
    throw ApiError("standardSamplePosition: sample index " + std::to_string(index) + " is outside 0.." +
                   std::to_string(samples - 1));
  const detail::SampleOffset16 o = detail::standardSampleLocations(samples).at[index];
  return {o.x / 16.0f, o.y / 16.0f};
}

}  // namespace softgpu

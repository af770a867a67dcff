// A uniform environment prefiltered at the smallest sizes that still light a test scene
// evenly: the scene renderer tests need image-based light, not its precision, and the
// default sizes take seconds to prefilter.
#pragma once

#include "softgpu/render/environment.hpp"

namespace softgpu::render::test_support {

inline Environment smallUniformEnvironment(const vec3& radiance) {
  EnvironmentOptions small;
  small.specularSize = 16;
  small.specularLevels = 3;
  small.specularSamples = 16;
  small.lutSize = 16;
  small.lutSamples = 64;
  return Environment::uniform(radiance, small);
}

}  // namespace softgpu::render::test_support

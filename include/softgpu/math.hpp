// The math library: lane-generic vectors and matrices, transforms, projections, cameras.
#pragma once

#include "softgpu/math/camera_math.hpp"
#include "softgpu/math/clip_depth_range.hpp"
#include "softgpu/math/condition.hpp"
#include "softgpu/math/lanes.hpp"
#include "softgpu/math/mat.hpp"
#include "softgpu/math/projection.hpp"
#include "softgpu/math/quaternion.hpp"
#include "softgpu/math/transform.hpp"
#include "softgpu/math/vec.hpp"

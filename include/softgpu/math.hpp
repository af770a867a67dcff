// The math library: lane-generic vectors and matrices, transforms, projections, cameras.
#pragma once

#include "softgpu/math/lanes.hpp"
#include "softgpu/math/mat.hpp"
#include "softgpu/math/vec.hpp"

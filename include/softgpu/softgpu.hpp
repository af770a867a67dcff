// softgpu: a graphics pipeline in software. Include this for the whole public API.
#pragma once

#include "softgpu/buffer.hpp"
#include "softgpu/command_buffer.hpp"
#include "softgpu/derivatives.hpp"
#include "softgpu/device.hpp"
#include "softgpu/error.hpp"
#include "softgpu/format.hpp"
#include "softgpu/image.hpp"
#include "softgpu/math.hpp"
#include "softgpu/pipeline.hpp"
#include "softgpu/pipeline_state.hpp"
#include "softgpu/queue.hpp"
#include "softgpu/sampler.hpp"
#include "softgpu/shader.hpp"
#include "softgpu/statistics.hpp"
#include "softgpu/texture.hpp"
#include "softgpu/texture_functions.hpp"

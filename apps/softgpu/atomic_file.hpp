// The CLI writes its output files through the library's AtomicFile (softgpu/io/atomic_file.hpp).
#pragma once

#include "softgpu/io/atomic_file.hpp"

namespace softgpu::cli {

using softgpu::AtomicFile;

}  // namespace softgpu::cli

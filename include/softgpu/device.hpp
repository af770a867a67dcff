// The Device: the root object. It creates pipelines for shader types, owns the worker
// threads, and gives access to the queue that executes command buffers.
#pragma once

#include <memory>

#include "softgpu/pipeline.hpp"
#include "softgpu/queue.hpp"

namespace softgpu {

struct DeviceOptions {
  /// Worker threads for rendering; 0 means one per hardware core.
  int threads = 0;
  /// Screen tile size in pixels (a power of two, 8 to 256); each tile is one unit of
  /// backend work with its own bin.
  int tileSize = 64;
  /// Hidden surface removal: within a tile, opaque early-tested primitives are depth-tested
  /// first and shaded only where they stay visible, as tile-based GPUs do. The image is the
  /// same either way; fewer fragments are shaded (PipelineStatistics::fragmentsShaded).
  bool hiddenSurfaceRemoval = true;
};

class Device {
 public:
  explicit Device(const DeviceOptions& options = {});
  ~Device();
  Device(const Device&) = delete;
  Device& operator=(const Device&) = delete;

  /// A pipeline for shader type S with baked state; `shader` gives the initial uniforms
  /// (the shader object's members), replaced by CommandBuffer::setUniforms.
  template <Shader S> Pipeline<S> createPipeline(const PipelineState& state, const S& shader = S{}) {
    return Pipeline<S>(state, shader);
  }

  Queue& queue();
  int threadCount() const;
  const DeviceOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace softgpu

// Command recording with validation at record time, so a misuse is reported where it
// happens (see include/softgpu/command_buffer.hpp).
#include "softgpu/command_buffer.hpp"

#include <string>

namespace softgpu {

void CommandBuffer::beginRendering(const RenderTarget& target, const ClearValues& clear) {
  if (inRendering_) throw ApiError("beginRendering: rendering has already begun (missing endRendering)");
  inRendering_ = true;
  commands_.push_back(command::BeginRendering{target, clear});
}

void CommandBuffer::endRendering() {
  if (!inRendering_) throw ApiError("endRendering: rendering has not begun");
  inRendering_ = false;
  commands_.push_back(command::EndRendering{});
}

void CommandBuffer::bindPipeline(const PipelineBase& pipeline) {
  boundPipeline_ = &pipeline;
  boundShaderType_ = pipeline.shaderType();
  commands_.push_back(command::BindPipeline{&pipeline});
}

void CommandBuffer::bindVertexBuffer(std::uint32_t binding, const Buffer& buffer, std::size_t offset) {
  if (binding >= kMaxVertexBindings) throw ApiError("bindVertexBuffer: binding " + std::to_string(binding) + " is out of range");
  if (offset > buffer.size()) throw ApiError("bindVertexBuffer: offset " + std::to_string(offset) + " is past the buffer's end");
  commands_.push_back(command::BindVertexBuffer{binding, &buffer, offset});
}

void CommandBuffer::bindIndexBuffer(const Buffer& buffer, IndexType type, std::size_t offset) {
  if (offset > buffer.size()) throw ApiError("bindIndexBuffer: offset " + std::to_string(offset) + " is past the buffer's end");
  indexBound_ = true;
  commands_.push_back(command::BindIndexBuffer{&buffer, type, offset});
}

void CommandBuffer::requireDrawable(const char* what) const {
  if (!inRendering_) throw ApiError(std::string(what) + ": called outside beginRendering/endRendering");
  if (boundPipeline_ == nullptr) throw ApiError(std::string(what) + ": no pipeline is bound");
}

std::uint32_t CommandBuffer::draw(std::uint32_t vertexCount, std::uint32_t instanceCount, std::uint32_t firstVertex,
                                  std::uint32_t firstInstance) {
  requireDrawable("draw");
  commands_.push_back(command::Draw{false, vertexCount, instanceCount, firstVertex, 0, firstInstance});
  return drawCount_++;
}

std::uint32_t CommandBuffer::drawIndexed(std::uint32_t indexCount, std::uint32_t instanceCount, std::uint32_t firstIndex,
                                         std::int32_t vertexOffset, std::uint32_t firstInstance) {
  requireDrawable("drawIndexed");
  if (!indexBound_) throw ApiError("drawIndexed: no index buffer is bound");
  commands_.push_back(command::Draw{true, indexCount, instanceCount, firstIndex, vertexOffset, firstInstance});
  return drawCount_++;
}

void CommandBuffer::reset() {
  commands_.clear();
  uniforms_.reset();
  inRendering_ = false;
  indexBound_ = false;
  boundPipeline_ = nullptr;
  boundShaderType_ = typeid(void);
  drawCount_ = 0;
}

}  // namespace softgpu

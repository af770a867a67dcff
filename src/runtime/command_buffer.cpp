// Command recording with validation at record time, so a misuse is reported where it
// happens (see include/softgpu/command_buffer.hpp).
#include "softgpu/command_buffer.hpp"

#include <string>

namespace softgpu {

void CommandBuffer::beginRendering(const RenderTarget& target, const ClearValues& clear, const StoreOps& store) {
  if (inRendering_) throw ApiError("beginRendering: rendering has already begun (missing endRendering)");
  inRendering_ = true;
  renderSamples_ = target.depth ? target.depth->samples() : 1;
  for (int i = 0; i < target.colorCount && i < kMaxColorAttachments; ++i)
    if (target.color[i]) renderSamples_ = target.color[i]->samples();
  commands_.push_back(command::BeginRendering{target, clear, store});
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

void CommandBuffer::setStencilReference(StencilFace faces, std::uint32_t reference) {
  const auto bits = static_cast<std::uint8_t>(faces);
  if (bits < 1 || bits > 3)
    throw ApiError("setStencilReference: faces " + std::to_string(bits) + " is not Front, Back or FrontAndBack");
  stencilReferenceSet_ |= bits;
  commands_.push_back(command::SetStencilReference{faces, reference});
}

void CommandBuffer::requireDrawable(const char* what) const {
  if (!inRendering_) throw ApiError(std::string(what) + ": called outside beginRendering/endRendering");
  if (boundPipeline_ == nullptr) throw ApiError(std::string(what) + ": no pipeline is bound");
  // Vulkan requires dynamic state to be set before a draw that uses it.
  const StencilState& stencil = boundPipeline_->state().stencil;
  if (stencil.testEnable && stencil.dynamicReference && stencilReferenceSet_ != 3)
    throw ApiError(std::string(what) + ": the bound pipeline's stencil reference is dynamic, but "
                   "setStencilReference has not set it for both faces");
  const int samples = boundPipeline_->state().multisample.rasterizationSamples;
  if (samples != renderSamples_)
    throw ApiError(std::string(what) + ": the pipeline's multisample.rasterizationSamples is " + std::to_string(samples) +
                   " but the render target has " + std::to_string(renderSamples_) + " samples");
}

void CommandBuffer::resolveImage(const Image& source, Image& destination, ResolveMode mode) {
  const auto fail = [](const std::string& what) { throw ApiError("resolveImage: " + what); };
  if (inRendering_) fail("called inside beginRendering/endRendering");
  if (source.samples() < 2) fail("the source has 1 sample (nothing to resolve)");
  if (destination.samples() != 1)
    fail("the destination has " + std::to_string(destination.samples()) + " samples, it must have 1");
  if (source.width() != destination.width() || source.height() != destination.height())
    fail("the source is " + std::to_string(source.width()) + "x" + std::to_string(source.height()) +
         ", the destination " + std::to_string(destination.width()) + "x" + std::to_string(destination.height()));
  if (source.format() != destination.format())
    fail("the source format " + std::string(formatName(source.format())) + " differs from the destination's " +
         std::string(formatName(destination.format())));
  if (static_cast<unsigned>(mode) > static_cast<unsigned>(ResolveMode::Max)) fail("unknown resolve mode");
  if (!isDepthFormat(source.format()) && mode != ResolveMode::Average && mode != ResolveMode::SampleZero)
    fail("color images resolve with Average or SampleZero only");
  commands_.push_back(command::ResolveImage{&source, &destination, mode});
}

void CommandBuffer::copyImageToTexture(const Image& source, Texture& destination, int level, int layer) {
  const auto fail = [](const std::string& what) { throw ApiError("copyImageToTexture: " + what); };
  if (inRendering_) fail("called inside beginRendering/endRendering");
  if (source.samples() != 1)
    fail("the source has " + std::to_string(source.samples()) + " samples (resolve it first)");
  if (level < 0 || level >= destination.levels())
    fail("level " + std::to_string(level) + " is outside the texture's " + std::to_string(destination.levels()) +
         " levels");
  if (layer < 0 || layer >= destination.layers())
    fail("layer " + std::to_string(layer) + " is outside the texture's " + std::to_string(destination.layers()) +
         " layers");
  if (destination.type() == TextureType::Tex3D) fail("3D textures are not a copy destination");
  if (source.format() != destination.format())
    fail("the source format " + std::string(formatName(source.format())) + " differs from the texture's " +
         std::string(formatName(destination.format())));
  if (source.width() != destination.width(level) || source.height() != destination.height(level))
    fail("the source is " + std::to_string(source.width()) + "x" + std::to_string(source.height()) + ", level " +
         std::to_string(level) + " is " + std::to_string(destination.width(level)) + "x" +
         std::to_string(destination.height(level)));
  commands_.push_back(command::CopyImageToTexture{&source, &destination, level, layer});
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

void detail::validateIndirectRange(const command::DrawIndirect& d, std::size_t bufferSize) {
  const char* what = d.indexed ? "drawIndexedIndirect" : "drawIndirect";
  const std::size_t record = d.indexed ? sizeof(DrawIndexedIndirectCommand) : sizeof(DrawIndirectCommand);
  if (d.offset % 4 != 0) throw ApiError(std::string(what) + ": offset " + std::to_string(d.offset) + " is not a multiple of 4");
  if (d.drawCount > 1 && (d.stride % 4 != 0 || d.stride < record))
    throw ApiError(std::string(what) + ": stride " + std::to_string(d.stride) + " must be a multiple of 4 and at least " +
                   std::to_string(record));
  if (d.drawCount == 0) return;
  // In 64 bits: drawCount and stride are 32-bit, so the end cannot overflow.
  const std::uint64_t end = std::uint64_t(d.offset) + std::uint64_t(d.drawCount - 1) * d.stride + record;
  if (end > bufferSize)
    throw ApiError(std::string(what) + ": " + std::to_string(d.drawCount) + " records of " + std::to_string(record) +
                   " bytes from offset " + std::to_string(d.offset) + " with stride " + std::to_string(d.stride) +
                   " end at byte " + std::to_string(end) + ", past the buffer's " + std::to_string(bufferSize) + " bytes");
}

std::uint32_t CommandBuffer::drawIndirect(const Buffer& buffer, std::size_t offset, std::uint32_t drawCount,
                                          std::uint32_t stride) {
  requireDrawable("drawIndirect");
  const command::DrawIndirect d{false, &buffer, offset, drawCount, stride};
  detail::validateIndirectRange(d, buffer.size());
  commands_.push_back(d);
  return drawCount_++;
}

std::uint32_t CommandBuffer::drawIndexedIndirect(const Buffer& buffer, std::size_t offset, std::uint32_t drawCount,
                                                 std::uint32_t stride) {
  requireDrawable("drawIndexedIndirect");
  if (!indexBound_) throw ApiError("drawIndexedIndirect: no index buffer is bound");
  const command::DrawIndirect d{true, &buffer, offset, drawCount, stride};
  detail::validateIndirectRange(d, buffer.size());
  commands_.push_back(d);
  return drawCount_++;
}

void CommandBuffer::reset() {
  commands_.clear();
  uniforms_.reset();
  inRendering_ = false;
  indexBound_ = false;
  stencilReferenceSet_ = 0;
  renderSamples_ = 1;
  boundPipeline_ = nullptr;
  boundShaderType_ = typeid(void);
  drawCount_ = 0;
}

}  // namespace softgpu

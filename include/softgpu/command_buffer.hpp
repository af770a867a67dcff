// Command recording: what to draw, into what, with which pipeline, buffers and uniforms.
// A CommandBuffer is recorded on the application's thread and executed by a Queue. The
// resources it names (images, buffers, pipelines) must outlive the submission.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <typeindex>
#include <variant>
#include <vector>

#include "softgpu/buffer.hpp"
#include "softgpu/detail/object_arena.hpp"
#include "softgpu/error.hpp"
#include "softgpu/image.hpp"
#include "softgpu/pipeline.hpp"
#include "softgpu/texture.hpp"

namespace softgpu {

struct RenderTarget {
  std::array<Image*, kMaxColorAttachments> color{};
  int colorCount = 0;
  Image* depth = nullptr;

  static RenderTarget of(Image* color0, Image* depthImage = nullptr) {
    RenderTarget t;
    t.color[0] = color0;
    t.colorCount = color0 ? 1 : 0;
    t.depth = depthImage;
    return t;
  }
};

/// Attachments with a value here are cleared when rendering begins; the rest are loaded.
struct ClearValues {
  std::array<std::optional<vec4>, kMaxColorAttachments> color{};
  std::optional<float> depth;
  /// The stencil aspect of a depth/stencil attachment (its low 8 bits; VkClearDepthStencilValue).
  std::optional<std::uint32_t> stencil;
};

/// Whether an attachment's contents are kept when rendering ends (VkAttachmentStoreOp).
/// DontCare says the pass's results in it are not needed afterwards, like a depth buffer that
/// only served the depth test: its contents are then undefined (softgpu skips writing its
/// tiles back, which saves a frame's worth of memory traffic, but may have written part of it).
enum class StoreOp : std::uint8_t { Store, DontCare };

/// The store op of each attachment of a pass; the depth one covers depth and stencil.
struct StoreOps {
  std::array<StoreOp, kMaxColorAttachments> color{};
  StoreOp depth = StoreOp::Store;
};

/// Which faces' state a dynamic stencil command sets (VkStencilFaceFlags).
enum class StencilFace : std::uint8_t { Front = 1, Back = 2, FrontAndBack = 3 };

namespace command {
struct BeginRendering {
  RenderTarget target;
  ClearValues clear;
  StoreOps store;
};
struct EndRendering {};
struct BindPipeline {
  const PipelineBase* pipeline;
};
struct SetUniforms {
  const void* shader;
};
struct BindVertexBuffer {
  std::uint32_t binding;
  const Buffer* buffer;
  std::size_t offset;
};
struct BindIndexBuffer {
  const Buffer* buffer;
  IndexType type;
  std::size_t offset;
};
struct SetStencilReference {
  StencilFace faces;
  std::uint32_t reference;
};
struct Draw {
  bool indexed;
  std::uint32_t count;  ///< vertices, or indices when indexed
  std::uint32_t instanceCount;
  std::uint32_t first;  ///< first vertex, or first index when indexed
  std::int32_t vertexOffset;
  std::uint32_t firstInstance;
};
/// drawCount draws whose parameters are read from `buffer` when the command executes.
struct DrawIndirect {
  bool indexed;
  const Buffer* buffer;
  std::size_t offset;
  std::uint32_t drawCount;
  std::uint32_t stride;
};
struct ResolveImage {
  const Image* source;
  Image* destination;
  ResolveMode mode;
};
struct CopyImageToTexture {
  const Image* source;
  Texture* destination;
  int level;
  int layer;
};
}  // namespace command

/// The parameters of one indirect draw, laid out as VkDrawIndirectCommand (16 bytes).
struct DrawIndirectCommand {
  std::uint32_t vertexCount = 0;
  std::uint32_t instanceCount = 0;
  std::uint32_t firstVertex = 0;
  std::uint32_t firstInstance = 0;
};
/// The parameters of one indexed indirect draw, laid out as VkDrawIndexedIndirectCommand
/// (20 bytes).
struct DrawIndexedIndirectCommand {
  std::uint32_t indexCount = 0;
  std::uint32_t instanceCount = 0;
  std::uint32_t firstIndex = 0;
  std::int32_t vertexOffset = 0;
  std::uint32_t firstInstance = 0;
};
static_assert(sizeof(DrawIndirectCommand) == 16 && sizeof(DrawIndexedIndirectCommand) == 20);

namespace detail {
/// Throws ApiError when the records of an indirect draw do not lie inside a buffer of
/// bufferSize bytes, or offset or stride break Vulkan's alignment rules.
void validateIndirectRange(const command::DrawIndirect& draw, std::size_t bufferSize);
}  // namespace detail

using Command = std::variant<command::BeginRendering, command::EndRendering, command::BindPipeline,
                             command::SetUniforms, command::BindVertexBuffer, command::BindIndexBuffer,
                             command::Draw, command::DrawIndirect, command::SetStencilReference,
                             command::ResolveImage, command::CopyImageToTexture>;

class CommandBuffer {
 public:
  /// Attachments with a clear value are cleared, the others loaded; `store` says which keep
  /// what the pass renders (all of them by default).
  void beginRendering(const RenderTarget& target, const ClearValues& clear = {}, const StoreOps& store = {});
  void endRendering();
  void bindPipeline(const PipelineBase& pipeline);
  /// Replaces the bound pipeline's uniforms (its shader object) for the draws that follow.
  template <Shader S> void setUniforms(const S& shader) {
    if (boundShaderType_ != std::type_index(typeid(S)))
      throw ApiError("setUniforms: the shader type does not match the bound pipeline's");
    commands_.push_back(command::SetUniforms{uniforms_.copy(shader)});
  }
  void bindVertexBuffer(std::uint32_t binding, const Buffer& buffer, std::size_t offset = 0);
  void bindIndexBuffer(const Buffer& buffer, IndexType type, std::size_t offset = 0);
  /// vkCmdSetStencilReference: the stencil reference of the given faces for the draws that
  /// follow, used by pipelines whose StencilState::dynamicReference is set (others keep their
  /// own). Like Vulkan dynamic state it lasts until set again, across pipelines and passes.
  void setStencilReference(StencilFace faces, std::uint32_t reference);
  /// Records a draw and returns its index among this buffer's draws (for statistics).
  std::uint32_t draw(std::uint32_t vertexCount, std::uint32_t instanceCount = 1, std::uint32_t firstVertex = 0,
                     std::uint32_t firstInstance = 0);
  std::uint32_t drawIndexed(std::uint32_t indexCount, std::uint32_t instanceCount = 1, std::uint32_t firstIndex = 0,
                            std::int32_t vertexOffset = 0, std::uint32_t firstInstance = 0);
  /// Indirect draws (Vulkan "Indirect drawing", vkCmdDrawIndirect):
  /// drawCount DrawIndirectCommand records read from `buffer` at offset, offset + stride, ...
  /// when the command buffer executes, so the buffer may be written after recording. offset
  /// and stride must be multiples of 4, stride at least the record size when drawCount > 1,
  /// and every record must lie inside the buffer (checked here and again at submit). All the
  /// draws of one call share one draw index (their statistics add up).
  std::uint32_t drawIndirect(const Buffer& buffer, std::size_t offset, std::uint32_t drawCount = 1,
                             std::uint32_t stride = sizeof(DrawIndirectCommand));
  /// The same with DrawIndexedIndirectCommand records and the bound index buffer.
  std::uint32_t drawIndexedIndirect(const Buffer& buffer, std::size_t offset, std::uint32_t drawCount = 1,
                                    std::uint32_t stride = sizeof(DrawIndexedIndirectCommand));
  /// Resolves the multisampled `source` into the 1-sample `destination` of the same size and
  /// format (Vulkan vkCmdResolveImage, plus the depth resolve modes of resolve attachments):
  /// color averages (sRGB in linear space) or takes sample 0, depth takes any ResolveMode.
  /// Recorded outside beginRendering/endRendering; runs after the commands before it.
  void resolveImage(const Image& source, Image& destination, ResolveMode mode = ResolveMode::Average);
  /// Copies a rendered 1-sample image into one level and layer of a texture (Vulkan
  /// vkCmdCopyImage into a sampled image), e.g. a depth attachment into a shadow map or a cube
  /// face. The format must be the texture's and the size the level's; 3D textures are refused.
  /// Recorded outside beginRendering/endRendering; runs after the commands before it, so the
  /// draws after it sample the copied texels.
  void copyImageToTexture(const Image& source, Texture& destination, int level = 0, int layer = 0);
  /// Forgets every command, keeping the memory for the next recording.
  void reset();

  const std::vector<Command>& commands() const { return commands_; }
  std::uint32_t drawCount() const { return drawCount_; }

 private:
  void requireDrawable(const char* what) const;

  std::vector<Command> commands_;
  detail::ObjectArena uniforms_;
  bool inRendering_ = false;
  bool indexBound_ = false;
  std::uint8_t stencilReferenceSet_ = 0;  ///< StencilFace bits set so far
  int renderSamples_ = 1;  ///< sample count of the current render target
  const PipelineBase* boundPipeline_ = nullptr;
  std::type_index boundShaderType_ = typeid(void);
  std::uint32_t drawCount_ = 0;
};

}  // namespace softgpu

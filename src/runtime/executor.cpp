// Command execution (see executor.hpp).
#include "executor.hpp"

#include <chrono>
#include <cstring>
#include <string>

#include "pipeline/frontend/draw_frontend.hpp"
#include "pipeline/frontend/primitive_setup.hpp"
#include "pipeline/raster/tile_backend.hpp"
#include "resolve.hpp"
#include "softgpu/error.hpp"

namespace softgpu::detail {

namespace {

/// Checks a render target and returns its size and sample count.
void validateTarget(const RenderTarget& t, int& width, int& height, int& samples) {
  width = height = -1;
  // attachment: the color index, or -1 for depth (names are built only for a message).
  const auto take = [&](const Image* image, int attachment) {
    if (width < 0) {
      width = image->width();
      height = image->height();
      samples = image->samples();
    } else if (image->samples() != samples) {
      const std::string name = attachment < 0 ? "the depth attachment" : "color attachment " + std::to_string(attachment);
      throw ApiError("beginRendering: " + name + " has " + std::to_string(image->samples()) +
                     " samples, other attachments have " + std::to_string(samples));
    } else if (image->width() != width || image->height() != height) {
      const std::string name = attachment < 0 ? "the depth attachment" : "color attachment " + std::to_string(attachment);
      throw ApiError("beginRendering: " + name + " is " + std::to_string(image->width()) + "x" +
                     std::to_string(image->height()) + ", other attachments are " + std::to_string(width) + "x" +
                     std::to_string(height));
    }
  };
  if (t.colorCount < 0 || t.colorCount > kMaxColorAttachments)
    throw ApiError("beginRendering: colorCount must be 0.." + std::to_string(kMaxColorAttachments));
  for (int i = 0; i < t.colorCount; ++i) {
    if (t.color[i] == nullptr) throw ApiError("beginRendering: color attachment " + std::to_string(i) + " is null");
    if (isDepthFormat(t.color[i]->format()))
      throw ApiError("beginRendering: color attachment " + std::to_string(i) + " has depth format " +
                     std::string(formatName(t.color[i]->format())));
    take(t.color[i], i);
  }
  if (t.depth) {
    if (!isDepthFormat(t.depth->format()))
      throw ApiError("beginRendering: the depth attachment has color format " +
                     std::string(formatName(t.depth->format())));
    take(t.depth, -1);
  }
  if (width < 0) throw ApiError("beginRendering: the render target has no attachment");
}

}  // namespace

Executor::Executor(int threads, int tileSize, bool hiddenSurfaceRemoval)
    : pool_(threads), tileSize_(tileSize) {
  countersByWorker_.resize(pool_.size());
  tileStateByWorker_.resize(pool_.size());
  for (TileState& state : tileStateByWorker_) {
    state.hiddenSurfaceRemoval = hiddenSurfaceRemoval;
    state.hiZ.reserve(tileSize);
    state.visibility.reserve(tileSize);
  }
}

namespace {
/// Setup records a pass may hold before the frontend flushes the bins mid-pass (BinFlusher):
/// 936k tiny triangles take some 230 MB of records, which would otherwise all be resident.
constexpr std::uint64_t kRecordBudget = std::uint64_t{64} << 20;

using Clock = std::chrono::steady_clock;
double millisecondsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}
}  // namespace

namespace {
/// Indirect records are read when the commands execute; a buffer replaced by a smaller one
/// since recording is reported before any work starts.
void validateIndirectDraws(const CommandBuffer& commands) {
  for (const Command& c : commands.commands())
    if (const auto* indirect = std::get_if<command::DrawIndirect>(&c))
      validateIndirectRange(*indirect, indirect->buffer->size());
}

/// Record k of an indirect draw (its range was validated).
command::Draw readIndirectDraw(const command::DrawIndirect& d, std::uint32_t k) {
  const std::byte* record = d.buffer->data() + d.offset + std::size_t(k) * d.stride;
  if (d.indexed) {
    DrawIndexedIndirectCommand r;
    std::memcpy(&r, record, sizeof r);
    return {true, r.indexCount, r.instanceCount, r.firstIndex, r.vertexOffset, r.firstInstance};
  }
  DrawIndirectCommand r;
  std::memcpy(&r, record, sizeof r);
  return {false, r.vertexCount, r.instanceCount, r.firstVertex, 0, r.firstInstance};
}
}  // namespace

void Executor::execute(const CommandBuffer& commands, std::vector<PipelineStatistics>& drawStatistics,
                       StageTimings& timings) {
  timings = {};
  validateIndirectDraws(commands);
  drawStatistics.assign(commands.drawCount(), PipelineStatistics{});
  for (auto& counters : countersByWorker_) counters.assign(commands.drawCount(), FragmentCounters{});

  const PipelineBase* pipeline = nullptr;
  const void* uniforms = nullptr;
  std::array<VertexStream, kMaxVertexBindings> streams{};
  IndexSource indices;
  int width = 0, height = 0, samples = 1;
  std::uint32_t drawIndex = 0;
  std::uint32_t dynamicStencilReference[2] = {0, 0};  // front, back
  // A draw's frontend, timed without the bin flushes it triggers (those are backend work).
  const auto runFrontend = [&](const auto& run) {
    FrontendTarget target{arena_, bins_, pool_, width, height, this, kRecordBudget};
    const Clock::time_point start = Clock::now();
    flushMs_ = 0.0;
    run(target);
    timings.frontendMs += millisecondsSince(start) - flushMs_;
    timings.backendMs += flushMs_;
  };

  for (const Command& c : commands.commands()) {
    if (const auto* begin = std::get_if<command::BeginRendering>(&c)) {
      validateTarget(begin->target, width, height, samples);
      bins_.configure(width, height, tileSize_);
      pass_ = begin;
      drawStatistics_ = &drawStatistics;
      passFlushed_ = false;
    } else if (std::holds_alternative<command::EndRendering>(c)) {
      const Clock::time_point start = Clock::now();
      renderBins(true);
      arena_.reset();
      timings.backendMs += millisecondsSince(start);
      pass_ = nullptr;
    } else if (const auto* resolve = std::get_if<command::ResolveImage>(&c)) {
      const Clock::time_point start = Clock::now();
      resolveImage(*resolve, pool_);
      timings.backendMs += millisecondsSince(start);
    } else if (const auto* copy = std::get_if<command::CopyImageToTexture>(&c)) {
      copy->destination->upload(copy->level, copy->layer, *copy->source);
    } else if (const auto* bind = std::get_if<command::BindPipeline>(&c)) {
      pipeline = bind->pipeline;
      uniforms = pipeline->initialShader();
    } else if (const auto* set = std::get_if<command::SetUniforms>(&c)) {
      uniforms = set->shader;
    } else if (const auto* vb = std::get_if<command::BindVertexBuffer>(&c)) {
      streams[vb->binding] = {vb->buffer->data() + vb->offset, vb->buffer->size() - vb->offset};
    } else if (const auto* ib = std::get_if<command::BindIndexBuffer>(&c)) {
      indices = {ib->buffer->data() + ib->offset, ib->buffer->size() - ib->offset, ib->type};
    } else if (const auto* ref = std::get_if<command::SetStencilReference>(&c)) {
      if (static_cast<int>(ref->faces) & static_cast<int>(StencilFace::Front)) dynamicStencilReference[0] = ref->reference;
      if (static_cast<int>(ref->faces) & static_cast<int>(StencilFace::Back)) dynamicStencilReference[1] = ref->reference;
    } else if (const auto* draw = std::get_if<command::Draw>(&c)) {
      DrawInput input = drawInput(*pipeline, uniforms, drawIndex, streams, indices, *pass_, dynamicStencilReference);
      input.params = *draw;
      runFrontend([&](FrontendTarget& target) { runDrawFrontend(input, target, drawStatistics[drawIndex]); });
      ++drawIndex;
    } else if (const auto* indirect = std::get_if<command::DrawIndirect>(&c)) {
      DrawInput input = drawInput(*pipeline, uniforms, drawIndex, streams, indices, *pass_, dynamicStencilReference);
      runFrontend([&](FrontendTarget& target) {
        for (std::uint32_t k = 0; k < indirect->drawCount; ++k) {
          input.params = readIndirectDraw(*indirect, k);
          runDrawFrontend(input, target, drawStatistics[drawIndex]);
        }
      });
      ++drawIndex;
    }
  }
}

DrawInput Executor::drawInput(const PipelineBase& pipeline, const void* uniforms, std::uint32_t drawIndex,
                              const std::array<VertexStream, kMaxVertexBindings>& streams, const IndexSource& indices,
                              const command::BeginRendering& pass, const std::uint32_t (&dynamicStencilReference)[2]) {
  auto* context = new (arena_.allocate<DrawContext>()) DrawContext;
  context->state = &pipeline.state();
  context->kernels = &pipeline.kernels();
  context->shader = uniforms;
  context->drawIndex = drawIndex;
  const StencilState& stencil = pipeline.state().stencil;
  context->stencilReference[0] = stencil.dynamicReference ? dynamicStencilReference[0] : stencil.front.reference;
  context->stencilReference[1] = stencil.dynamicReference ? dynamicStencilReference[1] : stencil.back.reference;
  for (int i = 0; i < viewportCount(pipeline.state()); ++i)
    context->depthRanges[i] = viewportDepthRange(pipeline.state(), i);
  context->hasDepthAttachment = pass.target.depth != nullptr;
  if (pass.target.depth) context->depthFormat = pass.target.depth->format();
  DrawInput input;
  input.draw = context;
  input.fetch = makeVertexFetch(pipeline.state().vertexLayout, streams);
  input.indices = indices;
  return input;
}

void Executor::flushBins() {
  const Clock::time_point start = Clock::now();
  renderBins(false);
  bins_.reset();
  passFlushed_ = true;
  flushMs_ += millisecondsSince(start);
}

void Executor::renderBins(bool passEnds) {
  const command::BeginRendering& pass = *pass_;
  std::vector<PipelineStatistics>& drawStatistics = *drawStatistics_;
  // After a flush the attachments hold the pass so far: every aspect is loaded.
  const ClearValues clear = passFlushed_ ? ClearValues{} : pass.clear;
  const StoreOps store = passEnds ? pass.store : StoreOps{};
  AttachmentSet attachments;
  attachments.color = pass.target.color;
  attachments.colorCount = pass.target.colorCount;
  attachments.depth = pass.target.depth;
  const Image* first = pass.target.colorCount > 0 ? pass.target.color[0] : pass.target.depth;
  attachments.samples = first->samples();
  attachments.height = first->height();
  // Every worker's tile images exist before the tiles are shared out, whichever worker gets
  // which tiles (a frame allocates nothing once the formats have been seen).
  for (TileState& state : tileStateByWorker_) state.memory.prepare(attachments, bins_.tileSize());
  pool_.parallelFor(bins_.tileCount(), [&](int tile, int worker) {
    renderTile(bins_, tile, attachments, clear, store, countersByWorker_[worker], tileStateByWorker_[worker]);
  });
  for (auto& counters : countersByWorker_) {
    for (std::size_t d = 0; d < counters.size(); ++d) {
      drawStatistics[d].fragmentsShaded += counters[d].fragmentsShaded;
      drawStatistics[d].depthTestPasses += counters[d].depthTestPasses;
      drawStatistics[d].hiZRejectedBlocks += counters[d].hiZRejectedBlocks;
      counters[d] = {};
    }
  }
}

}  // namespace softgpu::detail

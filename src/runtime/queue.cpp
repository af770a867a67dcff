// Submission and fences. Execution is synchronous for now: submit() returns a signaled fence.
#include "softgpu/queue.hpp"

#include "executor.hpp"
#include "softgpu/error.hpp"

namespace softgpu {

namespace detail {
struct SubmissionState {
  bool done = false;
  std::vector<PipelineStatistics> drawStatistics;
  StageTimings timings;
};
}  // namespace detail

Fence Queue::submit(const CommandBuffer& commands) {
  Fence fence;
  if (recycled_ && recycled_.use_count() == 1) {
    fence.state_ = std::move(recycled_);
    fence.state_->done = false;
  } else {
    fence.state_ = std::make_shared<detail::SubmissionState>();
  }
  recycled_ = fence.state_;
  executor_->execute(commands, fence.state_->drawStatistics, fence.state_->timings);
  fence.state_->done = true;
  return fence;
}

void Queue::waitIdle() {}

void Fence::wait() const {
  if (!state_) throw ApiError("Fence::wait: the fence belongs to no submission");
}

bool Fence::signaled() const { return state_ && state_->done; }

const std::vector<PipelineStatistics>& Fence::drawStatistics() const {
  if (!state_) throw ApiError("Fence::drawStatistics: the fence belongs to no submission");
  return state_->drawStatistics;
}

const StageTimings& Fence::stageTimings() const {
  if (!state_) throw ApiError("Fence::stageTimings: the fence belongs to no submission");
  return state_->timings;
}

}  // namespace softgpu

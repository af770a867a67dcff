// The Queue executes submitted command buffers; a Fence tells when a submission is done and
// holds the statistics of its draws.
#pragma once

#include <memory>
#include <vector>

#include "softgpu/command_buffer.hpp"
#include "softgpu/statistics.hpp"

namespace softgpu {

namespace detail {
class Executor;
struct SubmissionState;
}  // namespace detail

class Fence {
 public:
  Fence() = default;
  /// Blocks until the submission has executed.
  void wait() const;
  bool signaled() const;
  /// Statistics of each draw of the submitted command buffer, by draw index (after wait()).
  const std::vector<PipelineStatistics>& drawStatistics() const;
  /// Time spent in the frontend and the backend (after wait()).
  const StageTimings& stageTimings() const;

 private:
  friend class Queue;
  std::shared_ptr<detail::SubmissionState> state_;
};

class Queue {
 public:
  explicit Queue(detail::Executor& executor) : executor_(&executor) {}
  /// Executes the command buffer (synchronously in this version: the fence is signaled when
  /// submit returns). Throws ApiError for an invalid command sequence.
  Fence submit(const CommandBuffer& commands);
  void waitIdle();

 private:
  detail::Executor* executor_;
  /// The last submission's state, reused when no fence holds it any more, so that a frame
  /// in the steady state allocates nothing.
  std::shared_ptr<detail::SubmissionState> recycled_;
};

}  // namespace softgpu

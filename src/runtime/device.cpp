// The Device: options, worker threads and the queue.
#include "softgpu/device.hpp"

#include <bit>
#include <string>
#include <thread>

#include "executor.hpp"
#include "softgpu/error.hpp"

namespace softgpu {

struct Device::Impl {
  DeviceOptions options;
  detail::Executor executor;
  Queue queue;

  explicit Impl(const DeviceOptions& o)
      : options(o), executor(o.threads, o.tileSize, o.hiddenSurfaceRemoval), queue(executor) {}
};

namespace {
DeviceOptions resolve(DeviceOptions o) {
  if (o.threads < 0 || o.threads > 1024) throw ApiError("Device: threads must be 0..1024, not " + std::to_string(o.threads));
  if (o.threads == 0) o.threads = std::max(1u, std::thread::hardware_concurrency());
  if (o.tileSize < 8 || o.tileSize > 256 || !std::has_single_bit(static_cast<unsigned>(o.tileSize)))
    throw ApiError("Device: tileSize must be a power of two from 8 to 256, not " + std::to_string(o.tileSize));
  return o;
}
}  // namespace

Device::Device(const DeviceOptions& options) : impl_(std::make_unique<Impl>(resolve(options))) {}
Device::~Device() = default;

Queue& Device::queue() { return impl_->queue; }
int Device::threadCount() const { return impl_->options.threads; }
const DeviceOptions& Device::options() const { return impl_->options; }

}  // namespace softgpu

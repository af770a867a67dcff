// Write-to-temporary-then-rename output files, on POSIX calls so that every failure has an
// errno to report and the data can be fsync'ed before the rename makes it visible.
#include "softgpu/io/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <string>
#include <utility>

#include "softgpu/io/io_error.hpp"

namespace softgpu {
namespace {

/// "TARGET: cannot write (STEP TEMP): strerror", naming the file the user asked for first. The
/// caller passes errno straight in: no argument allocates, so nothing can change it first.
[[noreturn]] void throwErrno(int error, const std::filesystem::path& target, const char* step,
                             const std::filesystem::path& temp) {
  throw IoError(target, std::string("cannot write (") + step + " " + temp.string() + "): " + std::strerror(error));
}

/// Tells apart the temporary files of one process, which may write the same target from two threads.
std::atomic<unsigned> temporaryCounter{0};

}  // namespace

AtomicFile::AtomicFile(std::filesystem::path target) : target_(std::move(target)) {
  // Built by appending: g++ 12 warns falsely (-Wrestrict, GCC bug 105329) on "." + std::string&&.
  std::string name = ".";
  name += target_.filename().string();
  name += ".tmp.";
  name += std::to_string(static_cast<long>(::getpid()));
  name += '.';
  name += std::to_string(temporaryCounter.fetch_add(1, std::memory_order_relaxed));
  temp_ = target_.parent_path() / name;
  // O_EXCL: never write through a file (or a symlink) someone else put at the temporary path.
  fd_ = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd_ < 0) throwErrno(errno, target_, "creating", temp_);
}

AtomicFile::~AtomicFile() {
  if (fd_ >= 0) ::close(fd_);
  if (!committed_) ::unlink(temp_.c_str());
}

void AtomicFile::write(std::span<const std::byte> bytes) {
  while (!bytes.empty()) {
    const ssize_t written = ::write(fd_, bytes.data(), bytes.size());
    if (written < 0) {
      if (errno == EINTR) continue;
      throwErrno(errno, target_, "writing", temp_);
    }
    bytes = bytes.subspan(static_cast<std::size_t>(written));
  }
}

void AtomicFile::commit() {
  // Without the fsync a crash soon after the rename could leave an empty file at the target.
  if (::fsync(fd_) != 0) throwErrno(errno, target_, "flushing", temp_);
  const int fd = std::exchange(fd_, -1);
  if (::close(fd) != 0) throwErrno(errno, target_, "closing", temp_);
  if (::rename(temp_.c_str(), target_.c_str()) != 0) throwErrno(errno, target_, "renaming", temp_);
  committed_ = true;
}

}  // namespace softgpu

// Write-to-temporary-then-rename output files, on POSIX calls so that every failure has an
// errno to report and the data can be fsync'ed before the rename makes it visible.
#include "atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>
#include <utility>

namespace softgpu::cli {
namespace {

[[noreturn]] void throwErrno(const std::string& what, const std::filesystem::path& path, int error) {
  throw std::runtime_error(what + " " + path.string() + ": " + std::strerror(error));
}

}  // namespace

AtomicFile::AtomicFile(std::filesystem::path target) : target_(std::move(target)) {
  temp_ = target_.parent_path() /
          ("." + target_.filename().string() + ".tmp." + std::to_string(static_cast<long>(::getpid())));
  // O_EXCL: never write through a file (or a symlink) someone else put at the temporary path.
  fd_ = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd_ < 0) throwErrno("cannot create", temp_, errno);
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
      throwErrno("cannot write", temp_, errno);
    }
    bytes = bytes.subspan(static_cast<std::size_t>(written));
  }
}

void AtomicFile::commit() {
  // Without the fsync a crash soon after the rename could leave an empty file at the target.
  if (::fsync(fd_) != 0) throwErrno("cannot write", temp_, errno);
  const int fd = std::exchange(fd_, -1);
  if (::close(fd) != 0) throwErrno("cannot write", temp_, errno);
  if (::rename(temp_.c_str(), target_.c_str()) != 0)
    throwErrno("cannot rename " + temp_.string() + " to", target_, errno);
  committed_ = true;
}

}  // namespace softgpu::cli

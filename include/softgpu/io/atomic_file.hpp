// Output files that appear whole or not at all: bytes go to a temporary file next to the target
// (same directory, so the final rename never crosses file systems) and only commit() renames it
// over the target. A run that fails at any point before that leaves the target as it was.
#pragma once

#include <cstddef>
#include <filesystem>
#include <span>

namespace softgpu {

class AtomicFile {
 public:
  /// Creates the temporary file ".NAME.tmp.PID.N" in the target's directory; throws IoError
  /// naming the target when that fails (no such directory, no permission, ...).
  explicit AtomicFile(std::filesystem::path target);
  /// Removes the temporary file unless commit() succeeded.
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  /// Appends bytes; throws IoError naming the file when the write fails (disk full, ...).
  void write(std::span<const std::byte> bytes);
  /// Flushes the data to disk, closes the file and renames it over the target; throws IoError
  /// on failure (the temporary file is then removed by the destructor).
  void commit();

  const std::filesystem::path& target() const { return target_; }

 private:
  std::filesystem::path target_;
  std::filesystem::path temp_;
  int fd_ = -1;
  bool committed_ = false;
};

}  // namespace softgpu

// The exception image-file reading and writing throw: a missing, unreadable, truncated,
// corrupt, unsupported or absurdly large file, or an output that cannot be written. It names
// the file and says what is wrong, so a program can print what() as is.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>

namespace softgpu {

class IoError : public std::runtime_error {
 public:
  IoError(std::filesystem::path file, std::string reason)
      : std::runtime_error(file.string() + ": " + reason), file_(std::move(file)), reason_(std::move(reason)) {}

  /// The file that could not be read or written (as the caller named it).
  const std::filesystem::path& file() const { return file_; }
  /// What went wrong, without the file name.
  const std::string& reason() const { return reason_; }

 private:
  std::filesystem::path file_;
  std::string reason_;
};

}  // namespace softgpu

// Scratch files for the glTF loader tests, in the test's temporary directory.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

namespace softgpu::test {

/// A scratch file under the test temp directory, in a directory of this process's own:
/// CTest runs tests in parallel processes, and two writing the same name would race.
inline std::filesystem::path writeScratch(const std::string& name, const std::string& bytes) {
  const std::filesystem::path dir =
      std::filesystem::path(testing::TempDir()) / ("softgpu_gltf_test_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const std::filesystem::path path = dir / name;
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

}  // namespace softgpu::test

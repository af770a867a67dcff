// Scratch files for the glTF loader tests, in the test's temporary directory.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace softgpu::test {

/// A scratch file under the test temp directory.
inline std::filesystem::path writeScratch(const std::string& name, const std::string& bytes) {
  const std::filesystem::path dir = std::filesystem::path(testing::TempDir()) / "softgpu_gltf_test";
  std::filesystem::create_directories(dir);
  const std::filesystem::path path = dir / name;
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

}  // namespace softgpu::test

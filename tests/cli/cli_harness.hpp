// What every end-to-end test of the softgpu program needs: a fresh directory to run in, a way
// to run the built binary there and capture its exit status and output, and file readers.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace softgpu::clitest {

struct RunResult {
  int exitCode = -1;
  std::string out;  ///< everything the program wrote to stdout
  std::string err;  ///< everything it wrote to stderr
};

/// An RGB image read back with stb_image; empty when the file is missing or no PNG.
struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  ///< 3 bytes per pixel, row 0 = top

  bool empty() const { return rgb.empty(); }
  const std::uint8_t* at(int x, int y) const { return &rgb[(static_cast<std::size_t>(y) * width + x) * 3]; }
  /// Pixels that differ from `background`.
  std::size_t countNot(std::uint8_t r, std::uint8_t g, std::uint8_t b) const;
};

RgbImage readPng(const std::filesystem::path& path);
std::string readFile(const std::filesystem::path& path);
void writeFile(const std::filesystem::path& path, const std::string& bytes);
/// The file names in a directory, sorted.
std::vector<std::string> listDirectory(const std::filesystem::path& dir);

/// A fixture that gives each test its own empty directory, removed afterwards.
class CliTest : public ::testing::Test {
 protected:
  void SetUp() override;
  void TearDown() override;

  /// Runs `softgpu ARGS...` with the test's directory as working directory.
  RunResult run(const std::vector<std::string>& args) const;

  std::filesystem::path dir;
};

/// A fixture file in tests/data/cli.
std::filesystem::path dataFile(const std::string& name);

}  // namespace softgpu::clitest

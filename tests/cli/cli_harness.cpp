// The end-to-end test harness: runs the softgpu binary through the shell in a per-test
// directory, with stdout and stderr redirected to files there.
#include "cli_harness.hpp"

#include <stb/stb_image.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <sstream>

namespace softgpu::clitest {
namespace fs = std::filesystem;
namespace {

/// Single-quoted for /bin/sh: no character is special inside, so only ' itself needs care.
std::string shellQuoted(const std::string& arg) {
  std::string quoted = "'";
  for (char c : arg) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

}  // namespace

std::size_t RgbImage::countNot(std::uint8_t r, std::uint8_t g, std::uint8_t b) const {
  std::size_t count = 0;
  for (std::size_t i = 0; i < rgb.size(); i += 3)
    if (rgb[i] != r || rgb[i + 1] != g || rgb[i + 2] != b) ++count;
  return count;
}

RgbImage readPng(const fs::path& path) {
  RgbImage image;
  int channels = 0;
  stbi_uc* pixels = stbi_load(path.c_str(), &image.width, &image.height, &channels, 3);
  if (pixels == nullptr) return {};
  image.rgb.assign(pixels, pixels + static_cast<std::size_t>(image.width) * image.height * 3);
  stbi_image_free(pixels);
  return image;
}

std::string readFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

void writeFile(const fs::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out << bytes;
  ASSERT_TRUE(out.good()) << "cannot write " << path;
}

std::vector<std::string> listDirectory(const fs::path& dir) {
  std::vector<std::string> names;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir)) names.push_back(entry.path().filename());
  std::sort(names.begin(), names.end());
  return names;
}

void CliTest::SetUp() {
  const ::testing::TestInfo* test = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = std::string(test->test_suite_name()) + "." + test->name();
  // Parameterized names contain '/', which must not become a subdirectory.
  std::replace(name.begin(), name.end(), '/', '_');
  dir = fs::temp_directory_path() / ("softgpu_cli_test_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
}

void CliTest::TearDown() { fs::remove_all(dir); }

RunResult CliTest::run(const std::vector<std::string>& args) const {
  // The captured output lives outside `dir`, so that tests can check which files the run made.
  const fs::path capture = dir.string() + ".capture";
  fs::create_directories(capture);
  std::string command = "cd " + shellQuoted(dir) + " && " + shellQuoted(SOFTGPU_CLI);
  for (const std::string& arg : args) command += " " + shellQuoted(arg);
  command += " >" + shellQuoted(capture / "out") + " 2>" + shellQuoted(capture / "err");
  const int status = std::system(command.c_str());
  RunResult result;
  result.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.out = readFile(capture / "out");
  result.err = readFile(capture / "err");
  fs::remove_all(capture);
  return result;
}

fs::path dataFile(const std::string& name) { return fs::path(SOFTGPU_TEST_DATA) / "cli" / name; }

}  // namespace softgpu::clitest

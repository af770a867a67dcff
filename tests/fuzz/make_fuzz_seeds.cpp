// Writes the seed corpora of the fuzz targets: one small valid file of each kind the loader
// reads, so that the fuzzers start from inputs that get past every format's header.
// Usage: make_fuzz_seeds CORPUS_ROOT   (writes CORPUS_ROOT/fuzz_stb_image/..., fuzz_exr/..., fuzz_obj_mtl/...)
#include <stb/stb_image_write.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "softgpu/format.hpp"
#include "softgpu/io/image_file.hpp"

namespace fs = std::filesystem;

namespace {

void writeBytes(const fs::path& path, const void* data, std::size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(static_cast<const char*>(data), static_cast<std::streamsize>(size));
}
void writeBytes(const fs::path& path, const std::vector<std::byte>& bytes) { writeBytes(path, bytes.data(), bytes.size()); }
void writeText(const fs::path& path, const std::string& text) { writeBytes(path, text.data(), text.size()); }

void appendTo(void* context, void* data, int size) {
  auto& out = *static_cast<std::vector<std::byte>*>(context);
  out.insert(out.end(), static_cast<const std::byte*>(data), static_cast<const std::byte*>(data) + size);
}

softgpu::Image pattern(int width, int height) {
  softgpu::Image image(softgpu::Format::RGBA32_FLOAT, width, height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      softgpu::encodeColor(softgpu::Format::RGBA32_FLOAT,
                           {static_cast<float>(x) / width, static_cast<float>(y) / height, 0.5f, 1.0f - 0.1f * x},
                           image.texel(x, y));
  return image;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_fuzz_seeds CORPUS_ROOT\n");
    return 2;
  }
  const fs::path root = argv[1];
  const fs::path stb = root / "fuzz_stb_image", exr = root / "fuzz_exr", obj = root / "fuzz_obj_mtl";
  for (const fs::path& dir : {stb, exr, obj}) fs::create_directories(dir);

  using softgpu::ImageOutputFormat;
  const softgpu::Image small = pattern(4, 3), wide = pattern(9, 2);
  writeBytes(stb / "rgba8.png", softgpu::encodeImage(small, ImageOutputFormat::Png, "seed"));
  writeBytes(stb / "rgb16.png", softgpu::encodeImage(small, ImageOutputFormat::Png, "seed", {.pngBits = 16, .alpha = false}));
  softgpu::Image gray(softgpu::Format::R32_FLOAT, 3, 3);
  writeBytes(stb / "gray.png", softgpu::encodeImage(gray, ImageOutputFormat::Png, "seed"));

  const std::vector<std::uint8_t> rgba = small.readRGBA8(), wideRgba = wide.readRGBA8();
  std::vector<std::byte> out;
  const auto flush = [&](const fs::path& path) {
    writeBytes(path, out);
    out.clear();
  };
  stbi_write_jpg_to_func(appendTo, &out, 4, 3, 4, rgba.data(), 50), flush(stb / "a.jpg");
  stbi_write_bmp_to_func(appendTo, &out, 4, 3, 4, rgba.data()), flush(stb / "a.bmp");
  stbi_write_tga_to_func(appendTo, &out, 4, 3, 4, rgba.data()), flush(stb / "rle.tga");
  stbi_write_tga_with_rle = 0;
  stbi_write_tga_to_func(appendTo, &out, 4, 3, 3, rgba.data()), flush(stb / "raw.tga");
  std::vector<float> rgb(9 * 2 * 3);
  for (std::size_t i = 0; i < rgb.size(); ++i) rgb[i] = static_cast<float>(i % 5) * 0.7f;
  stbi_write_hdr_to_func(appendTo, &out, 9, 2, 3, rgb.data()), flush(stb / "rle.hdr");  // width >= 8: run-length
  stbi_write_hdr_to_func(appendTo, &out, 3, 2, 3, rgb.data()), flush(stb / "flat.hdr");

  writeBytes(exr / "float.exr", softgpu::encodeImage(small, ImageOutputFormat::Exr, "seed"));
  writeBytes(exr / "half.exr",
             softgpu::encodeImage(wide, ImageOutputFormat::Exr, "seed", {.exrPixelType = softgpu::ExrPixelType::Half}));
  writeBytes(exr / "rgb.exr", softgpu::encodeImage(small, ImageOutputFormat::Exr, "seed", {.alpha = false}));
  writeBytes(exr / "luminance.exr", softgpu::encodeImage(gray, ImageOutputFormat::Exr, "seed"));

  writeText(obj / "materials.obj",
            "mtllib m.mtl\n# a quad and a triangle\nv 0 0 0\nv 1 0 0\nv 1 1 0 1\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\n"
            "vt 0 1\nvn 0 0 1\ng quad\nusemtl red\nf 1/1/1 2/2/1 3/3/1 4/4/1\no tri\nusemtl blue\nf -4/-4 -3/-3 -2/-2\n"
            "usemtl undefined\nf 1//1 3//1 4//1\n"
            "\n#MTL\n"
            "newmtl red\nKa 0 0 0\nKd 1 0 0\nd 0.5\nmap_Kd -s 1 1 1 -clamp on t.png\n"
            "newmtl blue\nKd 0.2\nTr 0.1\nmap_Kd missing.png\n");
  writeText(obj / "plain.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  writeText(obj / "missing_mtl.obj", "mtllib gone.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl a\nf 1 2 3\n");
  return 0;
}

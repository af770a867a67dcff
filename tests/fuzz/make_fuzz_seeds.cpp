// Writes the seed corpora of the fuzz targets: one small valid file of each kind the loader
// reads, so that the fuzzers start from inputs that get past every format's header.
// Usage: make_fuzz_seeds CORPUS_ROOT   (writes CORPUS_ROOT/fuzz_stb_image/..., fuzz_exr/..., fuzz_obj_mtl/..., fuzz_gltf/...)
#include <stb/stb_image_write.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "softgpu/format.hpp"
#include "softgpu/io/image_file.hpp"
#include "../support/gltf_builder.hpp"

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
  const fs::path gltf = root / "fuzz_gltf";
  for (const fs::path& dir : {stb, exr, obj, gltf}) fs::create_directories(dir);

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
  {
    // glTF: a textured, skinned, morphing, animated triangle as .gltf and .glb, and one whose
    // buffer and image are the files the fuzzer puts beside it (b.bin, t.png).
    softgpu::test::GltfBuilder b;
    using softgpu::test::kFloat;
    const int pos = b.addFloats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3");
    const int uv = b.add<std::uint16_t>({0, 0, 65535, 0, 0, 65535}, softgpu::test::kUnsignedShort, "VEC2", true);
    const int idx = b.add<std::uint8_t>({0, 1, 2, 0}, softgpu::test::kUnsignedByte, "SCALAR");
    b.accessors[idx] = "{\"bufferView\":2,\"componentType\":5121,\"count\":3,\"type\":\"SCALAR\"}";
    const int joints = b.add<std::uint8_t>({0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0}, softgpu::test::kUnsignedByte, "VEC4");
    const int weights = b.addFloats({1, 0, 0, 0, 1, 0, 0, 0, 0.5f, 0.5f, 0, 0}, "VEC4");
    const int times = b.addFloats({0, 1}, "SCALAR");
    const int moves = b.addFloats({0, 0, 0, 1, 2, 3}, "VEC3");
    const int turns = b.addFloats({0, 0, 0, 1, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0}, "VEC4");
    const int sparseIdx = b.addView(std::string("\x02\0\0\0", 4));
    const int sparseVal = b.addView(std::string(12, '\x40'));
    const int target = b.addAccessor(-1, kFloat, 3, "VEC3", false, 0,
                                     ",\"sparse\":{\"count\":1,\"indices\":{\"bufferView\":" + std::to_string(sparseIdx) +
                                         ",\"componentType\":5121},\"values\":{\"bufferView\":" +
                                         std::to_string(sparseVal) + "}}");
    const std::vector<std::byte> png = softgpu::encodeImage(small, ImageOutputFormat::Png, "seed");
    const int image = b.addView(std::string(reinterpret_cast<const char*>(png.data()), png.size()));
    const auto n = [](int i) { return std::to_string(i); };
    const std::string body =
        "\"extensionsUsed\":[\"KHR_texture_transform\",\"KHR_lights_punctual\"],"
        "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":" + n(pos) + ",\"TEXCOORD_0\":" + n(uv) +
        ",\"JOINTS_0\":" + n(joints) + ",\"WEIGHTS_0\":" + n(weights) + "},\"indices\":" + n(idx) +
        ",\"material\":0,\"targets\":[{\"POSITION\":" + n(target) + "}]},{\"attributes\":{\"POSITION\":" + n(pos) +
        "},\"mode\":6}],\"weights\":[0.5]}],"
        "\"materials\":[{\"pbrMetallicRoughness\":{\"baseColorTexture\":{\"index\":0,\"extensions\":"
        "{\"KHR_texture_transform\":{\"scale\":[2,2]}}}},\"normalTexture\":{\"index\":0}}],"
        "\"textures\":[{\"source\":0,\"sampler\":0}],\"samplers\":[{\"minFilter\":9986,\"wrapS\":33648}],"
        "\"images\":[{\"bufferView\":" + n(image) + ",\"mimeType\":\"image/png\"}],"
        "\"cameras\":[{\"type\":\"perspective\",\"perspective\":{\"yfov\":1,\"znear\":0.1}}],"
        "\"extensions\":{\"KHR_lights_punctual\":{\"lights\":[{\"type\":\"spot\"}]}},"
        "\"nodes\":[{\"mesh\":0,\"skin\":0,\"children\":[1]},{\"camera\":0,\"extensions\":"
        "{\"KHR_lights_punctual\":{\"light\":0}}},{\"rotation\":[0,0,0,1]}],"
        "\"skins\":[{\"joints\":[1,2]}],\"scenes\":[{\"nodes\":[0,2]}],\"scene\":0,"
        "\"animations\":[{\"samplers\":[{\"input\":" + n(times) + ",\"output\":" + n(moves) +
        "},{\"input\":" + n(times) + ",\"output\":" + n(turns) + ",\"interpolation\":\"CUBICSPLINE\"}],"
        "\"channels\":[{\"sampler\":0,\"target\":{\"node\":2,\"path\":\"translation\"}},"
        "{\"sampler\":1,\"target\":{\"node\":2,\"path\":\"rotation\"}}]}]";
    writeText(gltf / "scene.gltf", b.json(body));
    writeText(gltf / "scene.glb", b.glb(body));
    writeText(gltf / "external.gltf",
              "{\"asset\":{\"version\":\"2.0\"},\"buffers\":[{\"byteLength\":64,\"uri\":\"b.bin\"}],"
              "\"bufferViews\":[{\"buffer\":0,\"byteLength\":48,\"byteStride\":16}],\"accessors\":[{\"bufferView\":0,"
              "\"componentType\":5126,\"count\":3,\"type\":\"VEC3\"}],\"images\":[{\"uri\":\"t.png\"}],"
              "\"textures\":[{\"source\":0}],\"materials\":[{\"emissiveTexture\":{\"index\":0}}],"
              "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0},\"material\":0,\"mode\":2}]}],"
              "\"nodes\":[{\"mesh\":0}]}");
  }
  return 0;
}

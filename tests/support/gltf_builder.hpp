// Builds small glTF files for the loader tests: binary data appended to one buffer (written as
// a base64 data: URI), buffer views and accessors over it, and the rest of the JSON as given.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace softgpu::test {

inline std::string base64(const std::string& bytes) {
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const std::uint32_t v = std::uint8_t(bytes[i]) << 16 | std::uint8_t(bytes[i + 1]) << 8 | std::uint8_t(bytes[i + 2]);
    out += {table[v >> 18], table[(v >> 12) & 63], table[(v >> 6) & 63], table[v & 63]};
  }
  if (i + 1 == bytes.size()) {
    const std::uint32_t v = std::uint8_t(bytes[i]) << 16;
    out += {table[v >> 18], table[(v >> 12) & 63], '=', '='};
  } else if (i + 2 == bytes.size()) {
    const std::uint32_t v = std::uint8_t(bytes[i]) << 16 | std::uint8_t(bytes[i + 1]) << 8;
    out += {table[v >> 18], table[(v >> 12) & 63], table[(v >> 6) & 63], '='};
  }
  return out;
}

// glTF component type codes.
constexpr int kByte = 5120, kUnsignedByte = 5121, kShort = 5122, kUnsignedShort = 5123, kUnsignedInt = 5125,
              kFloat = 5126;

class GltfBuilder {
 public:
  /// Appends raw bytes (padded to 4) and a buffer view over them; returns the view's index.
  int addView(const std::string& bytes, int stride = 0) {
    while (bin.size() % 4) bin += '\0';
    std::string view = "{\"buffer\":0,\"byteOffset\":" + std::to_string(bin.size()) +
                       ",\"byteLength\":" + std::to_string(bytes.size());
    if (stride) view += ",\"byteStride\":" + std::to_string(stride);
    views.push_back(view + "}");
    bin += bytes;
    return static_cast<int>(views.size()) - 1;
  }
  template <class T> static std::string bytesOf(const std::vector<T>& values) {
    std::string s(values.size() * sizeof(T), '\0');
    if (!values.empty()) std::memcpy(s.data(), values.data(), s.size());
    return s;
  }
  /// An accessor; `extra` is appended inside its JSON object (",\"sparse\":{...}").
  int addAccessor(int view, int componentType, std::size_t count, const std::string& type, bool normalized = false,
                  std::size_t byteOffset = 0, const std::string& extra = "") {
    std::string a = "{";
    if (view >= 0) a += "\"bufferView\":" + std::to_string(view) + ",\"byteOffset\":" + std::to_string(byteOffset) + ",";
    a += "\"componentType\":" + std::to_string(componentType) + ",\"count\":" + std::to_string(count) +
         ",\"type\":\"" + type + "\"";
    if (normalized) a += ",\"normalized\":true";
    accessors.push_back(a + extra + "}");
    return static_cast<int>(accessors.size()) - 1;
  }
  /// Values in their own view and an accessor over them.
  template <class T>
  int add(const std::vector<T>& values, int componentType, const std::string& type, bool normalized = false) {
    const int components = type == "SCALAR" ? 1 : type == "VEC2" ? 2 : type == "VEC3" ? 3 : type == "VEC4" ? 4 : 16;
    return addAccessor(addView(bytesOf(values)), componentType, values.size() / components, type, normalized);
  }
  int addFloats(const std::vector<float>& values, const std::string& type) { return add(values, kFloat, type); }

  /// The whole JSON: asset, the buffer, views, accessors, then `body` (more top-level members,
  /// without braces, e.g. "\"meshes\":[...]").
  std::string json(const std::string& body) const {
    std::string s = "{\"asset\":{\"version\":\"2.0\"}";
    if (!bin.empty()) {
      s += ",\"buffers\":[{\"byteLength\":" + std::to_string(bin.size()) +
           ",\"uri\":\"data:application/octet-stream;base64," + base64(bin) + "\"}]";
    }
    if (!views.empty()) s += ",\"bufferViews\":[" + join(views) + "]";
    if (!accessors.empty()) s += ",\"accessors\":[" + join(accessors) + "]";
    if (!body.empty()) s += "," + body;
    return s + "}";
  }

  std::string bin;
  std::vector<std::string> views, accessors;

 private:
  static std::string join(const std::vector<std::string>& parts) {
    std::string s;
    for (const std::string& p : parts) s += (s.empty() ? "" : ",") + p;
    return s;
  }
};

/// A scratch file under the test temp directory.
inline std::filesystem::path writeScratch(const std::string& name, const std::string& bytes) {
  const std::filesystem::path dir = std::filesystem::path(testing::TempDir()) / "softgpu_gltf_test";
  std::filesystem::create_directories(dir);
  const std::filesystem::path path = dir / name;
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

}  // namespace softgpu::test

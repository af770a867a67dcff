// What every part of the glTF loader shares: the parsed tinygltf model, the file's name for
// messages, the warnings list and the budget of bytes the loader may still allocate.
#pragma once

#include <tiny_gltf.h>

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "softgpu/image.hpp"
#include "softgpu/scene/gltf_loader.hpp"

namespace softgpu::scene::gltf {

class Context {
 public:
  Context(const tinygltf::Model& model, std::string file, const GltfLoadOptions& options,
          std::vector<std::string>& warnings)
      : model(model), options(options), file_(std::move(file)), warnings_(warnings), budget_(options.maxBytes) {}

  const tinygltf::Model& model;
  const GltfLoadOptions& options;
  /// Decoded images by glTF image index (empty where an image could not be read).
  std::vector<std::optional<Image>> images;

  const std::string& file() const { return file_; }
  [[noreturn]] void fail(const std::string& what) const { throw LoadError(file_ + ": " + what); }
  void warn(const std::string& what) const { warnings_.push_back(file_ + ": " + what); }

  /// Takes `bytes` from the allocation budget before they are allocated; fails when the file
  /// asks for more than GltfLoadOptions::maxBytes in all.
  void charge(std::size_t bytes, const std::string& what) {
    if (bytes > budget_) {
      fail(what + " needs more memory than the limit of " + std::to_string(options.maxBytes) + " bytes");
    }
    budget_ -= bytes;
  }

  /// The element `index` of `list`, or a LoadError naming `what` refers to a missing one.
  template <class T> const T& at(const std::vector<T>& list, int index, const std::string& what) const {
    if (index < 0 || static_cast<std::size_t>(index) >= list.size()) {
      fail(what + " refers to index " + std::to_string(index) + ", but there are " + std::to_string(list.size()));
    }
    return list[static_cast<std::size_t>(index)];
  }

 private:
  std::string file_;
  std::vector<std::string>& warnings_;
  std::size_t budget_;
};

}  // namespace softgpu::scene::gltf

// glTF images and samplers -> Textures and SamplerStates (gltf_textures.hpp).
#include "gltf_textures.hpp"

#include <algorithm>
#include <cstring>

#include "softgpu/format.hpp"
#include "softgpu/io/image_file.hpp"

namespace softgpu::scene::gltf {

namespace {

AddressMode addressMode(const Context& context, int wrap, int sampler) {
  switch (wrap) {
    case TINYGLTF_TEXTURE_WRAP_REPEAT: return AddressMode::Repeat;
    case TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT: return AddressMode::MirroredRepeat;
    case TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE: return AddressMode::ClampToEdge;
    default:
      context.warn("sampler " + std::to_string(sampler) + " has the unknown wrap mode " + std::to_string(wrap) +
                   "; using REPEAT");
      return AddressMode::Repeat;
  }
}

// The image's texels as `srgb` asks: 8-bit files decode as UNORM bytes, which are sRGB-encoded
// when the texture is; 16-bit and float files decode to linear floats, whose color channels
// need the sRGB decoding then.
Image inColorSpace(const Image& source, bool srgb) {
  if (!srgb) return source;
  if (source.format() == Format::RGBA8_UNORM) {
    Image converted(Format::RGBA8_SRGB, source.width(), source.height());
    std::memcpy(converted.bytes().data(), source.bytes().data(), source.bytes().size());
    return converted;
  }
  Image converted = source;
  if (converted.format() == Format::RGBA32_FLOAT) {
    const std::span<std::byte> bytes = converted.bytes();
    for (std::size_t i = 0; i + 16 <= bytes.size(); i += 16) {
      for (int c = 0; c < 3; ++c) {
        float v;
        std::memcpy(&v, bytes.data() + i + 4 * c, 4);
        v = srgbToLinear(v);
        std::memcpy(bytes.data() + i + 4 * c, &v, 4);
      }
    }
  }
  return converted;
}

}  // namespace

SamplerState samplerState(const Context& context, int index) {
  SamplerState state;  // Linear, Linear, mipmap Linear, Repeat: glTF's usual default
  if (index < 0) return state;
  const tinygltf::Sampler& s = context.at(context.model.samplers, index, "texture sampler");
  switch (s.magFilter) {
    case TINYGLTF_TEXTURE_FILTER_NEAREST: state.magFilter = Filter::Nearest; break;
    case -1:
    case TINYGLTF_TEXTURE_FILTER_LINEAR: state.magFilter = Filter::Linear; break;
    default: context.warn("sampler " + std::to_string(index) + " has an invalid magFilter; using LINEAR");
  }
  switch (s.minFilter) {
    // No mipmaps: Vulkan's way is a LOD range of the base level only.
    case TINYGLTF_TEXTURE_FILTER_NEAREST:
      state.minFilter = Filter::Nearest;
      state.mipmapMode = MipmapMode::Nearest;
      state.maxLod = 0.0f;
      break;
    case TINYGLTF_TEXTURE_FILTER_LINEAR:
      state.minFilter = Filter::Linear;
      state.mipmapMode = MipmapMode::Nearest;
      state.maxLod = 0.0f;
      break;
    case TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_NEAREST:
      state.minFilter = Filter::Nearest;
      state.mipmapMode = MipmapMode::Nearest;
      break;
    case TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_NEAREST:
      state.minFilter = Filter::Linear;
      state.mipmapMode = MipmapMode::Nearest;
      break;
    case TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_LINEAR:
      state.minFilter = Filter::Nearest;
      state.mipmapMode = MipmapMode::Linear;
      break;
    case -1:
    case TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_LINEAR: break;
    default: context.warn("sampler " + std::to_string(index) + " has an invalid minFilter; using LINEAR_MIPMAP_LINEAR");
  }
  state.addressModeU = addressMode(context, s.wrapS, index);
  state.addressModeV = addressMode(context, s.wrapT, index);
  return state;
}

void decodeBufferViewImages(Context& context) {
  const tinygltf::Model& m = context.model;
  context.images.resize(m.images.size());
  for (std::size_t i = 0; i < m.images.size(); ++i) {
    const tinygltf::Image& image = m.images[i];
    if (image.bufferView < 0 || context.images[i]) continue;
    const std::string what = "image " + std::to_string(i);
    const tinygltf::BufferView& view = context.at(m.bufferViews, image.bufferView, what);
    const tinygltf::Buffer& buffer = context.at(m.buffers, view.buffer, what + " bufferView");
    if (view.byteOffset > buffer.data.size() || view.byteLength > buffer.data.size() - view.byteOffset) {
      context.fail(what + ": bufferView " + std::to_string(image.bufferView) + " exceeds buffer " +
                   std::to_string(view.buffer));
    }
    const auto* bytes = reinterpret_cast<const std::byte*>(buffer.data.data() + view.byteOffset);
    const std::string name = context.file() + " (" + what + (image.name.empty() ? "" : " '" + image.name + "'") + ")";
    try {
      ImageLoadOptions options = context.options.image;
      options.srgb = false;
      context.images[i] = decodeImage({bytes, view.byteLength}, name, options);
    } catch (const IoError& e) {
      context.warn(std::string(e.what()) + "; its textures are left out");
    }
  }
}

std::shared_ptr<const Texture> TextureTable::image(int index, bool srgb, const std::string& what) {
  const auto key = std::make_pair(index, srgb);
  if (const auto found = images_.find(key); found != images_.end()) return found->second;
  std::shared_ptr<const Texture> result;
  const tinygltf::Image& source = context_.at(context_.model.images, index, what + " source");
  if (static_cast<std::size_t>(index) < context_.images.size() && context_.images[index]) {
    const Image& decoded = *context_.images[index];
    TextureDesc desc;
    desc.format = srgb && decoded.format() == Format::RGBA8_UNORM ? Format::RGBA8_SRGB : decoded.format();
    desc.width = decoded.width();
    desc.height = decoded.height();
    desc.levels = 0;  // the full chain
    // The texels and their mips (a third more) come out of the budget before they are allocated.
    context_.charge(decoded.bytes().size() / 3 * 4 + 64, what + " image " + std::to_string(index));
    auto texture = std::make_shared<Texture>(desc);
    texture->upload(0, 0, inColorSpace(decoded, srgb));
    texture->generateMipmaps();
    result = std::move(texture);
  } else {
    context_.warn(what + ": image " + std::to_string(index) +
                  (source.uri.empty() ? std::string() : " ('" + source.uri + "')") +
                  " could not be read; the texture is left out");
  }
  images_.emplace(key, result);
  return result;
}

int TextureTable::get(int index, bool srgb, const std::string& what) {
  const auto key = std::make_pair(index, srgb);
  if (const auto found = textures_.find(key); found != textures_.end()) return found->second;
  const tinygltf::Texture& t = context_.at(context_.model.textures, index, what);
  int result = -1;
  if (t.source < 0) {
    context_.warn(what + ": texture " + std::to_string(index) +
                  " has no source image (an image format extension?); it is left out");
  } else if (std::shared_ptr<const Texture> texels = image(t.source, srgb, what)) {
    SceneTexture texture;
    texture.name = !t.name.empty() ? t.name : context_.model.images[t.source].name;
    texture.image = std::move(texels);
    texture.sampler = samplerState(context_, t.sampler);
    result = static_cast<int>(scene_.textures.size());
    scene_.textures.push_back(std::move(texture));
  }
  textures_.emplace(key, result);
  return result;
}

}  // namespace softgpu::scene::gltf

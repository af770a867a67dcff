// glTF animations -> scene::Animation (gltf_animations.hpp).
#include "gltf_animations.hpp"

#include <cmath>

#include "gltf_accessors.hpp"

namespace softgpu::scene::gltf {

namespace {

Interpolation interpolationOf(const Context& context, const std::string& name, const std::string& what) {
  if (name == "LINEAR" || name.empty()) return Interpolation::Linear;
  if (name == "STEP") return Interpolation::Step;
  if (name == "CUBICSPLINE") return Interpolation::CubicSpline;
  context.fail(what + ": unknown interpolation '" + name + "' (LINEAR, STEP or CUBICSPLINE)");
}

AnimationChannel::Path pathOf(const std::string& path) {
  if (path == "translation") return AnimationChannel::Path::Translation;
  if (path == "rotation") return AnimationChannel::Path::Rotation;
  if (path == "scale") return AnimationChannel::Path::Scale;
  return AnimationChannel::Path::Weights;
}

int componentsOf(AnimationChannel::Path path, const Scene& scene, int node) {
  switch (path) {
    case AnimationChannel::Path::Translation:
    case AnimationChannel::Path::Scale: return 3;
    case AnimationChannel::Path::Rotation: return 4;
    case AnimationChannel::Path::Weights: {
      const Node& n = scene.nodes[node];
      return n.mesh >= 0 ? static_cast<int>(scene.meshes[n.mesh].weights.size()) : 0;
    }
  }
  return 0;
}

AnimationSampler loadSampler(Context& context, const tinygltf::AnimationSampler& in, int components,
                             int outputType, const std::string& what) {
  AnimationSampler s;
  s.interpolation = interpolationOf(context, in.interpolation, what);
  s.components = components;
  const tinygltf::Accessor& input = accessorOfType(context, in.input, {TINYGLTF_TYPE_SCALAR}, what + " input");
  if (input.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT) context.fail(what + " input: key times must be FLOAT");
  s.input = readFloats(context, in.input, what + " input");
  if (s.input.empty()) context.fail(what + " input: no keys");
  for (std::size_t i = 0; i < s.input.size(); ++i) {
    if (!std::isfinite(s.input[i]) || (i > 0 && !(s.input[i] > s.input[i - 1]))) {
      context.fail(what + " input: key times must be finite and strictly increasing (key " + std::to_string(i) + ")");
    }
  }
  accessorOfType(context, in.output, {outputType}, what + " output");
  std::vector<float> values = readFloats(context, in.output, what + " output");
  const std::size_t perKey = static_cast<std::size_t>(components) * (s.interpolation == Interpolation::CubicSpline ? 3 : 1);
  if (values.size() != s.input.size() * perKey) {
    context.fail(what + " output: " + std::to_string(values.size()) + " values for " + std::to_string(s.input.size()) +
                 " keys, expected " + std::to_string(s.input.size() * perKey));
  }
  s.output = std::move(values);
  return s;
}

}  // namespace

void loadAnimations(Context& context, Scene& scene) {
  const auto& animations = context.model.animations;
  for (std::size_t a = 0; a < animations.size(); ++a) {
    const tinygltf::Animation& in = animations[a];
    const std::string what = "animation " + std::to_string(a);
    Animation out;
    out.name = in.name;
    // A sampler's value width follows from the channels that use it; one sampler per distinct
    // use is loaded, in the file's sampler order.
    std::vector<int> samplerComponents(in.samplers.size(), -1), samplerType(in.samplers.size(), 0);
    for (std::size_t c = 0; c < in.channels.size(); ++c) {
      const tinygltf::AnimationChannel& ch = in.channels[c];
      const std::string channel = what + " channel " + std::to_string(c);
      if (ch.target_node < 0) {
        context.warn(channel + " has no target node and is ignored");
        continue;
      }
      context.at(scene.nodes, ch.target_node, channel + " target node");
      context.at(in.samplers, ch.sampler, channel + " sampler");
      const std::string& p = ch.target_path;
      if (p != "translation" && p != "rotation" && p != "scale" && p != "weights") {
        context.warn(channel + " animates '" + p + "', which is not supported; it is ignored");
        continue;
      }
      const AnimationChannel::Path path = pathOf(p);
      const int components = componentsOf(path, scene, ch.target_node);
      if (components == 0) {
        context.fail(channel + " animates the weights of node " + std::to_string(ch.target_node) +
                     ", which has no morph targets");
      }
      int& used = samplerComponents[ch.sampler];
      if (used >= 0 && used != components) {
        context.fail(channel + ": sampler " + std::to_string(ch.sampler) + " is used for values of different sizes");
      }
      used = components;
      // Weights keys are scalars, one per morph target; the others vectors.
      samplerType[ch.sampler] = path == AnimationChannel::Path::Weights ? TINYGLTF_TYPE_SCALAR
                                : components == 4                      ? TINYGLTF_TYPE_VEC4
                                                                       : TINYGLTF_TYPE_VEC3;
      out.channels.push_back({ch.sampler, ch.target_node, path});
    }
    out.samplers.resize(in.samplers.size());
    for (std::size_t s = 0; s < in.samplers.size(); ++s) {
      if (samplerComponents[s] < 0) continue;  // used by no channel: left empty
      out.samplers[s] = loadSampler(context, in.samplers[s], samplerComponents[s], samplerType[s], what + " sampler " + std::to_string(s));
    }
    scene.animations.push_back(std::move(out));
  }
}

}  // namespace softgpu::scene::gltf

// Animation sampling and application (scene/animation.hpp).
#include "softgpu/scene/animation.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace softgpu::scene {

namespace {

void normalizeQuaternion(std::span<float> q) {
  const float l = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (!(l > 0.0f) || !std::isfinite(l)) {
    q[0] = q[1] = q[2] = 0.0f;
    q[3] = 1.0f;
    return;
  }
  for (float& c : q) c /= l;
}

}  // namespace

void sampleAnimationSampler(const AnimationSampler& s, float t, bool rotation, std::span<float> out) {
  const std::size_t keys = s.input.size();
  const std::size_t n = static_cast<std::size_t>(std::max(s.components, 0));
  const bool cubic = s.interpolation == Interpolation::CubicSpline;
  const std::size_t perKey = n * (cubic ? 3 : 1);
  if (keys == 0 || n == 0 || out.size() < n || s.output.size() < keys * perKey) return;
  // Key k's value; a cubic key stores in-tangent, value, out-tangent.
  const auto value = [&](std::size_t k) { return s.output.data() + k * perKey + (cubic ? n : 0); };

  std::size_t k = 0;
  float u = 0.0f;
  if (t <= s.input.front() || keys == 1 || std::isnan(t)) {
    std::copy_n(value(0), n, out.begin());
  } else if (t >= s.input.back()) {
    std::copy_n(value(keys - 1), n, out.begin());
  } else {
    // The last key at or before t: input[k] <= t < input[k + 1].
    k = static_cast<std::size_t>(std::upper_bound(s.input.begin(), s.input.end(), t) - s.input.begin()) - 1;
    const float t0 = s.input[k], t1 = s.input[k + 1];
    const float dt = t1 - t0;
    u = (t - t0) / dt;
    const float* v0 = value(k);
    const float* v1 = value(k + 1);
    switch (s.interpolation) {
      case Interpolation::Step: std::copy_n(v0, n, out.begin()); break;
      case Interpolation::Linear:
        if (rotation && n == 4) {
          const quat q = slerp(quat(v0[0], v0[1], v0[2], v0[3]), quat(v1[0], v1[1], v1[2], v1[3]), u);
          out[0] = q.x, out[1] = q.y, out[2] = q.z, out[3] = q.w;
        } else {
          for (std::size_t c = 0; c < n; ++c) out[c] = v0[c] + (v1[c] - v0[c]) * u;
        }
        break;
      case Interpolation::CubicSpline: {
        // Appendix C: p(u) = (2u^3 - 3u^2 + 1) v_k + dt (u^3 - 2u^2 + u) b_k
        //                   + (-2u^3 + 3u^2) v_k+1 + dt (u^3 - u^2) a_k+1.
        const float* b0 = v0 + n;  // out-tangent of key k
        const float* a1 = v1 - n;  // in-tangent of key k + 1
        const float u2 = u * u, u3 = u2 * u;
        const float h00 = 2 * u3 - 3 * u2 + 1, h10 = u3 - 2 * u2 + u, h01 = -2 * u3 + 3 * u2, h11 = u3 - u2;
        for (std::size_t c = 0; c < n; ++c) out[c] = h00 * v0[c] + dt * h10 * b0[c] + h01 * v1[c] + dt * h11 * a1[c];
        break;
      }
    }
  }
  if (rotation && n == 4) normalizeQuaternion(out.first(4));
}

float animationDuration(const Animation& animation) {
  float end = 0.0f;
  for (const AnimationSampler& s : animation.samplers) {
    if (!s.input.empty()) end = std::max(end, s.input.back());
  }
  return end;
}

void applyAnimation(Scene& scene, const Animation& animation, float t) {
  std::vector<float> values;
  for (const AnimationChannel& channel : animation.channels) {
    if (channel.node < 0 || static_cast<std::size_t>(channel.node) >= scene.nodes.size()) continue;
    if (channel.sampler < 0 || static_cast<std::size_t>(channel.sampler) >= animation.samplers.size()) continue;
    const AnimationSampler& sampler = animation.samplers[channel.sampler];
    const bool rotation = channel.path == AnimationChannel::Path::Rotation;
    const int expected = channel.path == AnimationChannel::Path::Weights ? sampler.components : rotation ? 4 : 3;
    if (sampler.components != expected || sampler.input.empty()) continue;
    values.assign(static_cast<std::size_t>(sampler.components), 0.0f);
    sampleAnimationSampler(sampler, t, rotation, values);
    Node& node = scene.nodes[channel.node];
    switch (channel.path) {
      case AnimationChannel::Path::Translation: node.translation = vec3(values[0], values[1], values[2]); break;
      case AnimationChannel::Path::Rotation: node.rotation = quat(values[0], values[1], values[2], values[3]); break;
      case AnimationChannel::Path::Scale: node.scale = vec3(values[0], values[1], values[2]); break;
      case AnimationChannel::Path::Weights: node.weights = values; break;
    }
    if (channel.path != AnimationChannel::Path::Weights) node.hasMatrix = false;
  }
}

void applyAnimations(Scene& scene, float t) {
  for (std::size_t i = 0; i < scene.animations.size(); ++i) applyAnimation(scene, scene.animations[i], t);
}

}  // namespace softgpu::scene

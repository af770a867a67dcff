// Sampling glTF animations (glTF 2.0 section 3.11 and Appendix C "Animation Sampler
// Interpolation Modes") and writing the results into a scene's nodes, so that flattening
// (render/scene_flattening.hpp) of the scene at time t shows the animated pose.
#pragma once

#include <span>

#include "softgpu/scene/scene.hpp"

namespace softgpu::scene {

/// The value of `sampler` at time t (seconds), sampler.components floats into `out` (which
/// must have that many). Before the first key the first value holds, after the last the last.
///   Step: the value of the last key at or before t.
///   Linear: linear interpolation; with `rotation` (xyzw quaternions) slerp along the shorter
///     arc instead.
///   CubicSpline: the cubic Hermite spline of Appendix C, with the out-tangent of key k and the
///     in-tangent of key k + 1 scaled by the key interval t_{k+1} - t_k.
/// Rotations come out normalized. A sampler without keys leaves `out` as it is.
void sampleAnimationSampler(const AnimationSampler& sampler, float t, bool rotation, std::span<float> out);

/// The time of the last key of any of the animation's samplers (0 without keys).
float animationDuration(const Animation& animation);

/// Samples every channel of `animation` at time t and writes its node's translation,
/// rotation, scale or morph weights (the node then uses TRS: hasMatrix is cleared, as glTF
/// forbids a matrix on an animated node). Channels naming a missing node or sampler, or a
/// sampler of the wrong width, are skipped. `animation` may be one of scene.animations.
void applyAnimation(Scene& scene, const Animation& animation, float t);

/// applyAnimation for every animation of the scene, in order, at the same time t.
void applyAnimations(Scene& scene, float t);

}  // namespace softgpu::scene

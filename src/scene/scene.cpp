#include "softgpu/scene/scene.hpp"

#include "softgpu/math/transform.hpp"

namespace softgpu::scene {

mat4 Node::localMatrix() const {
  if (hasMatrix) return matrix;
  return translate(translation) * toMat4(rotation) * softgpu::scale(scale);
}

}  // namespace softgpu::scene

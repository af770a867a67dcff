// A scene as glTF 2.0 describes one: a node hierarchy with transforms, meshes made of
// primitives, metallic-roughness materials, textures, cameras, punctual lights, skins and
// animations. Loaders (scene/gltf_loader.hpp) fill it; flattening (render/scene_flattening.hpp)
// turns it into draw lists each frame; renderers (src/render) draw those. Indices between
// parts are plain ints (-1 = none), as in glTF, so a Scene copies and compares by value.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "softgpu/math/mat.hpp"
#include "softgpu/math/quaternion.hpp"
#include "softgpu/math/vec.hpp"
#include "softgpu/pipeline_state.hpp"
#include "softgpu/sampler.hpp"
#include "softgpu/scene/mesh.hpp"
#include "softgpu/texture.hpp"

namespace softgpu::scene {

/// KHR_texture_transform: uv' = translation + rotate(rotation) * (scale * uv), applied as the
/// 3x3 matrix T * R * S of the extension; texCoord overrides the reference's set when >= 0.
struct TextureTransform {
  vec2 offset{0.0f};
  float rotation = 0.0f;  ///< radians, counter-clockwise in uv space as the extension defines
  vec2 scale{1.0f};
  int texCoord = -1;
  bool identity() const { return offset == vec2(0.0f) && rotation == 0.0f && scale == vec2(1.0f); }
};

/// A material's use of a texture: which one, which uv set, and its transform.
struct TextureRef {
  int texture = -1;  ///< index into Scene::textures, -1 = none
  int texCoord = 0;  ///< uv set (TEXCOORD_n)
  TextureTransform transform;
  bool valid() const { return texture >= 0; }
};

enum class AlphaMode : std::uint8_t { Opaque, Mask, Blend };

/// glTF's metallic-roughness material with the factors multiplying their maps.
struct PbrMaterial {
  std::string name;
  vec4 baseColorFactor{1.0f};  ///< linear RGBA
  TextureRef baseColorTexture;  ///< sRGB
  float metallicFactor = 1.0f;
  float roughnessFactor = 1.0f;
  TextureRef metallicRoughnessTexture;  ///< linear; roughness in G, metallic in B
  TextureRef normalTexture;             ///< tangent space, linear
  float normalScale = 1.0f;
  TextureRef occlusionTexture;  ///< linear, R
  float occlusionStrength = 1.0f;
  TextureRef emissiveTexture;  ///< sRGB
  vec3 emissiveFactor{0.0f};
  float emissiveStrength = 1.0f;  ///< KHR_materials_emissive_strength
  AlphaMode alphaMode = AlphaMode::Opaque;
  float alphaCutoff = 0.5f;
  bool doubleSided = false;
};

/// A sampled texture: the image (with its mip chain) and how it is sampled.
struct SceneTexture {
  std::string name;
  std::shared_ptr<const Texture> image;
  SamplerState sampler;
};

/// The vertex data of one primitive, one entry per vertex in each non-empty array.
struct MorphTarget {
  std::vector<vec3> positions;  ///< deltas; empty when the target moves none
  std::vector<vec3> normals;
  std::vector<vec3> tangents;
};

struct Primitive {
  Topology topology = Topology::TriangleList;
  std::vector<vec3> positions;
  std::vector<vec3> normals;   ///< empty: the loader computes flat or smooth ones
  std::vector<vec4> tangents;  ///< xyz and handedness w; generated when a normal map needs them
  std::vector<vec2> texcoords[2];
  std::vector<vec4> colors;  ///< COLOR_0 as linear RGBA (RGB gets alpha 1)
  std::vector<std::array<std::uint16_t, 4>> joints;  ///< JOINTS_0
  std::vector<vec4> weights;                          ///< WEIGHTS_0
  std::vector<MorphTarget> targets;
  std::vector<std::uint32_t> indices;  ///< empty: non-indexed, vertices in order
  int material = -1;                   ///< index into Scene::materials, -1 = the default material
  Bounds bounds;                       ///< of positions, in the mesh's space (without morphing)
};

struct SceneMesh {
  std::string name;
  std::vector<Primitive> primitives;
  std::vector<float> weights;  ///< default morph weights
};

struct SceneCamera {
  enum class Type : std::uint8_t { Perspective, Orthographic };
  std::string name;
  Type type = Type::Perspective;
  float yfov = 0.8f;         ///< radians
  float aspectRatio = 0.0f;  ///< 0: the image's
  float xmag = 1.0f, ymag = 1.0f;
  float znear = 0.1f;
  float zfar = 0.0f;  ///< 0: infinite (perspective only)
};

/// KHR_lights_punctual: the light shines down the node's local -z.
struct Light {
  enum class Type : std::uint8_t { Directional, Point, Spot };
  std::string name;
  Type type = Type::Directional;
  vec3 color{1.0f};
  float intensity = 1.0f;  ///< lux for directional, candela for point and spot
  float range = 0.0f;      ///< 0: infinite
  float innerConeAngle = 0.0f;
  float outerConeAngle = 0.7853982f;
};

struct Skin {
  std::string name;
  std::vector<int> joints;  ///< nodes
  std::vector<mat4> inverseBindMatrices;  ///< one per joint (identity when the file has none)
  int skeleton = -1;
};

struct Node {
  std::string name;
  std::vector<int> children;
  int parent = -1;
  /// The local transform: matrix when hasMatrix, else translation * rotation * scale.
  bool hasMatrix = false;
  mat4 matrix;
  vec3 translation{0.0f};
  quat rotation;
  vec3 scale{1.0f};
  int mesh = -1, camera = -1, light = -1, skin = -1;
  std::vector<float> weights;  ///< morph weights overriding the mesh's; empty = the mesh's

  mat4 localMatrix() const;
};

enum class Interpolation : std::uint8_t { Step, Linear, CubicSpline };

struct AnimationChannel {
  enum class Path : std::uint8_t { Translation, Rotation, Scale, Weights };
  int sampler = 0;  ///< into Animation::samplers
  int node = -1;
  Path path = Path::Translation;
};

struct AnimationSampler {
  std::vector<float> input;  ///< key times in seconds, increasing
  /// Key values, `components` floats per key (3 translation/scale, 4 rotation xyzw, the
  /// morph target count for weights); cubic spline stores in-tangent, value, out-tangent per key.
  std::vector<float> output;
  int components = 3;
  Interpolation interpolation = Interpolation::Linear;
};

struct Animation {
  std::string name;
  std::vector<AnimationChannel> channels;
  std::vector<AnimationSampler> samplers;
};

struct Scene {
  std::string name;
  std::vector<Node> nodes;
  std::vector<int> roots;  ///< the default scene's root nodes, in order
  std::vector<SceneMesh> meshes;
  std::vector<PbrMaterial> materials;
  std::vector<SceneTexture> textures;
  std::vector<SceneCamera> cameras;
  std::vector<Light> lights;
  std::vector<Skin> skins;
  std::vector<Animation> animations;
};

}  // namespace softgpu::scene

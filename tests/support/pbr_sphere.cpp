// renderPbrSphere of pbr_sphere.hpp: the one place the tests instantiate a pipeline for
// render::PbrShader (its kernels take long to compile).
#include "support/pbr_sphere.hpp"

#include "softgpu/scene/builtin_models.hpp"

namespace softgpu::ptest {

Frame renderPbrSphere(const SphereView& view, render::PbrShader shader) {
  const Mesh mesh = makeUvSphere(view.slices, view.stacks);
  std::vector<render::PbrVertex> vertices(mesh.positions.size());
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    const vec3 p = mesh.positions[i].xyz();
    // Tangent along +u (the direction of growing longitude, east), handedness +1.
    const vec3 east = length(vec3(p.z, 0.0f, -p.x)) > 0.0f ? normalize(vec3(p.z, 0.0f, -p.x)) : vec3(1.0f, 0.0f, 0.0f);
    vertices[i] = {p, mesh.normals[i], vec4(east, 1.0f), mesh.texcoords[i], mesh.texcoords[i]};
  }
  const dmat4 viewMatrix = lookAt(view.eye, dvec3(0.0), dvec3(0.0, 1.0, 0.0));
  const dmat4 projection = perspective<double>(view.fovY, 1.0, 0.5, 10.0, ClipDepthRange::ZeroToOne);
  shader.transforms = render::PbrTransforms::make(mat4(), mat4(projection * viewMatrix), vec3(view.eye));

  PipelineState state;
  state.vertexLayout = render::pbrVertexLayout();
  state.cullMode = CullMode::Back;
  state.depth = {true, true, CompareOp::Less};
  Device& device = sharedDevice();
  const Pipeline<render::PbrShader> pipeline = device.createPipeline<render::PbrShader>(state, shader);
  const Buffer vb = Buffer::fromVector(vertices);
  const Buffer ib = Buffer::fromVector(mesh.indices);
  TargetSpec spec = TargetSpec::sized(view.size, view.size, Format::D32_FLOAT);
  return runPass(device, spec, [&](CommandBuffer& cb) {
    cb.bindPipeline(pipeline);
    cb.bindVertexBuffer(0, vb);
    cb.bindIndexBuffer(ib, IndexType::U32);
    cb.drawIndexed(static_cast<std::uint32_t>(mesh.indices.size()));
  });
}

}  // namespace softgpu::ptest

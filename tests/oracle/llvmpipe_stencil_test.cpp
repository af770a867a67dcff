// Differential test of the stencil test against Mesa's llvmpipe (OSMesa): a shadow-volume
// scene in perspective (a floor and occluder boxes, then random closed volume boxes drawn
// with two-sided stencil, increment-and-wrap on front faces and decrement-and-wrap on back
// faces where the depth test passes), the same clip positions given to both, and the stencil
// buffers compared pixel by pixel. It has its own small OSMesa context with a
// DEPTH32F_STENCIL8 framebuffer (the id/coverage oracle in llvmpipe_reference.hpp has no
// stencil), and mirrors the scene vertically as that oracle does, so that llvmpipe's
// bottom-left fill rule becomes softgpu's top-left rule; the mirror reverses the winding on
// screen, so GL's front face is clockwise.
//
// Tolerance policy: the vertices are arbitrary floats (projected on the CPU), so as in the
// mesh comparisons of differential_test.cpp the two renderers may snap a vertex within an
// ulp of a 1/512 px tie apart, and they derive depth planes with different float operations
// (a volume face within rounding of the surface depth may pass in one and fail in the other).
// Such pixels are isolated: at least 99.9% of the pixels must hold the same stencil value,
// the policy of the mesh comparisons (observed for these four scenes: every pixel agrees).
#include <gtest/gtest.h>

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>

#include <array>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "softgpu/softgpu.hpp"

namespace softgpu::oracle {
namespace {

constexpr int kW = 128, kH = 128;

using Clip = std::array<float, 4>;

/// llvmpipe with a stencil attachment: draws lists of triangles with the state the shadow
/// scene needs and reads the stencil back (row 0 = top).
class StencilOracle {
 public:
  StencilOracle() {
    const int attributes[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 0, OSMESA_STENCIL_BITS, 0,
                              OSMESA_ACCUM_BITS, 0, OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                              OSMESA_CONTEXT_MAJOR_VERSION, 3, OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
    context_ = OSMesaCreateContextAttribs(attributes, nullptr);
    if (!context_) return;
    makeCurrent();
    auto clipControl = reinterpret_cast<PFNGLCLIPCONTROLPROC>(OSMesaGetProcAddress("glClipControl"));
    if (!clipControl) return;
    clipControl(GL_LOWER_LEFT, GL_ZERO_TO_ONE);  // softgpu's clip z in [0, w], window z = z / w
    program_ = link();
    glGenVertexArrays(1, &vao_);
    glGenBuffers(1, &vbo_);
    GLuint fbo, color, depth;
    glGenFramebuffers(1, &fbo);
    glGenRenderbuffers(1, &color);
    glGenRenderbuffers(1, &depth);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glBindRenderbuffer(GL_RENDERBUFFER, color);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, kW, kH);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color);
    glBindRenderbuffer(GL_RENDERBUFFER, depth);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH32F_STENCIL8, kW, kH);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER, depth);
    available_ = glCheckFramebufferStatus(GL_FRAMEBUFFER) == GL_FRAMEBUFFER_COMPLETE && glGetError() == GL_NO_ERROR;
  }
  ~StencilOracle() {
    if (context_) OSMesaDestroyContext(context_);
  }
  bool available() const { return available_; }

  /// The shadow scene: `scene` with depth LESS and writes, then `volumes` with two-sided
  /// z-pass stencil and neither color nor depth writes.
  std::vector<std::uint8_t> shadowStencil(const std::vector<Clip>& scene, const std::vector<Clip>& volumes) {
    makeCurrent();
    glViewport(0, 0, kW, kH);
    glUseProgram(program_);
    glDisable(GL_CULL_FACE);
    glDisable(GL_MULTISAMPLE);
    glDisable(GL_BLEND);
    glDisable(GL_DEPTH_CLAMP);
    glFrontFace(GL_CW);  // the mirror below reverses the on-screen winding
    glClearColor(0, 0, 0, 0);
    glClearDepth(1.0);
    glClearStencil(0);
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    glDepthMask(GL_TRUE);
    glStencilMask(0xff);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDisable(GL_STENCIL_TEST);
    draw(scene);
    glDepthMask(GL_FALSE);
    glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
    glEnable(GL_STENCIL_TEST);
    glStencilFunc(GL_ALWAYS, 0, 0xff);
    glStencilOpSeparate(GL_FRONT, GL_KEEP, GL_KEEP, GL_INCR_WRAP);
    glStencilOpSeparate(GL_BACK, GL_KEEP, GL_KEEP, GL_DECR_WRAP);
    draw(volumes);
    glFinish();
    std::vector<std::uint8_t> stencil(kW * kH);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    // Mirrored: GL row j is softgpu's row j.
    glReadPixels(0, 0, kW, kH, GL_STENCIL_INDEX, GL_UNSIGNED_BYTE, stencil.data());
    return stencil;
  }

 private:
  void makeCurrent() { OSMesaMakeCurrent(context_, surface_.data(), GL_UNSIGNED_BYTE, 1, 1); }

  void draw(const std::vector<Clip>& positions) {
    std::vector<Clip> mirrored = positions;
    for (Clip& p : mirrored) p[1] = -p[1];
    glBindVertexArray(vao_);
    glBindBuffer(GL_ARRAY_BUFFER, vbo_);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(mirrored.size() * sizeof(Clip)), mirrored.data(),
                 GL_STREAM_DRAW);
    glVertexAttribPointer(0, 4, GL_FLOAT, GL_FALSE, sizeof(Clip), nullptr);
    glEnableVertexAttribArray(0);
    glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(mirrored.size()));
  }

  static GLuint link() {
    const char* vs = "#version 330 core\nlayout(location = 0) in vec4 p;\nvoid main() { gl_Position = p; }";
    const char* fs = "#version 330 core\nout vec4 c;\nvoid main() { c = vec4(1.0); }";
    const GLuint program = glCreateProgram();
    for (auto [stage, source] : {std::pair{GL_VERTEX_SHADER, vs}, std::pair{GL_FRAGMENT_SHADER, fs}}) {
      const GLuint s = glCreateShader(stage);
      glShaderSource(s, 1, &source, nullptr);
      glCompileShader(s);
      glAttachShader(program, s);
      glDeleteShader(s);
    }
    glLinkProgram(program);
    return program;
  }

  OSMesaContext context_ = nullptr;
  std::array<std::uint8_t, 4> surface_{};
  GLuint program_ = 0, vao_ = 0, vbo_ = 0;
  bool available_ = false;
};

/// Passes the clip position through.
struct PassThrough {
  template <class F> struct Varyings {};
  Varyings<float> vertex(const VertexInput& in, vec4& clip) const {
    clip = in.attribute(0);
    return {};
  }
  template <class F> void fragment(const FragmentInput<F, Varyings<F>>&, FragmentOutput<F>& out) const {
    out.color[0] = {F(1.0f), F(1.0f), F(1.0f), F(1.0f)};
  }
};

std::vector<std::uint8_t> softgpuShadowStencil(const std::vector<Clip>& scene, const std::vector<Clip>& volumes) {
  static Device device;
  PipelineState base;
  base.vertexLayout.bindings = {{0, sizeof(Clip), InputRate::Vertex}};
  base.vertexLayout.attributes = {{0, 0, VertexFormat::Float4, 0}};
  PipelineState sceneState = base, volumeState = base;
  sceneState.depth = {true, true, CompareOp::Less};
  volumeState.depth = {true, false, CompareOp::Less};
  volumeState.colorWriteMask[0] = 0;
  volumeState.stencil.testEnable = true;
  volumeState.stencil.front.passOp = StencilOp::IncrementAndWrap;
  volumeState.stencil.back.passOp = StencilOp::DecrementAndWrap;
  const Pipeline<PassThrough> ps = device.createPipeline<PassThrough>(sceneState);
  const Pipeline<PassThrough> pv = device.createPipeline<PassThrough>(volumeState);
  const Buffer bs = Buffer::fromVector(scene), bv = Buffer::fromVector(volumes);
  Image color(Format::RGBA8_UNORM, kW, kH), depth(Format::D32_FLOAT_S8_UINT, kW, kH);
  ClearValues clear;
  clear.color[0] = vec4{0, 0, 0, 0};
  clear.depth = 1.0f;
  clear.stencil = 0;
  CommandBuffer cb;
  cb.beginRendering(RenderTarget::of(&color, &depth), clear);
  cb.bindPipeline(ps);
  cb.bindVertexBuffer(0, bs);
  cb.draw(static_cast<std::uint32_t>(scene.size()));
  cb.bindPipeline(pv);
  cb.bindVertexBuffer(0, bv);
  cb.draw(static_cast<std::uint32_t>(volumes.size()));
  cb.endRendering();
  device.queue().submit(cb).wait();
  return depth.readStencils();
}

/// The 12 triangles of an axis-aligned world box, counter-clockwise seen from outside.
void appendBox(const mat4& viewProjection, const vec3& lo, const vec3& hi, std::vector<Clip>& out) {
  const auto corner = [&](int i) {
    const vec3 p{(i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z};
    const vec4 c = viewProjection * vec4{p.x, p.y, p.z, 1.0f};
    return Clip{c.x, c.y, c.z, c.w};
  };
  // Faces as corner indices in counter-clockwise order seen from outside (right-handed).
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : faces)
    for (int k : {f[0], f[1], f[2], f[0], f[2], f[3]}) out.push_back(corner(k));
}

bool insideViewVolume(const std::vector<Clip>& positions) {
  for (const Clip& p : positions)
    if (!(p[3] > 0.0f && std::fabs(p[0]) <= p[3] && std::fabs(p[1]) <= p[3] && p[2] >= 0.0f && p[2] <= p[3]))
      return false;
  return true;
}

TEST(LlvmpipeStencil, ShadowVolumeStencilCountsAgree) {
  StencilOracle gl;
  if (!gl.available()) GTEST_SKIP() << "no OSMesa core context with DEPTH32F_STENCIL8";
  const mat4 viewProjection =
      perspective(1.0f, 1.0f, 0.5f, 30.0f) * lookAt(vec3{0.0f, 2.0f, 3.0f}, vec3{0.0f, -0.5f, -6.0f}, vec3{0, 1, 0});
  std::mt19937 rng(2024);
  const auto uniform = [&](float lo, float hi) { return lo + (hi - lo) * static_cast<float>(rng() % 100000) / 1e5f; };
  int compared = 0;
  for (int scene = 0; scene < 4; ++scene) {
    std::vector<Clip> sceneTriangles, volumeTriangles;
    appendBox(viewProjection, {-2.5f, -1.2f, -12.0f}, {2.5f, -1.0f, -2.0f}, sceneTriangles);  // the floor slab
    for (int i = 0; i < 4; ++i) {
      const vec3 c{uniform(-1.8f, 1.8f), -1.0f, uniform(-10.0f, -3.0f)};
      appendBox(viewProjection, c - vec3{0.4f, 0.0f, 0.4f}, c + vec3{0.4f, uniform(0.3f, 1.2f), 0.4f}, sceneTriangles);
    }
    for (int i = 0; i < 6; ++i) {
      const vec3 c{uniform(-1.6f, 1.6f), uniform(-1.4f, 0.0f), uniform(-9.0f, -3.5f)};
      const vec3 half{uniform(0.3f, 1.2f), uniform(0.3f, 1.0f), uniform(0.5f, 2.0f)};
      appendBox(viewProjection, c - half, c + half, volumeTriangles);
    }
    ASSERT_TRUE(insideViewVolume(sceneTriangles) && insideViewVolume(volumeTriangles))
        << "the scene must not need clipping (llvmpipe clips at the viewport and re-snaps)";
    const std::vector<std::uint8_t> want = gl.shadowStencil(sceneTriangles, volumeTriangles);
    const std::vector<std::uint8_t> got = softgpuShadowStencil(sceneTriangles, volumeTriangles);
    int same = 0, shadowed = 0;
    for (int i = 0; i < kW * kH; ++i) {
      same += got[i] == want[i];
      shadowed += want[i] != 0;
    }
    EXPECT_GE(same, kW * kH * 999 / 1000) << "scene " << scene << ": " << kW * kH - same << " pixels differ";
    EXPECT_GT(shadowed, kW * kH / 100) << "scene " << scene << " shadows too little to test anything";
    ++compared;
  }
  EXPECT_EQ(compared, 4);
}

}  // namespace
}  // namespace softgpu::oracle

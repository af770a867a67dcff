// The texturing oracle's implementation (see llvmpipe_texture_reference.hpp): its own OSMesa
// core-profile context, one program (clip position + uv in, texture(tex, uv) out), an RGBA8
// FBO and a texture object whose state is set as lpref sets it.
#include "llvmpipe_texture_reference.hpp"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>

#include <cstring>
#include <stdexcept>
#include <string_view>

#include "llvmpipe_reference.hpp"

namespace softgpu::oracle {

namespace {

constexpr const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec4 clipPosition;
layout(location = 1) in vec2 uv;
out vec2 vUV;
void main() { gl_Position = clipPosition; vUV = uv; })";

constexpr const char* kFragmentShader = R"(#version 330 core
in vec2 vUV;
uniform sampler2D tex;
out vec4 color;
void main() { color = vec4(texture(tex, vUV).rgb, 1.0); })";

GLuint compile(GLenum stage, const char* source) {
  const GLuint shader = glCreateShader(stage);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[1024] = {};
    glGetShaderInfoLog(shader, sizeof log, nullptr, log);
    throw std::runtime_error(std::string("llvmpipe texture oracle: shader compile failed: ") + log);
  }
  return shader;
}

void throwOnGlError(const char* where) {
  if (const GLenum e = glGetError(); e != GL_NO_ERROR)
    throw std::runtime_error("llvmpipe texture oracle: GL error " + std::to_string(e) + " " + where);
}

bool hasExtension(std::string_view name) {
  GLint count = 0;
  glGetIntegerv(GL_NUM_EXTENSIONS, &count);
  for (GLint i = 0; i < count; ++i)
    if (name == reinterpret_cast<const char*>(glGetStringi(GL_EXTENSIONS, static_cast<GLuint>(i)))) return true;
  return false;
}

}  // namespace

struct LlvmpipeTextureReference::Context {
  OSMesaContext osmesa = nullptr;
  std::array<std::uint8_t, 4> surface{};
  GLuint program = 0, vertexArray = 0, vertexBuffer = 0, indexBuffer = 0, texture = 0;
  GLuint framebuffer = 0, colorBuffer = 0;
  int width = 0, height = 0;

  Context() {
    const int attributes[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 0, OSMESA_STENCIL_BITS, 0,
                              OSMESA_ACCUM_BITS, 0, OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                              OSMESA_CONTEXT_MAJOR_VERSION, 3, OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
    osmesa = OSMesaCreateContextAttribs(attributes, nullptr);
    if (!osmesa) throw OracleUnavailable("llvmpipe texture oracle: no OSMesa core-profile 3.3 context");
    makeCurrent();
    program = glCreateProgram();
    glAttachShader(program, compile(GL_VERTEX_SHADER, kVertexShader));
    glAttachShader(program, compile(GL_FRAGMENT_SHADER, kFragmentShader));
    glLinkProgram(program);
    GLint ok = 0;
    glGetProgramiv(program, GL_LINK_STATUS, &ok);
    if (!ok) throw std::runtime_error("llvmpipe texture oracle: program link failed");
    glGenVertexArrays(1, &vertexArray);
    glGenBuffers(1, &vertexBuffer);
    glGenBuffers(1, &indexBuffer);
    glGenTextures(1, &texture);
    glGenFramebuffers(1, &framebuffer);
    glGenRenderbuffers(1, &colorBuffer);
    throwOnGlError("while creating the context's objects");
  }
  ~Context() { OSMesaDestroyContext(osmesa); }
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  void makeCurrent() {
    if (!OSMesaMakeCurrent(osmesa, surface.data(), GL_UNSIGNED_BYTE, 1, 1))
      throw OracleUnavailable("llvmpipe texture oracle: OSMesaMakeCurrent failed");
  }
  void ensureTarget(int w, int h) {
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer);
    if (w == width && h == height) return;
    glBindRenderbuffer(GL_RENDERBUFFER, colorBuffer);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colorBuffer);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw std::runtime_error("llvmpipe texture oracle: framebuffer incomplete");
    width = w;
    height = h;
  }
};

LlvmpipeTextureReference::LlvmpipeTextureReference() = default;
LlvmpipeTextureReference::~LlvmpipeTextureReference() = default;

std::vector<std::uint8_t> LlvmpipeTextureReference::render(const std::vector<TexturedVertex>& vertices,
                                                           const std::vector<std::uint32_t>& indices, int width,
                                                           int height, const TextureImage& image, GlFilter filter,
                                                           GlWrap wrap) {
  if (!context_) context_ = std::make_unique<Context>();
  Context& ctx = *context_;
  ctx.makeCurrent();
  ctx.ensureTarget(width, height);

  glBindVertexArray(ctx.vertexArray);
  glBindBuffer(GL_ARRAY_BUFFER, ctx.vertexBuffer);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(TexturedVertex)), vertices.data(),
               GL_STREAM_DRAW);
  glVertexAttribPointer(0, 4, GL_FLOAT, GL_FALSE, sizeof(TexturedVertex), nullptr);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(1, 2, GL_FLOAT, GL_FALSE, sizeof(TexturedVertex),
                        reinterpret_cast<const void*>(offsetof(TexturedVertex, uv)));
  glEnableVertexAttribArray(1);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ctx.indexBuffer);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(indices.size() * 4), indices.data(), GL_STREAM_DRAW);

  // The texture exactly as lpref's load_texture makes it.
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, ctx.texture);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, image.width, image.height, 0, GL_RGBA, GL_UNSIGNED_BYTE, image.rgba.data());
  glGenerateMipmap(GL_TEXTURE_2D);
  const GLint minFilter = filter == GlFilter::Nearest  ? GL_NEAREST
                          : filter == GlFilter::Linear ? GL_LINEAR
                                                       : GL_LINEAR_MIPMAP_LINEAR;
  const GLint magFilter = filter == GlFilter::Nearest ? GL_NEAREST : GL_LINEAR;
  const GLint wrapMode = wrap == GlWrap::Repeat ? GL_REPEAT : wrap == GlWrap::Clamp ? GL_CLAMP_TO_EDGE : GL_MIRRORED_REPEAT;
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, minFilter);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, magFilter);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, wrapMode);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, wrapMode);
  const bool anisotropic = hasExtension("GL_ARB_texture_filter_anisotropic") || hasExtension("GL_EXT_texture_filter_anisotropic");
  if (anisotropic) {
    glTexParameterf(GL_TEXTURE_2D, GL_TEXTURE_MAX_ANISOTROPY, filter == GlFilter::Aniso16 ? 16.0f : 1.0f);
    if (filter == GlFilter::Aniso16) glGetTexParameterfv(GL_TEXTURE_2D, GL_TEXTURE_MAX_ANISOTROPY, &maxAnisotropy_);
  }

  glUseProgram(ctx.program);
  glUniform1i(glGetUniformLocation(ctx.program, "tex"), 0);
  glViewport(0, 0, width, height);
  glDisable(GL_CULL_FACE);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_BLEND);
  glDisable(GL_MULTISAMPLE);
  glDisable(GL_DITHER);
  glClearColor(0.0f, 0.0f, 0.0f, 0.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(indices.size()), GL_UNSIGNED_INT, nullptr);
  glFinish();
  std::vector<std::uint8_t> canvas(static_cast<std::size_t>(width) * height * 4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, canvas.data());
  throwOnGlError("while drawing");
  // GL's row 0 is the bottom: flip to row 0 = top.
  std::vector<std::uint8_t> out(canvas.size());
  const std::size_t row = static_cast<std::size_t>(width) * 4;
  for (int y = 0; y < height; ++y) std::memcpy(&out[y * row], &canvas[(height - 1 - y) * row], row);
  return out;
}

}  // namespace softgpu::oracle

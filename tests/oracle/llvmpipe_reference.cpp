// The llvmpipe oracle's implementation: the OSMesa context and its framebuffer object, the two
// shader programs (triangle ids, coverage counts), the mapping of softgpu's viewport into
// llvmpipe's canvas and the crop of the read-back image into softgpu's row order.
#include "llvmpipe_reference.hpp"

#define GL_GLEXT_PROTOTYPES 1  // the entry points libOSMesa exports; newer ones via OSMesaGetProcAddress
#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string_view>

namespace softgpu::oracle {

namespace {

// Ids are written as 24-bit RGB through an RGBA8 target, so 2^24 - 1 is the largest id.
constexpr std::size_t kMaxTriangles = (std::size_t{1} << 24) - 1;

constexpr const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec4 clipPosition;
void main() { gl_Position = clipPosition; })";

// gl_PrimitiveID counts the triangles of the draw from 0 (GLSL 4.60, "Fragment Shader Special
// Variables"; no geometry shader renumbers them), so in one indexed draw it is the triangle
// index. R = bits 16..23, as softgpu's id shading writes them.
constexpr const char* kIdFragmentShader = R"(#version 330 core
out vec4 color;
void main() {
  uint id = uint(gl_PrimitiveID) + 1u;
  color = vec4(float((id >> 16) & 255u), float((id >> 8) & 255u), float(id & 255u), 255.0) / 255.0;
})";

// 1/255 converts to exactly one UNORM8 step, so additive blending counts the triangles.
constexpr const char* kCountFragmentShader = R"(#version 330 core
out vec4 color;
void main() { color = vec4(1.0 / 255.0); })";

// Multisampled coverage: every covered sample white, so the resolve gives 255 k / N.
constexpr const char* kWhiteFragmentShader = R"(#version 330 core
out vec4 color;
void main() { color = vec4(1.0); })";

// The blend pass: a flat color per triangle from vertex attribute 1.
constexpr const char* kColorVertexShader = R"(#version 330 core
layout(location = 0) in vec4 clipPosition;
layout(location = 1) in vec4 vertexColor;
flat out vec4 triangleColor;
void main() { gl_Position = clipPosition; triangleColor = vertexColor; })";
constexpr const char* kColorFragmentShader = R"(#version 330 core
flat in vec4 triangleColor;
out vec4 color;
void main() { color = triangleColor; })";

// Where softgpu's viewport sits in llvmpipe's canvas, and how clip positions move there.
struct CanvasMapping {
  int width, height, margin;
  bool mirror;

  int canvasWidth() const { return width + 2 * margin; }
  int canvasHeight() const { return height + 2 * margin; }

  // With the viewport covering the whole canvas, window x = (x/w + 1) * Wc/2. The viewport's
  // pixel X must land on canvas pixel X + margin, i.e. (x'/w + 1) * Wc/2 = (x/w + 1) * W/2 +
  // margin, which solves to x' = x * W/Wc: a pure scale, with z and w untouched (so depth and
  // near/far clipping are unchanged). The product is taken in double, then rounded to float;
  // it is exact when W/Wc is a power of two. Mirroring negates y, which is always exact.
  // (glViewport(margin, margin, W, H) would need no scale, but llvmpipe clips primitives to
  // the viewport, nothing is drawn outside it, and that clipping is what the margin avoids.)
  ClipPosition toCanvas(const ClipPosition& p) const {
    const double sx = static_cast<double>(width) / canvasWidth();
    const double sy = static_cast<double>(height) / canvasHeight();
    const double y = mirror ? -static_cast<double>(p[1]) : static_cast<double>(p[1]);
    return {static_cast<float>(p[0] * sx), static_cast<float>(y * sy), p[2], p[3]};
  }

  // GL's row 0 is the bottom of the canvas. Mirrored, canvas window y = softgpu's window y +
  // margin, so softgpu's row j (from the top) is GL row j + margin; unmirrored it is the
  // usual flip.
  int glRowOf(int softgpuRow) const { return margin + (mirror ? softgpuRow : height - 1 - softgpuRow); }
};

void validateArguments(const std::vector<ClipPosition>& positions, const std::vector<std::uint32_t>& indices,
                       int width, int height, int margin) {
  if (width < 1 || height < 1) throw std::invalid_argument("llvmpipe oracle: width and height must be positive");
  if (margin < 0) throw std::invalid_argument("llvmpipe oracle: margin must not be negative");
  if (indices.size() % 3 != 0)
    throw std::invalid_argument("llvmpipe oracle: the index count must be a multiple of 3");
  if (indices.size() / 3 > kMaxTriangles)
    throw std::invalid_argument("llvmpipe oracle: more triangles than 24-bit ids can name");
  if (positions.size() > static_cast<std::size_t>(std::numeric_limits<GLsizei>::max()))
    throw std::invalid_argument("llvmpipe oracle: too many vertices");
  for (std::uint32_t i : indices)
    if (i >= positions.size()) throw std::invalid_argument("llvmpipe oracle: an index is out of range");
}

GLuint compileShader(GLenum stage, const char* source) {
  const GLuint shader = glCreateShader(stage);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = GL_FALSE;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048] = {};
    glGetShaderInfoLog(shader, sizeof log, nullptr, log);
    throw std::runtime_error(std::string("llvmpipe oracle: shader compile failed: ") + log);
  }
  return shader;
}

GLuint linkProgram(const char* fragmentSource, const char* vertexSource = kVertexShader) {
  const GLuint program = glCreateProgram();
  const GLuint vs = compileShader(GL_VERTEX_SHADER, vertexSource);
  const GLuint fs = compileShader(GL_FRAGMENT_SHADER, fragmentSource);
  glAttachShader(program, vs);
  glAttachShader(program, fs);
  glLinkProgram(program);
  glDeleteShader(vs);  // flagged only: they live on while attached
  glDeleteShader(fs);
  GLint ok = GL_FALSE;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048] = {};
    glGetProgramInfoLog(program, sizeof log, nullptr, log);
    throw std::runtime_error(std::string("llvmpipe oracle: program link failed: ") + log);
  }
  return program;
}

bool hasExtension(std::string_view name) {
  GLint count = 0;
  glGetIntegerv(GL_NUM_EXTENSIONS, &count);
  for (GLint i = 0; i < count; ++i)
    if (name == reinterpret_cast<const char*>(glGetStringi(GL_EXTENSIONS, static_cast<GLuint>(i)))) return true;
  return false;
}

void throwOnGlError(const char* where) {
  const GLenum error = glGetError();
  if (error == GL_NO_ERROR) return;
  while (glGetError() != GL_NO_ERROR) {
  }
  char message[128];
  std::snprintf(message, sizeof message, "llvmpipe oracle: GL error 0x%04x %s", error, where);
  throw std::runtime_error(message);
}

}  // namespace

struct LlvmpipeReference::DrawRequest {
  enum class Pass { Ids, Counts, Blend, White };
  const std::vector<ClipPosition>& positions;
  const std::vector<std::uint32_t>& indices;
  CanvasMapping mapping;
  ClipDepthRange clipDepth;
  Pass pass;
  bool depthTest;
  // The blend pass only.
  const std::vector<std::array<float, 4>>* colors = nullptr;
  BlendPreset blend = BlendPreset::Alpha;
  std::array<float, 4> clearColor{0.0f, 0.0f, 0.0f, 0.0f};
  int samples = 1;  ///< above 1: drawn into a multisample canvas and resolved by a blit
};

struct LlvmpipeReference::Context {
  OSMesaContext osmesa = nullptr;
  // OSMesa only makes a context current together with a buffer of its own; we draw into the
  // FBO below, so a 1x1 one does.
  std::array<std::uint8_t, 4> defaultSurface{};
  std::string renderer;
  GLint maxCanvasSize = 0;
  PFNGLCLIPCONTROLPROC clipControl = nullptr;
  GLuint idProgram = 0, countProgram = 0, colorProgram = 0, whiteProgram = 0;
  GLuint vertexArray = 0, vertexBuffer = 0, indexBuffer = 0, colorVertexBuffer = 0;
  GLuint framebuffer = 0, colorBuffer = 0, depthBuffer = 0;
  int canvasWidth = 0, canvasHeight = 0;
  // The multisample canvas (created on first use) and the entry points it needs, looked up
  // like glClipControl.
  GLuint msFramebuffer = 0, msColorBuffer = 0;
  int msWidth = 0, msHeight = 0, msSamples = 0;
  PFNGLRENDERBUFFERSTORAGEMULTISAMPLEPROC storageMultisample = nullptr;
  PFNGLBLITFRAMEBUFFERPROC blitFramebuffer = nullptr;

  Context() {
    // Core profile 3.3 as lpref uses; Mesa 22.3 returns a 4.5 core context for it. The
    // default framebuffer gets no depth or stencil: nothing is drawn there.
    const int attributes[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 0, OSMESA_STENCIL_BITS, 0,
                              OSMESA_ACCUM_BITS, 0, OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                              OSMESA_CONTEXT_MAJOR_VERSION, 3, OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
    osmesa = OSMesaCreateContextAttribs(attributes, nullptr);
    if (!osmesa)
      throw OracleUnavailable(
          "llvmpipe oracle: OSMesaCreateContextAttribs failed: no OSMesa core-profile 3.3 context "
          "(is Mesa's libosmesa6 with llvmpipe installed?)");
    try {
      initialize();
    } catch (...) {
      OSMesaDestroyContext(osmesa);  // the destructor does not run for a throwing constructor
      throw;
    }
  }

  void initialize() {
    makeCurrent();
    renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    // softgpu clips to 0 <= z <= w; glClipControl gives GL exactly that (no z' = 2z - w rounding).
    GLint major = 0, minor = 0;
    glGetIntegerv(GL_MAJOR_VERSION, &major);
    glGetIntegerv(GL_MINOR_VERSION, &minor);
    // libOSMesa exports only the older GL entry points, so this one is looked up.
    clipControl = reinterpret_cast<PFNGLCLIPCONTROLPROC>(OSMesaGetProcAddress("glClipControl"));
    if ((major * 10 + minor < 45 && !hasExtension("GL_ARB_clip_control")) || !clipControl)
      throw OracleUnavailable("llvmpipe oracle: " + renderer + " lacks glClipControl (GL 4.5 / ARB_clip_control)");
    GLint maxViewport[2] = {};
    glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &maxCanvasSize);
    glGetIntegerv(GL_MAX_VIEWPORT_DIMS, maxViewport);
    maxCanvasSize = std::min({maxCanvasSize, maxViewport[0], maxViewport[1]});
    idProgram = linkProgram(kIdFragmentShader);
    countProgram = linkProgram(kCountFragmentShader);
    colorProgram = linkProgram(kColorFragmentShader, kColorVertexShader);
    whiteProgram = linkProgram(kWhiteFragmentShader);
    glGenVertexArrays(1, &vertexArray);
    glGenBuffers(1, &vertexBuffer);
    glGenBuffers(1, &colorVertexBuffer);
    glGenBuffers(1, &indexBuffer);
    glGenFramebuffers(1, &framebuffer);
    glGenRenderbuffers(1, &colorBuffer);
    glGenRenderbuffers(1, &depthBuffer);
    throwOnGlError("while creating the context's objects");
  }

  ~Context() { OSMesaDestroyContext(osmesa); }  // frees every GL object of the context

  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  // Another instance (or other code) may have made its own context current on this thread.
  void makeCurrent() {
    if (!OSMesaMakeCurrent(osmesa, defaultSurface.data(), GL_UNSIGNED_BYTE, 1, 1))
      throw OracleUnavailable("llvmpipe oracle: OSMesaMakeCurrent failed");
  }

  // RGBA8 color, single-sample. Depth is 32-bit float, the format of softgpu's depth buffer:
  // both then compare the same float depths (a 24-bit or UNORM32 buffer would round them first).
  void ensureCanvas(int width, int height) {
    if (width > maxCanvasSize || height > maxCanvasSize)
      throw std::invalid_argument("llvmpipe oracle: canvas " + std::to_string(width) + "x" +
                                  std::to_string(height) + " exceeds llvmpipe's " + std::to_string(maxCanvasSize));
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer);
    if (width == canvasWidth && height == canvasHeight) return;
    glBindRenderbuffer(GL_RENDERBUFFER, colorBuffer);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colorBuffer);
    glBindRenderbuffer(GL_RENDERBUFFER, depthBuffer);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT32F, width, height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depthBuffer);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw std::runtime_error("llvmpipe oracle: framebuffer incomplete");
    throwOnGlError("while sizing the canvas");
    canvasWidth = width;
    canvasHeight = height;
  }

  // An RGBA8 canvas with `samples` samples (no depth: coverage only), bound for drawing.
  void ensureMultisampleCanvas(int width, int height, int samples) {
    if (!storageMultisample) {
      storageMultisample = reinterpret_cast<PFNGLRENDERBUFFERSTORAGEMULTISAMPLEPROC>(
          OSMesaGetProcAddress("glRenderbufferStorageMultisample"));
      blitFramebuffer = reinterpret_cast<PFNGLBLITFRAMEBUFFERPROC>(OSMesaGetProcAddress("glBlitFramebuffer"));
      if (!storageMultisample || !blitFramebuffer)
        throw OracleUnavailable("llvmpipe oracle: no glRenderbufferStorageMultisample / glBlitFramebuffer");
      glGenFramebuffers(1, &msFramebuffer);
      glGenRenderbuffers(1, &msColorBuffer);
    }
    GLint maxSamples = 0;
    glGetIntegerv(GL_MAX_SAMPLES, &maxSamples);
    if (samples > maxSamples)
      throw OracleUnavailable("llvmpipe oracle: " + std::to_string(samples) + " samples requested, GL_MAX_SAMPLES is " +
                              std::to_string(maxSamples));
    glBindFramebuffer(GL_FRAMEBUFFER, msFramebuffer);
    if (width == msWidth && height == msHeight && samples == msSamples) return;
    glBindRenderbuffer(GL_RENDERBUFFER, msColorBuffer);
    storageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, width, height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, msColorBuffer);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw OracleUnavailable("llvmpipe oracle: multisample framebuffer incomplete");
    GLint got = 0;
    glGetIntegerv(GL_SAMPLES, &got);
    if (got != samples)
      throw OracleUnavailable("llvmpipe oracle: asked for " + std::to_string(samples) + " samples, got " +
                              std::to_string(got));
    throwOnGlError("while sizing the multisample canvas");
    msWidth = width;
    msHeight = height;
    msSamples = samples;
  }
};

LlvmpipeReference::LlvmpipeReference() = default;
LlvmpipeReference::~LlvmpipeReference() = default;

LlvmpipeReference::Context& LlvmpipeReference::context() {
  if (!context_) context_ = std::make_unique<Context>();
  context_->makeCurrent();
  return *context_;
}

std::string LlvmpipeReference::renderer() { return context().renderer; }

std::vector<std::uint32_t> LlvmpipeReference::renderTriangleIds(const std::vector<ClipPosition>& clipPositions,
                                                                const std::vector<std::uint32_t>& indices,
                                                                int width, int height,
                                                                const IdRenderOptions& options) {
  validateArguments(clipPositions, indices, width, height, options.margin);
  const CanvasMapping mapping{width, height, options.margin, options.mirrorForTopLeftRule};
  const DrawRequest request{clipPositions, indices, mapping, options.clipDepth, DrawRequest::Pass::Ids,
                            options.depthTest};
  const std::vector<std::uint8_t> rgba = drawRgba(request);
  std::vector<std::uint32_t> ids(static_cast<std::size_t>(width) * height);
  for (std::size_t i = 0; i < ids.size(); ++i)
    ids[i] = std::uint32_t{rgba[4 * i]} << 16 | std::uint32_t{rgba[4 * i + 1]} << 8 | rgba[4 * i + 2];
  return ids;
}

std::vector<std::uint8_t> LlvmpipeReference::renderTriangleCoverageCounts(
    const std::vector<ClipPosition>& clipPositions, const std::vector<std::uint32_t>& indices, int width, int height,
    const CoverageRenderOptions& options) {
  validateArguments(clipPositions, indices, width, height, options.margin);
  const CanvasMapping mapping{width, height, options.margin, options.mirrorForTopLeftRule};
  const DrawRequest request{clipPositions, indices, mapping, options.clipDepth, DrawRequest::Pass::Counts,
                            /*depthTest=*/false};
  const std::vector<std::uint8_t> rgba = drawRgba(request);
  std::vector<std::uint8_t> counts(static_cast<std::size_t>(width) * height);
  for (std::size_t i = 0; i < counts.size(); ++i) counts[i] = rgba[4 * i];
  return counts;
}

std::vector<std::uint8_t> LlvmpipeReference::renderTriangleSampleCoverage(
    const std::vector<ClipPosition>& clipPositions, const std::vector<std::uint32_t>& indices, int width, int height,
    int samples, const CoverageRenderOptions& options) {
  validateArguments(clipPositions, indices, width, height, options.margin);
  if (samples < 2) throw std::invalid_argument("llvmpipe oracle: sample coverage needs 2 or more samples");
  const CanvasMapping mapping{width, height, options.margin, options.mirrorForTopLeftRule};
  DrawRequest request{clipPositions, indices, mapping, options.clipDepth, DrawRequest::Pass::White,
                      /*depthTest=*/false};
  request.samples = samples;
  const std::vector<std::uint8_t> rgba = drawRgba(request);
  std::vector<std::uint8_t> counts(static_cast<std::size_t>(width) * height);
  for (std::size_t i = 0; i < counts.size(); ++i)
    counts[i] = static_cast<std::uint8_t>(std::lround(rgba[4 * i] * samples / 255.0));
  return counts;
}

std::vector<std::uint8_t> LlvmpipeReference::renderBlendedTriangles(
    const std::vector<ClipPosition>& clipPositions, const std::vector<std::array<float, 4>>& vertexColors,
    const std::vector<std::uint32_t>& indices, int width, int height, const BlendRenderOptions& options) {
  validateArguments(clipPositions, indices, width, height, options.margin);
  if (vertexColors.size() != clipPositions.size())
    throw std::invalid_argument("llvmpipe oracle: one color per vertex is needed");
  const CanvasMapping mapping{width, height, options.margin, options.mirrorForTopLeftRule};
  DrawRequest request{clipPositions, indices, mapping, options.clipDepth, DrawRequest::Pass::Blend,
                      /*depthTest=*/false};
  request.colors = &vertexColors;
  request.blend = options.blend;
  request.clearColor = options.clearColor;
  return drawRgba(request);
}

std::size_t LlvmpipeReference::trianglesClippedByCanvas(const std::vector<ClipPosition>& clipPositions,
                                                        const std::vector<std::uint32_t>& indices, int width,
                                                        int height, int margin) {
  validateArguments(clipPositions, indices, width, height, margin);
  const CanvasMapping mapping{width, height, margin, true};  // mirroring is symmetric here
  auto outside = [&](std::uint32_t index) {
    const ClipPosition p = mapping.toCanvas(clipPositions[index]);
    const float w = p[3];
    return !(w > 0.0f && -w <= p[0] && p[0] <= w && -w <= p[1] && p[1] <= w);  // NaN counts as outside
  };
  std::size_t clipped = 0;
  for (std::size_t t = 0; t + 2 < indices.size(); t += 3)
    clipped += outside(indices[t]) || outside(indices[t + 1]) || outside(indices[t + 2]);
  return clipped;
}

std::vector<std::uint8_t> LlvmpipeReference::drawRgba(const DrawRequest& request) {
  Context& ctx = context();
  const CanvasMapping& mapping = request.mapping;
  const int canvasWidth = mapping.canvasWidth(), canvasHeight = mapping.canvasHeight();
  ctx.ensureCanvas(canvasWidth, canvasHeight);
  const bool multisampled = request.samples > 1;
  if (multisampled) ctx.ensureMultisampleCanvas(canvasWidth, canvasHeight, request.samples);

  std::vector<ClipPosition> canvasPositions;
  canvasPositions.reserve(request.positions.size());
  for (const ClipPosition& p : request.positions) canvasPositions.push_back(mapping.toCanvas(p));

  glBindVertexArray(ctx.vertexArray);
  glBindBuffer(GL_ARRAY_BUFFER, ctx.vertexBuffer);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(canvasPositions.size() * sizeof(ClipPosition)),
               canvasPositions.data(), GL_STREAM_DRAW);
  glVertexAttribPointer(0, 4, GL_FLOAT, GL_FALSE, sizeof(ClipPosition), nullptr);
  glEnableVertexAttribArray(0);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ctx.indexBuffer);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(request.indices.size() * sizeof(std::uint32_t)),
               request.indices.data(), GL_STREAM_DRAW);

  const bool ids = request.pass == DrawRequest::Pass::Ids;
  const bool blendPass = request.pass == DrawRequest::Pass::Blend;
  if (blendPass) {
    glBindBuffer(GL_ARRAY_BUFFER, ctx.colorVertexBuffer);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(request.colors->size() * sizeof(std::array<float, 4>)),
                 request.colors->data(), GL_STREAM_DRAW);
    glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, sizeof(std::array<float, 4>), nullptr);
    glEnableVertexAttribArray(1);
  } else {
    glDisableVertexAttribArray(1);
  }
  const bool white = request.pass == DrawRequest::Pass::White;
  glUseProgram(ids ? ctx.idProgram : blendPass ? ctx.colorProgram : white ? ctx.whiteProgram : ctx.countProgram);
  glViewport(0, 0, canvasWidth, canvasHeight);
  glDepthRange(0.0, 1.0);
  ctx.clipControl(GL_LOWER_LEFT,
                request.clipDepth == ClipDepthRange::ZeroToOne ? GL_ZERO_TO_ONE : GL_NEGATIVE_ONE_TO_ONE);
  // Everything that could alter which triangle lands in a pixel, off unless asked for.
  glDisable(GL_CULL_FACE);
  glDisable(GL_SCISSOR_TEST);
  glDisable(GL_DEPTH_CLAMP);
  if (multisampled) glEnable(GL_MULTISAMPLE);
  else glDisable(GL_MULTISAMPLE);
  glDisable(GL_SAMPLE_ALPHA_TO_COVERAGE);
  glDisable(GL_SAMPLE_COVERAGE);
  glDisable(GL_DITHER);
  glDisable(GL_STENCIL_TEST);
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  if (ids && request.depthTest) {
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDepthMask(GL_TRUE);
  } else {
    glDisable(GL_DEPTH_TEST);
  }
  if (ids || white) {
    glDisable(GL_BLEND);
  } else {
    glEnable(GL_BLEND);
    glBlendEquation(GL_FUNC_ADD);
    if (blendPass && request.blend == BlendPreset::Alpha) glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    else glBlendFunc(GL_ONE, GL_ONE);
  }
  const std::array<float, 4> clear = blendPass ? request.clearColor : std::array<float, 4>{0.0f, 0.0f, 0.0f, 0.0f};
  glClearColor(clear[0], clear[1], clear[2], clear[3]);
  glClearDepth(1.0);
  glClear(multisampled ? GL_COLOR_BUFFER_BIT : GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  if (!request.indices.empty())
    glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(request.indices.size()), GL_UNSIGNED_INT, nullptr);
  if (multisampled) {  // resolve: each pixel of the single-sample canvas = the average of its samples
    glBindFramebuffer(GL_READ_FRAMEBUFFER, ctx.msFramebuffer);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, ctx.framebuffer);
    ctx.blitFramebuffer(0, 0, canvasWidth, canvasHeight, 0, 0, canvasWidth, canvasHeight, GL_COLOR_BUFFER_BIT,
                        GL_NEAREST);
    glBindFramebuffer(GL_FRAMEBUFFER, ctx.framebuffer);
  }
  glFinish();

  std::vector<std::uint8_t> canvas(static_cast<std::size_t>(canvasWidth) * canvasHeight * 4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, canvasWidth, canvasHeight, GL_RGBA, GL_UNSIGNED_BYTE, canvas.data());
  throwOnGlError("while drawing");

  const std::size_t rowBytes = static_cast<std::size_t>(mapping.width) * 4;
  std::vector<std::uint8_t> image(rowBytes * mapping.height);
  for (int row = 0; row < mapping.height; ++row) {
    const std::size_t src = (static_cast<std::size_t>(mapping.glRowOf(row)) * canvasWidth + mapping.margin) * 4;
    std::memcpy(&image[row * rowBytes], &canvas[src], rowBytes);
  }
  return image;
}

}  // namespace softgpu::oracle

// Shared helpers of the pipeline tests (see pipeline_test_util.hpp). The references here are
// written from the rules (Vulkan 28.7 "Basic Polygon Rasterization", the top-left rule of
// D3D11 3.4.2.1, Sutherland-Hodgman), not from src/pipeline, so they can disagree with it.
#include "support/pipeline_test_util.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>

namespace softgpu::ptest {

VertexLayout standardLayout() {
  VertexLayout layout;
  layout.bindings.push_back({0, sizeof(Vertex), InputRate::Vertex});
  layout.attributes.push_back({0, 0, VertexFormat::Float4, 0});
  layout.attributes.push_back({1, 0, VertexFormat::Float4, 16});
  return layout;
}

PipelineState standardState(Topology topology) {
  PipelineState s;
  s.vertexLayout = standardLayout();
  s.topology = topology;
  return s;
}

vec4 windowToClip(double x, double y, int width, int height, double z, double w) {
  const double nx = 2.0 * x / width - 1.0, ny = 1.0 - 2.0 * y / height;
  return {static_cast<float>(nx * w), static_cast<float>(ny * w), static_cast<float>(z * w), static_cast<float>(w)};
}

dvec2 ndcToWindow(double nx, double ny, int width, int height) {
  return {(nx + 1.0) * 0.5 * width, (1.0 - ny) * 0.5 * height};
}

dvec2 pixelCenterNdc(int px, int py, int width, int height) {
  return {2.0 * (px + 0.5) / width - 1.0, 1.0 - 2.0 * (py + 0.5) / height};
}

Device& sharedDevice() {
  static Device device(DeviceOptions{.threads = 2, .tileSize = 64});
  return device;
}

PipelineStatistics Frame::total() const {
  PipelineStatistics s;
  for (const PipelineStatistics& d : drawStats) s += d;
  return s;
}

int Frame::countNot(const vec4& background) const {
  int n = 0;
  for (const vec4& c : color) n += !(c == background);
  return n;
}

std::vector<std::uint8_t> Frame::maskOfX() const {
  std::vector<std::uint8_t> m(color.size());
  for (std::size_t i = 0; i < color.size(); ++i) m[i] = color[i].x != 0.0f;
  return m;
}

Frame runPass(Device& device, const TargetSpec& spec, const std::function<void(CommandBuffer&)>& record) {
  Image color(spec.colorFormat, spec.width, spec.height);
  std::optional<Image> depth;
  if (spec.depthFormat) {
    depth.emplace(*spec.depthFormat, spec.width, spec.height);
    depth->clearDepth(1.0f);
  }
  ClearValues clear;
  clear.color[0] = spec.clearColor;
  clear.depth = spec.clearDepth;
  CommandBuffer cb;
  cb.beginRendering(RenderTarget::of(&color, depth ? &*depth : nullptr), clear);
  record(cb);
  cb.endRendering();
  const Fence fence = device.queue().submit(cb);
  fence.wait();

  Frame f;
  f.width = spec.width;
  f.height = spec.height;
  f.color.resize(static_cast<std::size_t>(spec.width) * spec.height);
  for (int y = 0; y < spec.height; ++y)
    for (int x = 0; x < spec.width; ++x) f.color[static_cast<std::size_t>(y) * spec.width + x] = color.readColor(x, y);
  if (depth) f.depth = depth->readFloats();
  f.drawStats = fence.drawStatistics();
  return f;
}

std::vector<Vertex> toVertices(std::span<const WindowTriangle> triangles, int width, int height, double z) {
  std::vector<Vertex> v;
  v.reserve(triangles.size() * 3);
  for (const WindowTriangle& t : triangles)
    for (const dvec2& p : t.v) v.push_back({windowToClip(p.x, p.y, width, height, z), {}});
  return v;
}

std::vector<std::vector<std::uint8_t>> renderCoverageEach(Device& device, std::span<const WindowTriangle> triangles,
                                                          int width, int height, std::vector<PipelineStatistics>* stats,
                                                          std::optional<Rect> scissor) {
  PipelineState state = standardState();
  state.scissor = scissor;
  const Pipeline<IdShader> pipeline = device.createPipeline<IdShader>(state);
  const Buffer buffer = Buffer::fromVector(toVertices(triangles, width, height));
  std::vector<std::unique_ptr<Image>> images;
  CommandBuffer cb;
  ClearValues clear;
  clear.color[0] = vec4{0.0f, 0.0f, 0.0f, 0.0f};
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    images.push_back(std::make_unique<Image>(Format::R32_FLOAT, width, height));
    cb.beginRendering(RenderTarget::of(images.back().get()), clear);
    cb.bindPipeline(pipeline);
    cb.bindVertexBuffer(0, buffer);
    cb.draw(3, 1, static_cast<std::uint32_t>(3 * i));
    cb.endRendering();
  }
  const Fence fence = device.queue().submit(cb);
  fence.wait();
  if (stats) *stats = fence.drawStatistics();
  std::vector<std::vector<std::uint8_t>> masks;
  masks.reserve(triangles.size());
  for (const auto& image : images) {
    const std::vector<float> values = image->readFloats();
    std::vector<std::uint8_t> m(values.size());
    for (std::size_t i = 0; i < values.size(); ++i) m[i] = values[i] != 0.0f;
    masks.push_back(std::move(m));
  }
  return masks;
}

std::vector<int> renderIdImage(Device& device, std::span<const WindowTriangle> triangles, int width, int height) {
  const TargetSpec spec = TargetSpec::sized(width, height);
  const Frame f = drawVertices(device, spec, standardState(), IdShader{}, toVertices(triangles, width, height));
  std::vector<int> ids(f.color.size());
  for (std::size_t i = 0; i < ids.size(); ++i) ids[i] = static_cast<int>(f.color[i].x);
  return ids;
}

std::int64_t snapToSubpixel(double c) {
  const double v = c * 256.0;  // exact: a power-of-two scale
  const double f = std::floor(v);
  const double frac = v - f;   // exact for |v| < 2^52
  std::int64_t n = static_cast<std::int64_t>(f);
  if (frac > 0.5) return n + 1;
  if (frac < 0.5) return n;
  return (n % 2 == 0) ? n : n + 1;  // a tie: to the even neighbour
}

SnappedTriangle snap(const WindowTriangle& t) {
  SnappedTriangle s;
  for (int i = 0; i < 3; ++i) {
    s.x[i] = snapToSubpixel(t.v[i].x);
    s.y[i] = snapToSubpixel(t.v[i].y);
  }
  return s;
}

namespace {

int sign(std::int64_t v) { return (v > 0) - (v < 0); }

/// (b - a) x (p - a): positive when p is clockwise of a->b on screen (y down).
std::int64_t cross(std::int64_t ax, std::int64_t ay, std::int64_t bx, std::int64_t by, std::int64_t px,
                   std::int64_t py) {
  return (bx - ax) * (py - ay) - (by - ay) * (px - ax);
}

}  // namespace

bool referenceCovers(const SnappedTriangle& t, int px, int py) {
  const std::int64_t sx = 256 * static_cast<std::int64_t>(px) + 128, sy = 256 * static_cast<std::int64_t>(py) + 128;
  if (cross(t.x[0], t.y[0], t.x[1], t.y[1], t.x[2], t.y[2]) == 0) return false;
  for (int e = 0; e < 3; ++e) {
    const int a = e, b = (e + 1) % 3, c = (e + 2) % 3;
    const int sideC = sign(cross(t.x[a], t.y[a], t.x[b], t.y[b], t.x[c], t.y[c]));
    const int sideS = sign(cross(t.x[a], t.y[a], t.x[b], t.y[b], sx, sy));
    if (sideS == sideC) continue;  // strictly on the third vertex's side of this edge
    if (sideS != 0) return false;  // strictly outside
    // Exactly on the edge: covered only for a top or a left edge.
    const std::int64_t dy = t.y[b] - t.y[a];
    const bool top = dy == 0 && t.y[c] > t.y[a];
    // x of the edge at the third vertex's row is a.x + (c.y - a.y)(b.x - a.x)/dy; the third
    // vertex lies to the right when c.x minus that is positive, i.e. when
    // ((c.x - a.x) dy - (c.y - a.y)(b.x - a.x)) has the sign of dy.
    const std::int64_t right = (t.x[c] - t.x[a]) * dy - (t.y[c] - t.y[a]) * (t.x[b] - t.x[a]);
    const bool left = dy != 0 && sign(right) == sign(dy);
    if (!(top || left)) return false;
  }
  return true;
}

std::vector<std::uint8_t> referenceCoverage(const WindowTriangle& t, int width, int height) {
  const SnappedTriangle s = snap(t);
  std::vector<std::uint8_t> m(static_cast<std::size_t>(width) * height, 0);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) m[static_cast<std::size_t>(y) * width + x] = referenceCovers(s, x, y);
  return m;
}

std::vector<std::uint8_t> referencePolygonCoverage(std::span<const std::array<std::int64_t, 2>> v, int width,
                                                   int height) {
  std::vector<std::uint8_t> m(static_cast<std::size_t>(width) * height, 0);
  const std::size_t n = v.size();
  if (n < 3) return m;
  std::int64_t area2 = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto& a = v[i];
    const auto& b = v[(i + 1) % n];
    area2 += a[0] * b[1] - b[0] * a[1];
  }
  const std::int64_t s = sign(area2);
  if (s == 0) return m;
  for (int py = 0; py < height; ++py)
    for (int px = 0; px < width; ++px) {
      const std::int64_t sx = 256 * static_cast<std::int64_t>(px) + 128, sy = 256 * static_cast<std::int64_t>(py) + 128;
      bool covered = true;
      for (std::size_t i = 0; i < n && covered; ++i) {
        const auto& a = v[i];
        const auto& b = v[(i + 1) % n];
        if (a == b) continue;
        // Inside function E(p) = s * (b - a) x (p - a), positive inside; its gradient says
        // where the interior lies: dE/dy > 0 (interior below) on a horizontal top edge,
        // dE/dx > 0 (interior to the right) on a left edge.
        const std::int64_t e = s * cross(a[0], a[1], b[0], b[1], sx, sy);
        if (e > 0) continue;
        if (e < 0) {
          covered = false;
          continue;
        }
        const std::int64_t dEdx = -s * (b[1] - a[1]), dEdy = s * (b[0] - a[0]);
        covered = dEdx > 0 || (dEdx == 0 && dEdy > 0);
      }
      m[static_cast<std::size_t>(py) * width + px] = covered;
    }
  return m;
}

std::vector<dvec4> clipPolygon(std::vector<dvec4> polygon, std::span<const dvec4> planes) {
  for (const dvec4& plane : planes) {
    std::vector<dvec4> out;
    const std::size_t n = polygon.size();
    for (std::size_t i = 0; i < n; ++i) {
      const dvec4& a = polygon[i];
      const dvec4& b = polygon[(i + 1) % n];
      const double da = dot(plane, a), db = dot(plane, b);
      if (da >= 0) out.push_back(a);
      if ((da >= 0) != (db >= 0)) out.push_back(a + (b - a) * (da / (da - db)));
    }
    polygon = std::move(out);
    if (polygon.empty()) break;
  }
  return polygon;
}

std::vector<dvec4> viewVolumePlanes(ClipDepthRange range) {
  return {range == ClipDepthRange::ZeroToOne ? dvec4{0, 0, 1, 0} : dvec4{0, 0, 1, 1},
          dvec4{0, 0, -1, 1},
          dvec4{1, 0, 0, 1},
          dvec4{-1, 0, 0, 1},
          dvec4{0, 1, 0, 1},
          dvec4{0, -1, 0, 1}};
}

std::vector<PixelClass> classifyPixels(std::span<const dvec2> poly, int width, int height, double margin) {
  std::vector<PixelClass> c(static_cast<std::size_t>(width) * height, PixelClass::Outside);
  const std::size_t n = poly.size();
  if (n < 3) return c;
  double area2 = 0;
  for (std::size_t i = 0; i < n; ++i) area2 += poly[i].x * poly[(i + 1) % n].y - poly[(i + 1) % n].x * poly[i].y;
  if (std::abs(area2) < 1e-12) return c;
  const double s = area2 > 0 ? 1.0 : -1.0;
  for (int py = 0; py < height; ++py)
    for (int px = 0; px < width; ++px) {
      const double x = px + 0.5, y = py + 0.5;
      bool inside = true, outside = false;
      for (std::size_t i = 0; i < n; ++i) {
        const dvec2 a = poly[i], b = poly[(i + 1) % n];
        const double len = std::hypot(b.x - a.x, b.y - a.y);
        if (len < 1e-12) continue;
        const double d = s * ((b.x - a.x) * (y - a.y) - (b.y - a.y) * (x - a.x)) / len;
        if (d < -margin) outside = true;
        if (d <= margin) inside = false;
      }
      c[static_cast<std::size_t>(py) * width + px] =
          outside ? PixelClass::Outside : inside ? PixelClass::Inside : PixelClass::Ambiguous;
    }
  return c;
}

std::string describeMaskDifference(std::span<const std::uint8_t> got, std::span<const std::uint8_t> want, int width,
                                   int limit) {
  std::ostringstream s;
  int count = 0;
  for (std::size_t i = 0; i < got.size() && i < want.size(); ++i) {
    if (got[i] == want[i]) continue;
    if (++count <= limit)
      s << " (" << i % width << "," << i / width << ") got " << int(got[i]) << " want " << int(want[i]) << ";";
  }
  s << " [" << count << " differing pixels]";
  return s.str();
}

std::int64_t Rng::range(std::int64_t lo, std::int64_t hi) {
  const std::uint64_t span = static_cast<std::uint64_t>(hi - lo) + 1;
  const std::uint64_t r = (static_cast<std::uint64_t>(engine_()) << 32) | engine_();
  return lo + static_cast<std::int64_t>(r % span);
}

double Rng::unit() {
  const std::uint64_t r = (static_cast<std::uint64_t>(engine_()) << 32) | engine_();
  return static_cast<double>(r >> 11) * (1.0 / 9007199254740992.0);
}

dvec2 randomGridPoint(Rng& rng, double lo, double hi) {
  const auto lo256 = static_cast<std::int64_t>(std::ceil(lo * 256)), hi256 = static_cast<std::int64_t>(std::floor(hi * 256));
  return {rng.range(lo256, hi256) / 256.0, rng.range(lo256, hi256) / 256.0};
}

}  // namespace softgpu::ptest

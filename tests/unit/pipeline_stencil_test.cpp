// The stencil test, through the public API: every stencil op in each of its three roles
// (fail, depth fail, pass) and every compare op with read masks, against their definitions
// over a grid of stored values x references, through real draws; write masks; separate
// front and back state (lines and points count as front); static and dynamic references; a
// shadow-volume scene (z-pass and z-fail) and an outline effect checked pixel by pixel
// against masks computed here from closed-form geometry; early and late tests with a
// discarding shader; 1 vs N threads bit-identical; and invalid state rejected with ApiError.
#include <gtest/gtest.h>

#include <functional>

#include "support/pipeline_test_util.hpp"

namespace softgpu::ptest {
namespace {

constexpr int kW = 64, kH = 64;

/// Two triangles covering the window rectangle [x0, x1) x [y0, y1) at NDC depth z, wound
/// counter-clockwise on screen (front-facing) or clockwise (back-facing).
std::vector<Vertex> rect(double x0, double y0, double x1, double y1, double z, bool front = true, int w = kW,
                         int h = kH) {
  const vec4 a = windowToClip(x0, y0, w, h, z), b = windowToClip(x1, y0, w, h, z), c = windowToClip(x1, y1, w, h, z),
             d = windowToClip(x0, y1, w, h, z);
  if (front) return {{a, {}}, {d, {}}, {c, {}}, {a, {}}, {c, {}}, {b, {}}};
  return {{a, {}}, {b, {}}, {c, {}}, {a, {}}, {c, {}}, {d, {}}};
}

/// What a stencil pass reads back.
struct StencilFrame {
  std::vector<vec4> color;
  std::vector<float> depth;
  std::vector<std::uint8_t> stencil;
  std::vector<PipelineStatistics> drawStats;
  const vec4& at(int x, int y) const { return color[static_cast<std::size_t>(y) * kW + x]; }
  std::uint8_t stencilAt(int x, int y) const { return stencil[static_cast<std::size_t>(y) * kW + x]; }
};

StencilFrame runStencilPass(Device& device, Format depthFormat, const ClearValues& clear,
                            const std::function<void(CommandBuffer&)>& record) {
  Image color(Format::RGBA32_FLOAT, kW, kH), depth(depthFormat, kW, kH);
  CommandBuffer cb;
  cb.beginRendering(RenderTarget::of(&color, &depth), clear);
  record(cb);
  cb.endRendering();
  const Fence fence = device.queue().submit(cb);
  fence.wait();
  StencilFrame f;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) f.color.push_back(color.readColor(x, y));
  f.depth = depth.readFloats();
  if (hasStencil(depthFormat)) f.stencil = depth.readStencils();
  f.drawStats = fence.drawStatistics();
  return f;
}

ClearValues clearAll(float depth = 1.0f, std::uint32_t stencil = 0) {
  ClearValues c;
  c.color[0] = vec4{0, 0, 0, 0};
  c.depth = depth;
  c.stencil = stencil;
  return c;
}

PipelineState stencilState(const StencilOpState& face, bool dynamicReference = false) {
  PipelineState s = standardState();
  s.stencil.testEnable = true;
  s.stencil.front = s.stencil.back = face;
  s.stencil.dynamicReference = dynamicReference;
  return s;
}

const StencilOp kStencilOps[] = {StencilOp::Keep,           StencilOp::Zero,
                                 StencilOp::Replace,        StencilOp::IncrementAndClamp,
                                 StencilOp::DecrementAndClamp, StencilOp::Invert,
                                 StencilOp::IncrementAndWrap,  StencilOp::DecrementAndWrap};
const CompareOp kCompareOps[] = {CompareOp::Never,   CompareOp::Less,     CompareOp::Equal,
                                 CompareOp::LessOrEqual, CompareOp::Greater, CompareOp::NotEqual,
                                 CompareOp::GreaterOrEqual, CompareOp::Always};

/// VkStencilOp on 8-bit values, written from the Vulkan spec's table.
int stencilOpReference(StencilOp op, int s, int ref) {
  switch (op) {
    case StencilOp::Keep: return s;
    case StencilOp::Zero: return 0;
    case StencilOp::Replace: return ref & 255;
    case StencilOp::IncrementAndClamp: return s == 255 ? 255 : s + 1;
    case StencilOp::DecrementAndClamp: return s == 0 ? 0 : s - 1;
    case StencilOp::Invert: return 255 - s;
    case StencilOp::IncrementAndWrap: return s == 255 ? 0 : s + 1;
    case StencilOp::DecrementAndWrap: return s == 0 ? 255 : s - 1;
  }
  return -1;
}

bool compareReference(CompareOp op, int r, int s) {
  switch (op) {
    case CompareOp::Never: return false;
    case CompareOp::Less: return r < s;
    case CompareOp::Equal: return r == s;
    case CompareOp::LessOrEqual: return r <= s;
    case CompareOp::Greater: return r > s;
    case CompareOp::NotEqual: return r != s;
    case CompareOp::GreaterOrEqual: return r >= s;
    case CompareOp::Always: return true;
  }
  return false;
}

// The grid: 16 columns of stored values x 16 rows of references, 4 x 4 pixels per cell.
constexpr int kCell = 4, kCells = 16;
constexpr int kStored[kCells] = {0, 1, 2, 3, 0x7f, 0x80, 0x81, 0xfe, 0xff, 0x55, 0xaa, 0x0f, 0xf0, 0x10, 0x40, 0xc3};
// References beyond 8 bits check that only the low 8 bits count.
constexpr std::uint32_t kRefs[kCells] = {0,    1,    2,    0x7f, 0x80, 0xfe, 0xff, 0x55,
                                         0xaa, 0x0f, 0xf0, 0x3c, 0x100, 0x1ff, 0x181, 0xc3};

/// Fills column c of the stencil with kStored[c] (REPLACE with a dynamic reference), then
/// draws row r with `op` state and reference kRefs[r]; both draws go through the same
/// dynamic-reference mechanism.
StencilFrame drawGrid(Format format, const PipelineState& opState) {
  Device& device = sharedDevice();
  StencilOpState seed;
  seed.passOp = StencilOp::Replace;
  const Pipeline<IdShader> seedPipeline = device.createPipeline<IdShader>(stencilState(seed, true), IdShader{1.0f});
  const Pipeline<IdShader> opPipeline = device.createPipeline<IdShader>(opState, IdShader{2.0f});
  std::vector<Vertex> columns, rows;
  for (int c = 0; c < kCells; ++c)
    for (const Vertex& v : rect(c * kCell, 0, (c + 1) * kCell, kH, 0.5)) columns.push_back(v);
  for (int r = 0; r < kCells; ++r)
    for (const Vertex& v : rect(0, r * kCell, kW, (r + 1) * kCell, 0.5)) rows.push_back(v);
  const Buffer columnBuffer = Buffer::fromVector(columns), rowBuffer = Buffer::fromVector(rows);
  return runStencilPass(device, format, clearAll(), [&](CommandBuffer& cb) {
    cb.bindPipeline(seedPipeline);
    cb.bindVertexBuffer(0, columnBuffer);
    for (int c = 0; c < kCells; ++c) {
      cb.setStencilReference(StencilFace::FrontAndBack, kStored[c]);
      cb.draw(6, 1, 6 * c);
    }
    cb.bindPipeline(opPipeline);
    cb.bindVertexBuffer(0, rowBuffer);
    for (int r = 0; r < kCells; ++r) {
      cb.setStencilReference(StencilFace::FrontAndBack, kRefs[r]);
      cb.draw(6, 1, 6 * r);
    }
  });
}

enum class Role { Fail, DepthFail, Pass };

TEST(PipelineStencil, EveryOpInEveryRoleMatchesItsDefinition) {
  for (Format format : {Format::D24_UNORM_S8_UINT, Format::D32_FLOAT_S8_UINT})
    for (Role role : {Role::Fail, Role::DepthFail, Role::Pass})
      for (StencilOp op : kStencilOps)
        for (std::uint32_t writeMask : {0xffu, 0x3cu, 0x1a5u}) {
          // The roles not under test get an op that differs from it, so a mixed-up role shows.
          const StencilOp other = op == StencilOp::Invert ? StencilOp::Zero : StencilOp::Invert;
          StencilOpState face;
          face.failOp = role == Role::Fail ? op : other;
          face.depthFailOp = role == Role::DepthFail ? op : other;
          face.passOp = role == Role::Pass ? op : other;
          face.compareOp = role == Role::Fail ? CompareOp::Never : CompareOp::Always;
          face.writeMask = writeMask;
          PipelineState state = stencilState(face, true);
          state.depth = {true, true, role == Role::DepthFail ? CompareOp::Never : CompareOp::Always};
          const StencilFrame f = drawGrid(format, state);
          int wrong = 0;
          for (int y = 0; y < kH; ++y)
            for (int x = 0; x < kW; ++x) {
              const int s = kStored[x / kCell];
              const int ref = static_cast<int>(kRefs[y / kCell]);
              const int result = stencilOpReference(op, s, ref);
              const int mask = static_cast<int>(writeMask & 255);
              const int want = (s & ~mask) | (result & mask);
              const float wantTag = role == Role::Pass ? 2.0f : 1.0f;
              if (f.stencilAt(x, y) != want || f.at(x, y).y != wantTag)
                if (++wrong <= 3)
                  ADD_FAILURE() << formatName(format) << " role " << int(role) << " op " << int(op) << " mask "
                                << writeMask << ": stored " << s << " ref " << ref << " got " << int(f.stencilAt(x, y))
                                << " want " << want << ", tag " << f.at(x, y).y << " want " << wantTag;
            }
        }
}

TEST(PipelineStencil, EveryCompareOpWithReadMasksMatchesItsDefinition) {
  for (CompareOp op : kCompareOps)
    for (std::uint32_t compareMask : {0xffu, 0x0fu, 0xf0u, 0x13cu}) {
      StencilOpState face;
      face.compareOp = op;
      face.compareMask = compareMask;
      face.passOp = StencilOp::Keep;
      face.failOp = StencilOp::Invert;
      const StencilFrame f = drawGrid(Format::D24_UNORM_S8_UINT, stencilState(face, true));
      int wrong = 0;
      std::uint64_t passes = 0;
      for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x) {
          const int s = kStored[x / kCell], ref = static_cast<int>(kRefs[y / kCell]);
          const int m = static_cast<int>(compareMask & 255);
          const bool pass = compareReference(op, ref & m, s & m);
          passes += pass;
          const int want = pass ? s : 255 - s;
          if (f.stencilAt(x, y) != want || f.at(x, y).y != (pass ? 2.0f : 1.0f))
            if (++wrong <= 3)
              ADD_FAILURE() << "op " << int(op) << " mask " << compareMask << ": stored " << s << " ref " << ref
                            << " got " << int(f.stencilAt(x, y)) << " want " << want;
        }
      // Statistics count the fragments that passed every test.
      std::uint64_t counted = 0;
      for (int r = 0; r < kCells; ++r) counted += f.drawStats[kCells + r].depthTestPasses;
      EXPECT_EQ(counted, passes) << "op " << int(op);
    }
}

TEST(PipelineStencil, FrontAndBackFacesUseTheirOwnStateAndLinesAndPointsAreFront) {
  // Front REPLACE with reference 5, back INVERT (static references).
  StencilOpState front, back;
  front.passOp = StencilOp::Replace;
  back.passOp = StencilOp::Invert;
  front.reference = 5;
  back.reference = 9;
  PipelineState tri = standardState();
  tri.stencil.testEnable = true;
  tri.stencil.front = front;
  tri.stencil.back = back;
  PipelineState lines = tri, points = tri;
  lines.topology = Topology::LineList;
  points.topology = Topology::PointList;
  Device& device = sharedDevice();
  const Pipeline<IdShader> pt = device.createPipeline<IdShader>(tri), pl = device.createPipeline<IdShader>(lines),
                           pp = device.createPipeline<IdShader>(points);
  std::vector<Vertex> v = rect(4, 4, 20, 20, 0.5, true);
  for (const Vertex& q : rect(24, 4, 40, 20, 0.5, false)) v.push_back(q);
  // A horizontal line through row 30 from x = 4 to 40 and a point at pixel (50, 50).
  v.push_back({windowToClip(4.0, 30.5, kW, kH), {}});
  v.push_back({windowToClip(40.0, 30.5, kW, kH), {}});
  v.push_back({windowToClip(50.5, 50.5, kW, kH), {}});
  const Buffer vb = Buffer::fromVector(v);
  const StencilFrame f = runStencilPass(device, Format::D24_UNORM_S8_UINT, clearAll(), [&](CommandBuffer& cb) {
    cb.bindVertexBuffer(0, vb);
    cb.bindPipeline(pt);
    cb.draw(12);
    cb.bindPipeline(pl);
    cb.draw(2, 1, 12);
    cb.bindPipeline(pp);
    cb.draw(1, 1, 14);
  });
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      int want = 0;
      if (x >= 4 && x < 20 && y >= 4 && y < 20) want = 5;
      if (x >= 24 && x < 40 && y >= 4 && y < 20) want = 255;
      if (y == 30 && x >= 4 && x < 40) want = 5;
      if (x == 50 && y == 50) want = 5;
      ASSERT_EQ(f.stencilAt(x, y), want) << x << "," << y;
    }
}

TEST(PipelineStencil, DynamicReferencesPerFaceAndStaticPipelinesKeepTheirOwn) {
  StencilOpState face;
  face.passOp = StencilOp::Replace;
  face.reference = 77;
  Device& device = sharedDevice();
  const Pipeline<IdShader> dynamicPipeline = device.createPipeline<IdShader>(stencilState(face, true));
  const Pipeline<IdShader> staticPipeline = device.createPipeline<IdShader>(stencilState(face, false));
  std::vector<Vertex> v = rect(0, 0, 16, 16, 0.5, true);
  for (const Vertex& q : rect(16, 0, 32, 16, 0.5, false)) v.push_back(q);
  for (const Vertex& q : rect(32, 0, 48, 16, 0.5, true)) v.push_back(q);
  const Buffer vb = Buffer::fromVector(v);
  const StencilFrame f = runStencilPass(device, Format::D32_FLOAT_S8_UINT, clearAll(), [&](CommandBuffer& cb) {
    cb.bindVertexBuffer(0, vb);
    cb.setStencilReference(StencilFace::Front, 20);
    cb.setStencilReference(StencilFace::Back, 30);
    cb.bindPipeline(dynamicPipeline);
    cb.draw(12);
    cb.bindPipeline(staticPipeline);  // ignores the dynamic references
    cb.draw(6, 1, 12);
  });
  EXPECT_EQ(f.stencilAt(8, 8), 20);
  EXPECT_EQ(f.stencilAt(24, 8), 30);
  EXPECT_EQ(f.stencilAt(40, 8), 77);
  EXPECT_EQ(f.stencilAt(56, 8), 0);
}

// --- shadow volumes ------------------------------------------------------------------------

/// An axis-aligned box in window space: pixels [x0, x1) x [y0, y1), NDC depth [zNear, zFar].
struct Box {
  int x0, y0, x1, y1;
  double zNear, zFar;
};

/// The 12 triangles of a box's surface with outward faces counter-clockwise as seen from
/// outside. With the orthographic mapping (w = 1) the side faces are edge-on and produce no
/// fragments; the near cap is front-facing, the far cap back-facing.
std::vector<Vertex> boxTriangles(const Box& b) {
  const auto p = [&](int x, int y, double z) { return Vertex{windowToClip(x, y, kW, kH, z), {}}; };
  const int xs[2] = {b.x0, b.x1}, ys[2] = {b.y0, b.y1};
  const double zs[2] = {b.zNear, b.zFar};
  const auto corner = [&](int i, int j, int k) { return p(xs[i], ys[j], zs[k]); };
  std::vector<Vertex> v;
  const auto quad = [&](Vertex a, Vertex b2, Vertex c, Vertex d) {
    for (const Vertex& q : {a, b2, c, a, c, d}) v.push_back(q);
  };
  // Near cap (k = 0), front-facing: counter-clockwise on screen.
  quad(corner(0, 0, 0), corner(0, 1, 0), corner(1, 1, 0), corner(1, 0, 0));
  // Far cap, back-facing.
  quad(corner(0, 0, 1), corner(1, 0, 1), corner(1, 1, 1), corner(0, 1, 1));
  // Sides (edge-on).
  quad(corner(0, 0, 0), corner(0, 0, 1), corner(0, 1, 1), corner(0, 1, 0));
  quad(corner(1, 0, 0), corner(1, 1, 0), corner(1, 1, 1), corner(1, 0, 1));
  quad(corner(0, 0, 0), corner(1, 0, 0), corner(1, 0, 1), corner(0, 0, 1));
  quad(corner(0, 1, 0), corner(0, 1, 1), corner(1, 1, 1), corner(1, 1, 0));
  return v;
}

/// The scene: a floor at depth 0.75 everywhere and a raised block at 0.35.
constexpr Box kBlock{12, 30, 44, 56, 0.35, 0.35};
double sceneDepth(int x, int y) {
  return x >= kBlock.x0 && x < kBlock.x1 && y >= kBlock.y0 && y < kBlock.y1 ? 0.35 : 0.75;
}
std::vector<Vertex> sceneTriangles() {
  std::vector<Vertex> v = rect(0, 0, kW, kH, 0.75);
  for (const Vertex& q : rect(kBlock.x0, kBlock.y0, kBlock.x1, kBlock.y1, 0.35)) v.push_back(q);
  return v;
}

// Three volumes: one around the floor's depth, one overlapping it (so counts reach 2), and
// one around the block's depth only; a fourth in front of everything shadows nothing.
const Box kVolumes[] = {{4, 4, 36, 40, 0.5, 0.9}, {20, 16, 60, 48, 0.6, 0.8}, {30, 36, 62, 62, 0.2, 0.5},
                        {0, 0, 20, 20, 0.1, 0.3}};

bool inShadow(int x, int y) {
  const double z = sceneDepth(x, y);
  for (const Box& b : kVolumes)
    if (x >= b.x0 && x < b.x1 && y >= b.y0 && y < b.y1 && b.zNear < z && z < b.zFar) return true;
  return false;
}

/// The ambient pass (tag 1, depth LessOrEqual, writes), the volumes with two-sided stencil
/// (color writes masked off, no depth writes), then the lit pass (tag 2) with depth Equal and
/// stencil Equal 0: shadowed pixels keep tag 1.
StencilFrame renderShadowScene(Device& device, bool zFail, Format format) {
  PipelineState ambient = standardState();
  ambient.depth = {true, true, CompareOp::LessOrEqual};
  PipelineState volumes = standardState();
  volumes.depth = {true, false, CompareOp::Less};
  volumes.stencil.testEnable = true;
  volumes.colorWriteMask[0] = 0;
  if (zFail) {  // Carmack's reverse: count the faces behind the surface.
    volumes.stencil.back.depthFailOp = StencilOp::IncrementAndWrap;
    volumes.stencil.front.depthFailOp = StencilOp::DecrementAndWrap;
  } else {
    volumes.stencil.front.passOp = StencilOp::IncrementAndWrap;
    volumes.stencil.back.passOp = StencilOp::DecrementAndWrap;
  }
  PipelineState lit = standardState();
  lit.depth = {true, false, CompareOp::Equal};
  lit.stencil.testEnable = true;
  lit.stencil.front.compareOp = CompareOp::Equal;
  lit.stencil.front.reference = 0;
  lit.stencil.back = lit.stencil.front;
  const Pipeline<IdShader> pa = device.createPipeline<IdShader>(ambient, IdShader{1.0f});
  const Pipeline<IdShader> pv = device.createPipeline<IdShader>(volumes, IdShader{3.0f});
  const Pipeline<IdShader> pl = device.createPipeline<IdShader>(lit, IdShader{2.0f});
  const Buffer scene = Buffer::fromVector(sceneTriangles());
  std::vector<Vertex> vol;
  for (const Box& b : kVolumes)
    for (const Vertex& v : boxTriangles(b)) vol.push_back(v);
  const Buffer volumeBuffer = Buffer::fromVector(vol);
  return runStencilPass(device, format, clearAll(), [&](CommandBuffer& cb) {
    cb.bindPipeline(pa);
    cb.bindVertexBuffer(0, scene);
    cb.draw(12);
    cb.bindPipeline(pv);
    cb.bindVertexBuffer(0, volumeBuffer);
    cb.draw(static_cast<std::uint32_t>(vol.size()));
    cb.bindPipeline(pl);
    cb.bindVertexBuffer(0, scene);
    cb.draw(12);
  });
}

TEST(PipelineStencil, ShadowVolumesZPassAndZFailMatchTheInsideVolumeMask) {
  for (bool zFail : {false, true})
    for (Format format : {Format::D24_UNORM_S8_UINT, Format::D32_FLOAT_S8_UINT}) {
      const StencilFrame f = renderShadowScene(sharedDevice(), zFail, format);
      int shadowed = 0, wrong = 0;
      for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x) {
          const bool want = inShadow(x, y);
          shadowed += want;
          const float wantTag = want ? 1.0f : 2.0f;
          if (f.at(x, y).y != wantTag && ++wrong <= 5)
            ADD_FAILURE() << (zFail ? "z-fail " : "z-pass ") << formatName(format) << " pixel " << x << "," << y
                          << " tag " << f.at(x, y).y << " want " << wantTag << " stencil " << int(f.stencilAt(x, y));
          // The counts are the number of volumes holding the surface point (wrapping never
          // shows here: every volume's caps are both counted or both not).
          int count = 0;
          for (const Box& b : kVolumes)
            count += x >= b.x0 && x < b.x1 && y >= b.y0 && y < b.y1 && b.zNear < sceneDepth(x, y) &&
                     sceneDepth(x, y) < b.zFar;
          if (f.stencilAt(x, y) != count && ++wrong <= 5)
            ADD_FAILURE() << "stencil at " << x << "," << y << " is " << int(f.stencilAt(x, y)) << ", want " << count;
        }
      EXPECT_GT(shadowed, 500);  // the scene does shadow something
      EXPECT_LT(shadowed, kW * kH - 500);
    }
}

// --- outline ---------------------------------------------------------------------------------

TEST(PipelineStencil, OutlineIsTheEnlargedCopyMinusTheObject) {
  // A triangle, and a copy scaled by 1.4 about its centroid: the outline pass (NOT_EQUAL 1)
  // must color exactly the pixels the copy covers and the object does not.
  const WindowTriangle object{{dvec2{20.25, 14.5}, dvec2{18.0, 48.75}, dvec2{47.5, 36.0}}};
  dvec2 centroid{0.0, 0.0};
  for (const dvec2& p : object.v) centroid = centroid + p * (1.0 / 3.0);
  WindowTriangle big = object;
  for (dvec2& p : big.v) p = centroid + (p - centroid) * 1.4;
  StencilOpState mark;
  mark.passOp = StencilOp::Replace;
  mark.reference = 1;
  StencilOpState outline;
  outline.compareOp = CompareOp::NotEqual;
  outline.reference = 1;
  Device& device = sharedDevice();
  const Pipeline<IdShader> pm = device.createPipeline<IdShader>(stencilState(mark), IdShader{1.0f});
  const Pipeline<IdShader> po = device.createPipeline<IdShader>(stencilState(outline), IdShader{2.0f});
  const Buffer vo = Buffer::fromVector(toVertices(std::span(&object, 1), kW, kH));
  const Buffer vbig = Buffer::fromVector(toVertices(std::span(&big, 1), kW, kH));
  const StencilFrame f = runStencilPass(device, Format::D24_UNORM_S8_UINT, clearAll(), [&](CommandBuffer& cb) {
    cb.bindPipeline(pm);
    cb.bindVertexBuffer(0, vo);
    cb.draw(3);
    cb.bindPipeline(po);
    cb.bindVertexBuffer(0, vbig);
    cb.draw(3);
  });
  const std::vector<std::uint8_t> inObject = referenceCoverage(object, kW, kH), inBig = referenceCoverage(big, kW, kH);
  std::vector<std::uint8_t> got(kW * kH), want(kW * kH);
  int ring = 0;
  for (int i = 0; i < kW * kH; ++i) {
    want[i] = inBig[i] && !inObject[i];
    ring += want[i];
    got[i] = f.color[i].y == 2.0f;
  }
  EXPECT_EQ(got, want) << describeMaskDifference(got, want, kW);
  EXPECT_GT(ring, 100);
  for (int i = 0; i < kW * kH; ++i) ASSERT_EQ(f.stencil[i], inObject[i]) << i;
}

// --- early and late tests --------------------------------------------------------------------

/// Discards the fragments left of x = 32 (so the tests run after shading).
struct DiscardLeftShader {
  template <class F> struct Varyings {};
  static constexpr bool mayDiscard = true;
  Varyings<float> vertex(const VertexInput& in, vec4& clip) const {
    clip = in.attribute(0);
    return {};
  }
  template <class F> void fragment(const FragmentInput<F, Varyings<F>>& in, FragmentOutput<F>& out) const {
    out.color[0] = {F(1.0f), F(1.0f), F(1.0f), F(1.0f)};
    out.discard(in.fragCoord.x < 32.0f);
  }
};

TEST(PipelineStencil, DiscardedFragmentsUpdateNoStencilAndEarlyTestsSkipShading) {
  StencilOpState replace;
  replace.passOp = StencilOp::Replace;
  replace.reference = 7;
  Device& device = sharedDevice();
  // Late: a discarding shader; only the right half gets 7.
  const Pipeline<DiscardLeftShader> late = device.createPipeline<DiscardLeftShader>(stencilState(replace));
  // Early: draw again with EQUAL 7 and INCREMENT: only the right half is shaded at all.
  StencilOpState equal;
  equal.compareOp = CompareOp::Equal;
  equal.reference = 7;
  equal.passOp = StencilOp::IncrementAndClamp;
  const Pipeline<IdShader> early = device.createPipeline<IdShader>(stencilState(equal), IdShader{2.0f});
  const Buffer vb = Buffer::fromVector(rect(0, 0, kW, kH, 0.5));
  const StencilFrame f = runStencilPass(device, Format::D24_UNORM_S8_UINT, clearAll(), [&](CommandBuffer& cb) {
    cb.bindVertexBuffer(0, vb);
    cb.bindPipeline(late);
    cb.draw(6);
    cb.bindPipeline(early);
    cb.draw(6);
  });
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) ASSERT_EQ(f.stencilAt(x, y), x < 32 ? 0 : 8) << x << "," << y;
  EXPECT_EQ(f.drawStats[0].fragmentsShaded, std::uint64_t(kW * kH));
  EXPECT_EQ(f.drawStats[0].depthTestPasses, std::uint64_t(kW * kH / 2));
  EXPECT_EQ(f.drawStats[1].fragmentsShaded, std::uint64_t(kW * kH / 2));
}

TEST(PipelineStencil, StencilOnFormatsWithoutStencilPassesAndWritesNothing) {
  // Vulkan: without a stencil aspect the stencil test does not modify coverage.
  StencilOpState never;
  never.compareOp = CompareOp::Never;
  never.failOp = StencilOp::Invert;
  for (Format format : {Format::D32_FLOAT, Format::D16_UNORM}) {
    const Frame f = drawVertices(sharedDevice(), TargetSpec::sized(kW, kH, format), stencilState(never), IdShader{1.0f},
                                 rect(8, 8, 24, 24, 0.5));
    EXPECT_EQ(f.countNot(vec4{0, 0, 0, 0}), 16 * 16) << formatName(format);
  }
}

// --- determinism ------------------------------------------------------------------------------

TEST(PipelineStencil, OneAndManyThreadsAreBitIdentical) {
  // The shadow scene plus many overlapping random triangles that increment and wrap: the
  // stencil counts depend on every fragment, so any reordering or lost update shows.
  DeviceOptions one, many;
  one.threads = 1;
  many.threads = 4;
  one.tileSize = many.tileSize = 16;
  Device d1(one), dn(many);
  for (bool zFail : {false, true}) {
    const StencilFrame a = renderShadowScene(d1, zFail, Format::D24_UNORM_S8_UINT);
    const StencilFrame b = renderShadowScene(dn, zFail, Format::D24_UNORM_S8_UINT);
    EXPECT_EQ(a.stencil, b.stencil);
    EXPECT_EQ(a.depth, b.depth);
  }
  Rng rng(7);
  std::vector<WindowTriangle> tris;
  for (int i = 0; i < 300; ++i)
    tris.push_back({{randomGridPoint(rng, -8, 72), randomGridPoint(rng, -8, 72), randomGridPoint(rng, -8, 72)}});
  StencilOpState face;
  face.compareOp = CompareOp::NotEqual;
  face.reference = 3;
  face.passOp = StencilOp::IncrementAndWrap;
  face.failOp = StencilOp::Invert;
  StencilOpState back = face;
  back.passOp = StencilOp::DecrementAndWrap;
  PipelineState state = stencilState(face);
  state.stencil.back = back;
  const auto render = [&](Device& device) {
    const Pipeline<IdShader> p = device.createPipeline<IdShader>(state);
    const Buffer vb = Buffer::fromVector(toVertices(tris, kW, kH));
    return runStencilPass(device, Format::D32_FLOAT_S8_UINT, clearAll(), [&](CommandBuffer& cb) {
      cb.bindPipeline(p);
      cb.bindVertexBuffer(0, vb);
      cb.draw(static_cast<std::uint32_t>(3 * tris.size()));
    });
  };
  const StencilFrame a = render(d1), b = render(dn);
  EXPECT_EQ(a.stencil, b.stencil);
  int distinct[256] = {};
  for (std::uint8_t s : a.stencil) distinct[s] = 1;
  int values = 0;
  for (int v : distinct) values += v;
  EXPECT_GT(values, 4);  // the scene does exercise the ops
}

// --- errors -----------------------------------------------------------------------------------

TEST(PipelineStencil, InvalidStateIsRejected) {
  Device& device = sharedDevice();
  const auto rejects = [&](const PipelineState& s) {
    EXPECT_THROW(device.createPipeline<IdShader>(s), ApiError);
  };
  PipelineState s = standardState();
  s.stencil.front.failOp = static_cast<StencilOp>(8);
  rejects(s);
  s = standardState();
  s.stencil.back.depthFailOp = static_cast<StencilOp>(200);
  rejects(s);
  s = standardState();
  s.stencil.back.compareOp = static_cast<CompareOp>(8);
  rejects(s);
  s = standardState();
  s.depth.compareOp = static_cast<CompareOp>(9);
  rejects(s);

  CommandBuffer cb;
  EXPECT_THROW(cb.setStencilReference(static_cast<StencilFace>(0), 1), ApiError);
  EXPECT_THROW(cb.setStencilReference(static_cast<StencilFace>(4), 1), ApiError);

  // A dynamic reference must be set (for both faces) before a draw uses it.
  StencilOpState face;
  const Pipeline<IdShader> dynamicPipeline = device.createPipeline<IdShader>(stencilState(face, true));
  Image color(Format::RGBA8_UNORM, 8, 8), depth(Format::D24_UNORM_S8_UINT, 8, 8);
  CommandBuffer draw;
  draw.beginRendering(RenderTarget::of(&color, &depth));
  draw.bindPipeline(dynamicPipeline);
  EXPECT_THROW(draw.draw(3), ApiError);
  draw.setStencilReference(StencilFace::Front, 1);
  EXPECT_THROW(draw.draw(3), ApiError);
  draw.setStencilReference(StencilFace::Back, 1);
  EXPECT_NO_THROW(draw.draw(3));
}

}  // namespace
}  // namespace softgpu::ptest

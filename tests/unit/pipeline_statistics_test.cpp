// Pipeline statistics count input primitives once: a triangle that clipping cuts into
// pieces and culling then discards is one culled primitive, never more than went in.
#include <gtest/gtest.h>

#include "support/pipeline_test_util.hpp"

namespace softgpu {
namespace {

using namespace ptest;

TEST(PipelineStatistics, ACulledClippedTriangleCountsOnce) {
  // Crosses the near plane (one vertex at z < 0), so clipping makes a quad of two pieces;
  // it is clockwise on screen, so back-face culling discards both.
  PipelineState state = standardState();
  state.cullMode = CullMode::Back;
  const std::vector<Vertex> vertices = {{{-0.5f, 0.5f, -0.5f, 1.0f}}, {{0.5f, 0.5f, 0.5f, 1.0f}}, {{0.0f, -0.5f, 0.5f, 1.0f}}};
  const Frame f = drawVertices(sharedDevice(), TargetSpec::sized(32, 32), state, IdShader{}, vertices);
  const PipelineStatistics s = f.total();
  EXPECT_EQ(s.primitivesIn, 1u);
  EXPECT_EQ(s.primitivesClipped, 1u);
  EXPECT_EQ(s.primitivesCulled, 1u);
  EXPECT_EQ(s.primitivesRasterized, 0u);
  EXPECT_EQ(f.countNot({0.0f, 0.0f, 0.0f, 0.0f}), 0);

  // The same triangle front-facing: both pieces are rasterized, none culled.
  state.cullMode = CullMode::Front;
  const PipelineStatistics kept = drawVertices(sharedDevice(), TargetSpec::sized(32, 32), state, IdShader{}, vertices).total();
  EXPECT_EQ(kept.primitivesCulled, 0u);
  EXPECT_EQ(kept.primitivesRasterized, 2u);
}

}  // namespace
}  // namespace softgpu

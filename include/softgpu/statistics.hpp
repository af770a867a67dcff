// Pipeline statistics counted per draw, in the spirit of GL_ARB_pipeline_statistics_query.
#pragma once

#include <cstdint>

namespace softgpu {

struct PipelineStatistics {
  std::uint64_t verticesIn = 0;                ///< vertices fetched by the input assembler
  std::uint64_t vertexShaderInvocations = 0;   ///< vertices shaded (indexed draws reuse shared ones)
  std::uint64_t primitivesIn = 0;              ///< primitives assembled from the topology
  std::uint64_t primitivesInvalid = 0;         ///< skipped: a NaN or infinite clip position
  std::uint64_t primitivesClipped = 0;         ///< cut by a clip plane (near, far or guard band)
  std::uint64_t primitivesCulled = 0;          ///< input primitives discarded whole: outside the view volume,
                                               ///< back/front-facing, zero area or no pixel (at most primitivesIn)
  std::uint64_t primitivesRasterized = 0;      ///< triangles, lines and points set up for rasterization (a clipped
                                               ///< triangle may become several)
  std::uint64_t fragmentsShaded = 0;           ///< fragment shader invocations (covered pixels shaded)
  std::uint64_t depthTestPasses = 0;           ///< fragments that passed the depth test (all, when it is off)
  std::uint64_t hiZRejectedBlocks = 0;         ///< 8x8 pixel blocks of triangles that Hi-Z showed hidden,
                                               ///< rejected before coverage and shading

  PipelineStatistics& operator+=(const PipelineStatistics& o) {
    verticesIn += o.verticesIn;
    vertexShaderInvocations += o.vertexShaderInvocations;
    primitivesIn += o.primitivesIn;
    primitivesInvalid += o.primitivesInvalid;
    primitivesClipped += o.primitivesClipped;
    primitivesCulled += o.primitivesCulled;
    primitivesRasterized += o.primitivesRasterized;
    fragmentsShaded += o.fragmentsShaded;
    depthTestPasses += o.depthTestPasses;
    hiZRejectedBlocks += o.hiZRejectedBlocks;
    return *this;
  }
};

/// Wall-clock time a submission spent in each half of the pipeline.
struct StageTimings {
  double frontendMs = 0.0;  ///< vertex fetch and shading, clipping, setup, binning (all draws)
  double backendMs = 0.0;   ///< per-tile rasterization, shading, depth and output (all passes)
};

}  // namespace softgpu

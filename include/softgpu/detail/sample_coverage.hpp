// How the multisample fragment kernel reaches one sample plane of a batch: the same quads
// moved down to the plane (sample s of pixel (x, y) is row y + s * height, see Image) with
// the coverage of sample s. depth_stencil_test.hpp and color_output.hpp address texels only
// through a QuadBatch and its LaneLayout, so they run on a plane unchanged and lane-parallel.
#pragma once

#include "softgpu/detail/quad_access.hpp"
#include "softgpu/detail/sample_locations.hpp"
#include "softgpu/pipeline_state.hpp"

namespace softgpu::detail {

struct SamplePlane {
  QuadBatch batch;
  LaneLayout layout;

  /// `rows`: the height of one plane (AttachmentSet::height); `samples`: of the target (a
  /// 1-sample target's coverage is the pixels' own).
  SamplePlane(const QuadBatch& pixels, int sample, int samples, int rows)
      : batch(moved(pixels, sample, samples, rows)), layout(batch) {}

  /// The lanes whose pixel has this sample covered.
  LaneMask covered() const {
    LaneMask m;
    m.copy_from(layout.covered.data(), stdx::element_aligned);
    return m;
  }

 private:
  static QuadBatch moved(const QuadBatch& pixels, int sample, int samples, int rows) {
    QuadBatch b;
    b.count = pixels.count;
    for (int q = 0; q < kQuadsPerBatch; ++q) {
      b.x[q] = pixels.x[q];
      b.y[q] = pixels.y[q] + sample * rows;
      b.coverage[q] = samples > 1 ? pixels.sampleCoverage[sample][q] : pixels.coverage[q];
    }
    return b;
  }
};

/// Whether the pipeline shades once per covered sample rather than once per pixel (Vulkan
/// 28.5 "Sample Shading": at least ceil(minSampleShading * samples) invocations per pixel;
/// softgpu rounds any rate above one invocation up to one per sample).
inline bool shadesPerSample(const MultisampleState& ms, int samples) {
  return ms.sampleShadingEnable && ms.minSampleShading * static_cast<float>(samples) > 1.0f;
}

/// Alpha to coverage (Vulkan 29.4 "Multisample Coverage"): the lanes that keep sample
/// `sample` given alpha, i.e. sample < floor(saturate(alpha) * samples + 0.5). NaN keeps none.
inline LaneMask alphaToCoverageLanes(const Lanes& alpha, int sample, int samples) {
  const Lanes a = select(alpha > 0.0f, min(alpha, Lanes(1.0f)), Lanes(0.0f));
  return floor(a * static_cast<float>(samples) + 0.5f) > static_cast<float>(sample);
}

}  // namespace softgpu::detail

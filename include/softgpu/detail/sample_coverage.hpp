// How the multisample fragment kernel reaches one sample plane of a batch: the same quads
// moved down to the plane (sample s of pixel (x, y) is row y + s * height, see Image) with
// the coverage of sample s. depth_stencil_test.hpp and color_output.hpp address texels only
// through a QuadBatch and its LaneLayout, so they run on a plane unchanged and lane-parallel.
#pragma once

#include <algorithm>
#include <array>
#include <optional>

#include "softgpu/detail/quad_access.hpp"
#include "softgpu/detail/sample_locations.hpp"
#include "softgpu/pipeline_state.hpp"

namespace softgpu::detail {

struct SamplePlane {
  QuadBatch batch;
  LaneLayout layout;

  /// Plane `sample` of the batch; `rows`: the height of one plane (AttachmentSet::height);
  /// `samples`: of the target.
  SamplePlane(const QuadBatch& pixels, int sample, int samples, int rows)
      : batch(moved(pixels, sample, samples, rows)), layout(batch) {}

 private:
  static QuadBatch moved(const QuadBatch& pixels, int sample, int samples, int rows) {
    QuadBatch b;
    b.count = pixels.count;
    for (int q = 0; q < kQuadsPerBatch; ++q) {
      b.x[q] = pixels.x[q];
      b.y[q] = pixels.y[q] + sample * rows;
      b.coverage[q] = q < pixels.count ? sampleCoverage(pixels, q, sample, samples) : 0;
    }
    return b;
  }

 public:
  /// The coverage bits of quad q for one sample (a 1-sample target's are the pixels' own).
  static std::uint8_t sampleCoverage(const QuadBatch& pixels, int q, int sample, int samples) {
    return samples > 1 ? pixels.sampleCoverage[sample][q] : pixels.coverage[q];
  }
};

/// The lanes of the batch whose pixel has sample `sample` covered.
inline LaneMask sampleLanes(const QuadBatch& pixels, int sample, int samples) {
  std::uint64_t bits = 0;
  for (int q = 0; q < std::min(pixels.count, kQuadsPerBatch); ++q)
    bits |= std::uint64_t{SamplePlane::sampleCoverage(pixels, q, sample, samples) & 15u} << (4 * q);
  return laneMaskFromBits(bits);
}

/// The sample planes of one batch, each built on first use.
class SamplePlanes {
 public:
  SamplePlanes(const QuadBatch& pixels, int samples, int rows) : pixels_(pixels), samples_(samples), rows_(rows) {}
  const SamplePlane& operator[](int sample) {
    if (!planes_[sample]) planes_[sample].emplace(pixels_, sample, samples_, rows_);
    return *planes_[sample];
  }

 private:
  const QuadBatch& pixels_;
  int samples_, rows_;
  std::array<std::optional<SamplePlane>, kMaxSamples> planes_{};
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

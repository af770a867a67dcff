// The Vulkan standard sample locations (Vulkan 28.4, table "Standard sample locations"), in
// 1/16 pixel from the pixel's top-left corner: exact in the rasterizer's 1/256 grid (x16).
#pragma once

#include <array>
#include <cstdint>

#include "softgpu/multisample.hpp"

namespace softgpu::detail {

struct SampleOffset16 {
  std::int8_t x, y;
};

struct SampleLocations {
  int count;
  std::array<SampleOffset16, kMaxSamples> at;
};

inline constexpr SampleLocations kLocations1{1, {{{8, 8}}}};
inline constexpr SampleLocations kLocations2{2, {{{12, 12}, {4, 4}}}};
inline constexpr SampleLocations kLocations4{4, {{{6, 2}, {14, 6}, {2, 10}, {10, 14}}}};
inline constexpr SampleLocations kLocations8{
    8, {{{9, 5}, {7, 11}, {13, 9}, {5, 3}, {3, 13}, {1, 7}, {11, 15}, {15, 1}}}};
inline constexpr SampleLocations kLocations16{
    16, {{{9, 9}, {7, 5}, {5, 10}, {12, 7}, {3, 6}, {10, 13}, {13, 11}, {11, 3},
          {6, 14}, {8, 1}, {4, 2}, {2, 12}, {0, 8}, {15, 4}, {14, 15}, {1, 0}}}};

/// The table for a valid sample count (see isValidSampleCount); 1 sample for any other.
constexpr const SampleLocations& standardSampleLocations(int samples) {
  switch (samples) {
    case 2: return kLocations2;
    case 4: return kLocations4;
    case 8: return kLocations8;
    case 16: return kLocations16;
    default: return kLocations1;
  }
}

}  // namespace softgpu::detail

// Mip chain generation with an exact box filter (Texture::generateMipmaps). Each level halves
// each dimension (rounding down, at least 1). For an even source size a destination texel
// averages 2 source texels per dimension; for an odd size n it covers n / floor(n/2) source
// texels, so texels 2i, 2i+1, 2i+2 weigh (m - i)/n, m/n, (i + 1)/n with m = floor(n/2): the
// integral of the box over each source texel, so every source texel counts equally. Filtering
// is done on decoded linear values (sRGB is decoded, filtered, re-encoded).
#include <array>
#include <vector>

#include "softgpu/texture.hpp"

namespace softgpu {

namespace {

struct BoxTaps {
  std::array<int, 3> index{};
  std::array<float, 3> weight{};
  int count = 0;
};

/// The source texels and weights of destination texel i when a dimension goes from n to
/// max(1, n / 2) texels.
BoxTaps boxTaps(int n, int i) {
  BoxTaps t;
  if (n == 1) {
    t.count = 1;
    t.index[0] = 0;
    t.weight[0] = 1.0f;
  } else if (n % 2 == 0) {
    t.count = 2;
    t.index = {2 * i, 2 * i + 1, 0};
    t.weight = {0.5f, 0.5f, 0.0f};
  } else {
    const int m = n / 2;
    const float inv = 1.0f / static_cast<float>(n);
    t.count = 3;
    t.index = {2 * i, 2 * i + 1, 2 * i + 2};
    t.weight = {static_cast<float>(m - i) * inv, static_cast<float>(m) * inv, static_cast<float>(i + 1) * inv};
  }
  return t;
}

std::vector<BoxTaps> tapsFor(int source, int dest) {
  std::vector<BoxTaps> taps(dest);
  for (int i = 0; i < dest; ++i) taps[i] = boxTaps(source, i);
  return taps;
}

}  // namespace

void Texture::generateMipmaps() {
  if (data_.empty()) return;
  std::vector<vec4> source;
  for (int level = 1; level < desc_.levels; ++level) {
    const int sw = width(level - 1), sh = height(level - 1), sd = depth(level - 1);
    const int dw = width(level), dh = height(level), dd = depth(level);
    const std::vector<BoxTaps> tx = tapsFor(sw, dw), ty = tapsFor(sh, dh), tz = tapsFor(sd, dd);
    for (int layer = 0; layer < desc_.layers; ++layer) {
      source.resize(static_cast<std::size_t>(sw) * sh * sd);
      for (int z = 0; z < sd; ++z)
        for (int y = 0; y < sh; ++y)
          for (int x = 0; x < sw; ++x)
            source[(static_cast<std::size_t>(z) * sh + y) * sw + x] =
                decodeColor(desc_.format, texelPointer(level - 1, layer * sd + z, x, y));
      for (int z = 0; z < dd; ++z)
        for (int y = 0; y < dh; ++y)
          for (int x = 0; x < dw; ++x) {
            vec4 sum{0.0f};
            for (int c = 0; c < tz[z].count; ++c)
              for (int b = 0; b < ty[y].count; ++b)
                for (int a = 0; a < tx[x].count; ++a) {
                  const float w = tz[z].weight[c] * ty[y].weight[b] * tx[x].weight[a];
                  const std::size_t i =
                      (static_cast<std::size_t>(tz[z].index[c]) * sh + ty[y].index[b]) * sw + tx[x].index[a];
                  sum += source[i] * w;
                }
            encodeColor(desc_.format, sum, texelPointer(level, layer * dd + z, x, y));
          }
    }
  }
}

}  // namespace softgpu

// Building an Environment (include/softgpu/render/environment.hpp): radiance function ->
// source cube with a box-filtered mip chain -> prefiltered specular levels (GGX filtered
// importance sampling), SH irradiance and the BRDF table. CPU work in double where sums are
// long; the texels are independent, so splitting rows across threads gives the same result.
#include "softgpu/render/environment.hpp"

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <cstring>
#include <functional>
#include <map>
#include <mutex>
#include <numbers>
#include <string>
#include <thread>
#include <vector>

#include "softgpu/error.hpp"
#include "softgpu/io/image_file.hpp"

namespace softgpu::render {

namespace {

constexpr double kPiD = std::numbers::pi;

/// Unit direction of face coordinates (s, t) in [0, 1]: the inverse of Vulkan's cube face
/// selection table ("Cube Map Face Selection"), faces +X, -X, +Y, -Y, +Z, -Z.
dvec3 faceDirection(int face, double s, double t) {
  const double sc = 2.0 * s - 1.0, tc = 2.0 * t - 1.0;
  dvec3 d;
  switch (face) {
    case 0: d = {1.0, -tc, -sc}; break;
    case 1: d = {-1.0, -tc, sc}; break;
    case 2: d = {sc, 1.0, tc}; break;
    case 3: d = {sc, -1.0, -tc}; break;
    case 4: d = {sc, -tc, 1.0}; break;
    default: d = {-sc, -tc, -1.0}; break;
  }
  return normalize(d);
}

/// The face and (s, t) in [0, 1] a direction selects (the same table, ties to x, then y).
void faceCoordinates(const dvec3& d, int& face, double& s, double& t) {
  const double ax = std::abs(d.x), ay = std::abs(d.y), az = std::abs(d.z);
  double sc, tc, ma;
  if (ax >= ay && ax >= az) {
    face = d.x >= 0.0 ? 0 : 1;
    sc = d.x >= 0.0 ? -d.z : d.z;
    tc = -d.y;
    ma = ax;
  } else if (ay >= az) {
    face = d.y >= 0.0 ? 2 : 3;
    sc = d.x;
    tc = d.y >= 0.0 ? d.z : -d.z;
    ma = ay;
  } else {
    face = d.z >= 0.0 ? 4 : 5;
    sc = d.z >= 0.0 ? d.x : -d.x;
    tc = -d.y;
    ma = az;
  }
  s = 0.5 * (sc / ma + 1.0);
  t = 0.5 * (tc / ma + 1.0);
}

/// One level of a cube: six faces of size x size RGB texels, row-major.
struct CubeLevel {
  int size = 0;
  std::array<std::vector<vec3>, 6> faces;

  explicit CubeLevel(int n) : size(n) {
    for (auto& f : faces) f.assign(static_cast<std::size_t>(n) * n, vec3(0.0f));
  }
  vec3& at(int face, int x, int y) { return faces[face][static_cast<std::size_t>(y) * size + x]; }
  const vec3& at(int face, int x, int y) const { return faces[face][static_cast<std::size_t>(y) * size + x]; }

  /// Bilinear inside the face, clamped at its edges (as the sampler's non-seamless cube).
  dvec3 bilinear(int face, double s, double t) const {
    const double u = s * size - 0.5, v = t * size - 0.5;
    const double fu = std::floor(u), fv = std::floor(v);
    const int x0 = static_cast<int>(fu), y0 = static_cast<int>(fv);
    const double wu = u - fu, wv = v - fv;
    const auto texel = [&](int x, int y) {
      return dvec3(at(face, std::clamp(x, 0, size - 1), std::clamp(y, 0, size - 1)));
    };
    return (texel(x0, y0) * (1.0 - wu) + texel(x0 + 1, y0) * wu) * (1.0 - wv) +
           (texel(x0, y0 + 1) * (1.0 - wu) + texel(x0 + 1, y0 + 1) * wu) * wv;
  }
};

/// A cube with its box-filtered mip chain down to 1 x 1.
struct CubeChain {
  std::vector<CubeLevel> levels;

  dvec3 sample(const dvec3& d, double lod) const {
    int face;
    double s, t;
    faceCoordinates(d, face, s, t);
    lod = std::clamp(lod, 0.0, static_cast<double>(levels.size() - 1));
    const int l0 = static_cast<int>(std::floor(lod));
    const int l1 = std::min(l0 + 1, static_cast<int>(levels.size()) - 1);
    const double w = lod - l0;
    const dvec3 a = levels[l0].bilinear(face, s, t);
    if (w == 0.0 || l1 == l0) return a;
    return a * (1.0 - w) + levels[l1].bilinear(face, s, t) * w;
  }
};

/// Runs job(i) for i in [0, count) on `threads` threads (each i exactly once; any order).
void parallelFor(int count, int threads, const std::function<void(int)>& job) {
  threads = std::clamp(threads, 1, std::max(count, 1));
  if (threads == 1) {
    for (int i = 0; i < count; ++i) job(i);
    return;
  }
  std::atomic<int> next{0};
  std::vector<std::thread> pool;
  pool.reserve(threads - 1);
  const auto work = [&] {
    for (int i = next++; i < count; i = next++) job(i);
  };
  for (int k = 1; k < threads; ++k) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
}

int threadCount(const EnvironmentOptions& o) {
  if (o.threads > 0) return o.threads;
  return std::max(1u, std::thread::hardware_concurrency());
}

using RadianceFunction = std::function<dvec3(const dvec3& direction)>;

/// Level 0 of the source: each texel the mean of k x k samples of the radiance function.
CubeChain buildSourceChain(const RadianceFunction& radiance, int size, int supersample, int threads) {
  CubeChain chain;
  chain.levels.emplace_back(size);
  CubeLevel& base = chain.levels[0];
  parallelFor(6 * size, threads, [&](int job) {
    const int face = job / size, y = job % size;
    for (int x = 0; x < size; ++x) {
      dvec3 sum(0.0);
      for (int j = 0; j < supersample; ++j)
        for (int i = 0; i < supersample; ++i) {
          const double s = (x + (i + 0.5) / supersample) / size, t = (y + (j + 0.5) / supersample) / size;
          sum += radiance(faceDirection(face, s, t));
        }
      base.at(face, x, y) = vec3(sum / static_cast<double>(supersample * supersample));
    }
  });
  for (int n = size / 2; n >= 1; n /= 2) {
    const CubeLevel& above = chain.levels.back();
    CubeLevel level(n);
    for (int face = 0; face < 6; ++face)
      for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x)
          level.at(face, x, y) = (above.at(face, 2 * x, 2 * y) + above.at(face, 2 * x + 1, 2 * y) +
                                  above.at(face, 2 * x, 2 * y + 1) + above.at(face, 2 * x + 1, 2 * y + 1)) *
                                 0.25f;
    chain.levels.push_back(std::move(level));
  }
  return chain;
}

/// Van der Corput radical inverse in base 2: the second Hammersley coordinate.
double radicalInverse(std::uint32_t i) {
  i = (i << 16) | (i >> 16);
  i = ((i & 0x55555555u) << 1) | ((i & 0xAAAAAAAAu) >> 1);
  i = ((i & 0x33333333u) << 2) | ((i & 0xCCCCCCCCu) >> 2);
  i = ((i & 0x0F0F0F0Fu) << 4) | ((i & 0xF0F0F0F0u) >> 4);
  i = ((i & 0x00FF00FFu) << 8) | ((i & 0xFF00FF00u) >> 8);
  return static_cast<double>(i) * 0x1p-32;
}

/// GGX half vector in the frame with normal +z for the Hammersley point (u1, u2): the
/// distribution's cos(theta_h) = sqrt((1 - u1) / (1 + (alpha^2 - 1) u1)), phi = 2 pi u2.
dvec3 sampleGgxHalfVector(double u1, double u2, double alpha) {
  const double a2 = alpha * alpha;
  const double cosTheta = std::sqrt((1.0 - u1) / (1.0 + (a2 - 1.0) * u1));
  const double sinTheta = std::sqrt(std::max(0.0, 1.0 - cosTheta * cosTheta));
  const double phi = 2.0 * kPiD * u2;
  return {sinTheta * std::cos(phi), sinTheta * std::sin(phi), cosTheta};
}

double ggxD(double nDotH, double alpha) {
  const double a2 = alpha * alpha;
  const double d = nDotH * nDotH * (a2 - 1.0) + 1.0;
  return a2 / (kPiD * d * d);
}

/// A prefilter sample in the frame with N = V = R = +z: the light direction, its weight N.L and
/// the source level matched to its solid angle (Colbert & Krivanek 2007, GPU Gems 3 ch. 20:
/// lod = 1/2 log2(Omega_s / Omega_p) + 1, Omega_s = 1 / (N pdf), pdf = D / 4 for N = V).
struct PrefilterSample {
  dvec3 l;
  double weight;
  double lod;
};

std::vector<PrefilterSample> prefilterSamples(double roughness, int count, int sourceSize, int sourceLevels) {
  const double alpha = std::max(roughness * roughness, static_cast<double>(kMinAlpha));
  const double texelSolidAngle = 4.0 * kPiD / (6.0 * sourceSize * sourceSize);
  std::vector<PrefilterSample> samples;
  for (int i = 0; i < count; ++i) {
    const dvec3 h = sampleGgxHalfVector((i + 0.5) / count, radicalInverse(static_cast<std::uint32_t>(i)), alpha);
    const dvec3 l = h * (2.0 * h.z) - dvec3(0.0, 0.0, 1.0);
    if (l.z <= 0.0) continue;
    const double pdf = ggxD(h.z, alpha) / 4.0;
    const double sampleSolidAngle = 1.0 / (count * pdf);
    const double lod = std::clamp(0.5 * std::log2(sampleSolidAngle / texelSolidAngle) + 1.0, 0.0, sourceLevels - 1.0);
    samples.push_back({l, l.z, lod});
  }
  return samples;
}

/// The prefiltered level of `roughness`, `size` texels a side, from the source chain.
CubeLevel prefilterLevel(const CubeChain& source, double roughness, int size, int sampleCount, int threads) {
  const std::vector<PrefilterSample> samples =
      prefilterSamples(roughness, sampleCount, source.levels[0].size, static_cast<int>(source.levels.size()));
  double weightSum = 0.0;
  for (const PrefilterSample& p : samples) weightSum += p.weight;
  CubeLevel level(size);
  parallelFor(6 * size, threads, [&](int job) {
    const int face = job / size, y = job % size;
    for (int x = 0; x < size; ++x) {
      const dvec3 n = faceDirection(face, (x + 0.5) / size, (y + 0.5) / size);
      const dvec3 helper = std::abs(n.z) < 0.999 ? dvec3(0.0, 0.0, 1.0) : dvec3(1.0, 0.0, 0.0);
      const dvec3 tx = normalize(cross(helper, n)), ty = cross(n, tx);
      dvec3 sum(0.0);
      for (const PrefilterSample& p : samples)
        sum += source.sample(tx * p.l.x + ty * p.l.y + n * p.l.z, p.lod) * p.weight;
      level.at(face, x, y) = vec3(sum / weightSum);
    }
  });
  return level;
}

/// Exact solid angle of the part of a cube face from (0, 0) to (x, y) in face coordinates
/// [-1, 1]: atan2(x y, sqrt(x^2 + y^2 + 1)) (the area of the projected rectangle on the sphere).
double cornerArea(double x, double y) { return std::atan2(x * y, std::sqrt(x * x + y * y + 1.0)); }

/// The 9 irradiance coefficients (E / pi) from a cube level, by projecting radiance onto the
/// real SH basis with exact texel solid angles, then convolving with the clamped cosine
/// (A0 = pi, A1 = 2 pi / 3, A2 = pi / 4; Ramamoorthi & Hanrahan 2001).
std::array<vec3, 9> irradianceCoefficients(const CubeLevel& level) {
  const double c0 = 0.5 * std::sqrt(1.0 / kPiD), c1 = std::sqrt(3.0 / (4.0 * kPiD));
  const double c2 = 0.5 * std::sqrt(15.0 / kPiD), c20 = 0.25 * std::sqrt(5.0 / kPiD), c22 = 0.25 * std::sqrt(15.0 / kPiD);
  const std::array<double, 9> norm{c0, c1, c1, c1, c2, c2, c20, c2, c22};
  const std::array<double, 9> band{kPiD, 2.0 * kPiD / 3.0, 2.0 * kPiD / 3.0, 2.0 * kPiD / 3.0, kPiD / 4.0,
                                   kPiD / 4.0, kPiD / 4.0, kPiD / 4.0, kPiD / 4.0};
  std::array<dvec3, 9> projection{};
  const int n = level.size;
  for (int face = 0; face < 6; ++face)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        const double x0 = 2.0 * x / n - 1.0, x1 = 2.0 * (x + 1) / n - 1.0;
        const double y0 = 2.0 * y / n - 1.0, y1 = 2.0 * (y + 1) / n - 1.0;
        const double solidAngle = cornerArea(x1, y1) - cornerArea(x0, y1) - cornerArea(x1, y0) + cornerArea(x0, y0);
        const dvec3 d = faceDirection(face, (x + 0.5) / n, (y + 0.5) / n);
        const std::array<double, 9> b = shBasis(d);
        const dvec3 radiance(level.at(face, x, y));
        for (int i = 0; i < 9; ++i) projection[i] += radiance * (b[i] * norm[i] * solidAngle);
      }
  std::array<vec3, 9> k{};
  for (int i = 0; i < 9; ++i) k[i] = vec3(projection[i] * (band[i] * norm[i] / kPiD));
  return k;
}

/// The height-correlated Smith visibility of Appendix B, in double.
double smithVisibility(double nDotL, double nDotV, double alpha) {
  const double a2 = alpha * alpha;
  return 0.5 / (nDotL * std::sqrt(nDotV * nDotV * (1.0 - a2) + a2) + nDotV * std::sqrt(nDotL * nDotL * (1.0 - a2) + a2));
}

std::shared_ptr<Texture> makeSpecularTexture(const std::vector<CubeLevel>& levels) {
  auto tex = std::make_shared<Texture>(TextureDesc{.type = TextureType::Cube,
                                                   .format = Format::RGBA32_FLOAT,
                                                   .width = levels[0].size,
                                                   .height = levels[0].size,
                                                   .layers = 6,
                                                   .levels = static_cast<int>(levels.size())});
  for (std::size_t l = 0; l < levels.size(); ++l)
    for (int face = 0; face < 6; ++face) {
      const std::vector<vec3>& f = levels[l].faces[face];
      std::vector<float> texels(f.size() * 4);
      for (std::size_t i = 0; i < f.size(); ++i) {
        texels[4 * i] = f[i].x;
        texels[4 * i + 1] = f[i].y;
        texels[4 * i + 2] = f[i].z;
        texels[4 * i + 3] = 1.0f;
      }
      tex->upload(static_cast<int>(l), face, std::as_bytes(std::span(texels)));
    }
  return tex;
}

void validate(const EnvironmentOptions& o) {
  const auto fail = [](const std::string& what) { throw ApiError("EnvironmentOptions: " + what); };
  if (o.specularSize < 8 || o.specularSize > 2048 || !std::has_single_bit(static_cast<unsigned>(o.specularSize)))
    fail("specularSize must be a power of two in [8, 2048], not " + std::to_string(o.specularSize));
  const int maxLevels = std::bit_width(static_cast<unsigned>(o.specularSize));
  if (o.specularLevels < 2 || o.specularLevels > maxLevels)
    fail("specularLevels must lie in [2, " + std::to_string(maxLevels) + "] for specularSize " +
         std::to_string(o.specularSize) + ", not " + std::to_string(o.specularLevels));
  if (o.specularSamples < 1 || o.specularSamples > 65536)
    fail("specularSamples must lie in [1, 65536], not " + std::to_string(o.specularSamples));
  if (o.lutSize < 2 || o.lutSize > 1024) fail("lutSize must lie in [2, 1024], not " + std::to_string(o.lutSize));
  if (o.lutSamples < 1 || o.lutSamples > 65536)
    fail("lutSamples must lie in [1, 65536], not " + std::to_string(o.lutSamples));
  if (o.threads < 0) fail("threads must be >= 0, not " + std::to_string(o.threads));
}

/// Bilinear lookup in an equirectangular image (repeat across the seam, clamp at the poles).
class Equirectangular {
 public:
  explicit Equirectangular(const Image& image) : width_(image.width()), height_(image.height()) {
    texels_.resize(static_cast<std::size_t>(width_) * height_);
    for (int y = 0; y < height_; ++y)
      for (int x = 0; x < width_; ++x) {
        const vec4 c = image.readColor(x, y);
        const auto clean = [](float v) { return std::isfinite(v) && v > 0.0f ? std::min(v, 1e6f) : 0.0f; };
        texels_[static_cast<std::size_t>(y) * width_ + x] = {clean(c.x), clean(c.y), clean(c.z)};
      }
  }
  dvec3 operator()(const dvec3& d) const {
    const double u = 0.5 + std::atan2(d.x, -d.z) / (2.0 * kPiD);
    const double v = std::acos(std::clamp(d.y, -1.0, 1.0)) / kPiD;
    const double fx = u * width_ - 0.5, fy = std::clamp(v * height_ - 0.5, 0.0, height_ - 1.0);
    const double x0f = std::floor(fx), y0f = std::floor(fy);
    const double wx = fx - x0f, wy = fy - y0f;
    const int x0 = static_cast<int>(x0f), y0 = static_cast<int>(y0f);
    const auto texel = [&](int x, int y) {
      x = ((x % width_) + width_) % width_;
      y = std::clamp(y, 0, height_ - 1);
      return dvec3(texels_[static_cast<std::size_t>(y) * width_ + x]);
    };
    return (texel(x0, y0) * (1.0 - wx) + texel(x0 + 1, y0) * wx) * (1.0 - wy) +
           (texel(x0, y0 + 1) * (1.0 - wx) + texel(x0 + 1, y0 + 1) * wx) * wy;
  }
  int width() const { return width_; }

 private:
  int width_, height_;
  std::vector<vec3> texels_;
};

/// The built-in sky (see Environment::defaultSky).
dvec3 proceduralSky(const dvec3& d) {
  static const dvec3 sunDirection = normalize(dvec3(0.45, 0.6, 0.65));
  const dvec3 zenith(0.30, 0.52, 0.95), horizon(1.05, 1.10, 1.15), ground(0.32, 0.29, 0.26);
  dvec3 sky;
  if (d.y >= 0.0) {
    const double t = std::pow(d.y, 0.45);
    sky = horizon * (1.0 - t) + zenith * t;
  } else {
    const double t = std::min(1.0, -d.y * 6.0);  // a short blend below the horizon
    sky = horizon * 0.55 * (1.0 - t) + ground * t;
  }
  const double cosAngle = dot(d, sunDirection);
  if (cosAngle < 0.0 || d.y < -0.05) return sky;  // the glow is negligible beyond 90 degrees
  const double angle = std::acos(std::min(cosAngle, 1.0));
  const dvec3 sunColor(1.0, 0.92, 0.80);
  const double core = angle / 0.035;
  const double sun = 160.0 * std::exp(-core * core) + 1.6 * std::exp(-angle / 0.25);
  return sky + sunColor * sun;
}

}  // namespace

Texture makeBrdfLut(int size, int samples) { return makeBrdfLut(size, samples, 1); }

Texture makeBrdfLut(int size, int samples, int threads) {
  if (size < 2 || size > 1024 || samples < 1 || samples > 65536)
    throw ApiError("makeBrdfLut: size must lie in [2, 1024] and samples in [1, 65536]");
  Texture lut(TextureDesc{.type = TextureType::Tex2D, .format = Format::RGBA32_FLOAT, .width = size, .height = size});
  std::vector<float> texels(static_cast<std::size_t>(size) * size * 4);
  parallelFor(size, std::max(threads, 1), [&](int j) {
    const double roughness = (j + 0.5) / size;
    const double alpha = std::max(roughness * roughness, static_cast<double>(kMinAlpha));
    for (int i = 0; i < size; ++i) {
      const double nDotV = (i + 0.5) / size;
      const dvec3 v(std::sqrt(1.0 - nDotV * nDotV), 0.0, nDotV);
      double a = 0.0, b = 0.0;
      for (int k = 0; k < samples; ++k) {
        const dvec3 h = sampleGgxHalfVector((k + 0.5) / samples, radicalInverse(static_cast<std::uint32_t>(k)), alpha);
        const double vDotH = dot(v, h);
        const dvec3 l = h * (2.0 * vDotH) - v;
        if (l.z <= 0.0 || vDotH <= 0.0) continue;
        // f cos / pdf with f = D nu (F aside), pdf = D (N.H) / (4 V.H): 4 nu (N.L) (V.H) / (N.H).
        const double g = 4.0 * smithVisibility(l.z, nDotV, alpha) * l.z * vDotH / h.z;
        const double w = std::pow(1.0 - vDotH, 5.0);
        a += (1.0 - w) * g;
        b += w * g;
      }
      float* t = &texels[(static_cast<std::size_t>(j) * size + i) * 4];
      t[0] = static_cast<float>(a / samples);
      t[1] = static_cast<float>(b / samples);
      t[2] = 0.0f;
      t[3] = 1.0f;
    }
  });
  lut.upload(0, 0, std::as_bytes(std::span(texels)));
  return lut;
}

namespace {

/// The table depends only on its size and sample count: environments share one per process.
std::shared_ptr<const Texture> sharedBrdfLut(int size, int samples, int threads) {
  static std::mutex mutex;
  static std::map<std::pair<int, int>, std::shared_ptr<const Texture>> cache;
  const std::lock_guard lock(mutex);
  auto& entry = cache[{size, samples}];
  if (!entry) entry = std::make_shared<Texture>(makeBrdfLut(size, samples, threads));
  return entry;
}

}  // namespace

struct EnvironmentBuilder {
  static Environment build(const RadianceFunction& radiance, int supersample, const EnvironmentOptions& options) {
    validate(options);
    const int threads = threadCount(options);
    const CubeChain source = buildSourceChain(radiance, options.specularSize, supersample, threads);
    std::vector<CubeLevel> levels;
    levels.push_back(source.levels[0]);
    for (int l = 1; l < options.specularLevels; ++l) {
      const double roughness = static_cast<double>(l) / (options.specularLevels - 1);
      levels.push_back(prefilterLevel(source, roughness, options.specularSize >> l, options.specularSamples, threads));
    }
    // SH from a level of at most 32 texels a side: enough for 9 smooth terms.
    std::size_t shLevel = 0;
    while (source.levels[shLevel].size > 32) ++shLevel;
    Environment env;
    env.specular_ = makeSpecularTexture(levels);
    env.lut_ = sharedBrdfLut(options.lutSize, options.lutSamples, threads);
    env.sh_ = irradianceCoefficients(source.levels[shLevel]);
    return env;
  }
};

Environment Environment::fromEquirectangular(const Image& image, const EnvironmentOptions& options) {
  validate(options);
  if (image.width() < 2 || image.height() < 1 || image.samples() != 1)
    throw ApiError("Environment: an equirectangular image needs at least 2 x 1 texels and one sample");
  const Equirectangular equirect(image);
  // About one source sample per equirectangular texel at the equator (4 faces span 360 degrees).
  const int supersample = std::clamp((equirect.width() + 4 * options.specularSize - 1) / (4 * options.specularSize), 1, 4);
  return EnvironmentBuilder::build([&](const dvec3& d) { return equirect(d); }, supersample, options);
}

Environment Environment::fromFile(const std::filesystem::path& path, const EnvironmentOptions& options) {
  validate(options);
  const Image image = loadImage(path, {.srgb = true});
  if (image.width() < 2) throw IoError(path, "an environment image needs at least 2 x 1 texels");
  return fromEquirectangular(image, options);
}

Environment Environment::defaultSky(const EnvironmentOptions& options) {
  return EnvironmentBuilder::build(proceduralSky, 2, options);
}

Environment Environment::uniform(const vec3& radiance, const EnvironmentOptions& options) {
  if (!(std::isfinite(radiance.x) && std::isfinite(radiance.y) && std::isfinite(radiance.z)) || radiance.x < 0.0f ||
      radiance.y < 0.0f || radiance.z < 0.0f)
    throw ApiError("Environment::uniform: the radiance must be finite and non-negative");
  const dvec3 r(radiance);
  return EnvironmentBuilder::build([r](const dvec3&) { return r; }, 1, options);
}

ImageBasedLighting Environment::lighting(float intensity, const mat3& toEnvironment) const {
  SamplerState cubeSampler = SamplerState::preset(Filter::Linear, true, 1.0f, AddressMode::ClampToEdge);
  SamplerState lutSampler = SamplerState::preset(Filter::Linear, false, 1.0f, AddressMode::ClampToEdge);
  ImageBasedLighting ibl;
  ibl.specular = SampledTexture(*specular_, Sampler(cubeSampler));
  ibl.brdfLut = SampledTexture(*lut_, Sampler(lutSampler));
  ibl.irradianceSh = sh_;
  ibl.maxLod = static_cast<float>(specular_->levels() - 1);
  ibl.intensity = intensity;
  ibl.toEnvironment = toEnvironment;
  return ibl;
}

}  // namespace softgpu::render

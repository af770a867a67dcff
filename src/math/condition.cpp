// Singular values of a 3x3 matrix by the cyclic Jacobi eigenvalue method on A^T A.
#include "softgpu/math/condition.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace softgpu::detail {
namespace {

using Sym3 = std::array<std::array<double, 3>, 3>;

double offDiagonalSquared(const Sym3& s) { return s[0][1] * s[0][1] + s[0][2] * s[0][2] + s[1][2] * s[1][2]; }

/// One Jacobi rotation in the (p, q) plane that zeroes s[p][q] (Golub and Van Loan,
/// Algorithm 8.5.1, "symmetric Schur"): s <- J^T s J with J = [c s; -s c] in rows/cols p, q.
void annihilate(Sym3& s, int p, int q) {
  if (s[p][q] == 0.0) return;
  const double theta = (s[q][q] - s[p][p]) / (2.0 * s[p][q]);
  // The smaller root of t^2 + 2 theta t - 1 = 0 keeps the rotation angle <= pi/4, which is
  // what makes the sweeps converge; hypot avoids overflow for huge theta.
  const double t = std::copysign(1.0, theta) / (std::fabs(theta) + std::hypot(theta, 1.0));
  const double c = 1.0 / std::hypot(t, 1.0), sn = t * c;
  const double apq = s[p][q];
  s[p][p] -= t * apq;
  s[q][q] += t * apq;
  s[p][q] = s[q][p] = 0.0;
  const int r = 3 - p - q;  // the remaining index
  const double arp = s[r][p], arq = s[r][q];
  s[r][p] = s[p][r] = c * arp - sn * arq;
  s[r][q] = s[q][r] = sn * arp + c * arq;
}

}  // namespace

dvec3 singularValuesDescending(const dmat3& a) {
  Sym3 ata{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) ata[i][j] = dot(a.col[i], a.col[j]);  // (A^T A)_ij = col_i . col_j
  for (const auto& row : ata)
    for (double v : row)
      if (!std::isfinite(v)) return dvec3(std::numeric_limits<double>::quiet_NaN());

  // Jacobi converges quadratically; 3x3 needs a handful of sweeps. The cap is a safety net
  // only: the tolerance is relative, so it is always met in exact-enough arithmetic.
  constexpr int kMaxSweeps = 32;
  const double scale = ata[0][0] + ata[1][1] + ata[2][2];  // trace = sum of eigenvalues >= max
  const double eps = std::numeric_limits<double>::epsilon();
  for (int sweep = 0; sweep < kMaxSweeps && offDiagonalSquared(ata) > (eps * scale) * (eps * scale); ++sweep) {
    annihilate(ata, 0, 1);
    annihilate(ata, 0, 2);
    annihilate(ata, 1, 2);
  }

  std::array<double, 3> eigen{ata[0][0], ata[1][1], ata[2][2]};
  std::sort(eigen.begin(), eigen.end(), [](double x, double y) { return x > y; });
  // Eigenvalues carry an absolute error of a few eps * largest; below that they are noise (and
  // may even come out negative), so they count as zero.
  const double noiseFloor = 16.0 * eps * eigen[0];
  dvec3 sigma;
  for (int i = 0; i < 3; ++i) sigma[i] = eigen[i] > noiseFloor ? std::sqrt(eigen[i]) : 0.0;
  return sigma;
}

}  // namespace softgpu::detail

// Singular values and the 2-norm condition number of the linear (3x3) part of a transform:
// how much a matrix can stretch relative errors, e.g. before trusting inverse() or
// normalMatrix() of a nearly flat scale. Computed in double whatever F is (src/math/condition.cpp).
#pragma once

#include <cmath>
#include <limits>

#include "softgpu/math/mat.hpp"

namespace softgpu {

namespace detail {
/// Singular values of a, largest first (defined in src/math/condition.cpp).
dvec3 singularValuesDescending(const dmat3& a);
}  // namespace detail

/// The singular values of a, sorted descending (x >= y >= z >= 0): the square roots of the
/// eigenvalues of A^T A, found by cyclic Jacobi rotations (Golub and Van Loan, "Matrix
/// Computations", 8.5). Squaring A^T A halves the digits available to the smallest value, so
/// a value below sqrt(16 DBL_EPSILON) ~ 6e-8 times the largest cannot be told from rounding noise
/// and is returned as exactly 0. Non-finite input gives three NaNs.
template <class F> dvec3 singularValues(const mat3T<F>& a) { return detail::singularValuesDescending(dmat3(a)); }

/// The 2-norm condition number sigma_max / sigma_min of a: 1 for rotations and uniform
/// scales, +infinity for a singular matrix, and also above ~1.7e7, where singularValues cannot
/// tell the matrix from a singular one (float data has no correct digit left there anyway).
/// NaN for non-finite input.
template <class F> double conditionNumber(const mat3T<F>& a) {
  const dvec3 s = singularValues(a);
  if (std::isnan(s.z)) return s.z;
  return s.z > 0.0 ? s.x / s.z : std::numeric_limits<double>::infinity();
}

/// conditionNumber of the linear part (upper-left 3x3) of an affine transform; translation
/// does not change how errors grow.
template <class F> double conditionNumber(const mat4T<F>& m) { return conditionNumber(linearPart(m)); }

}  // namespace softgpu

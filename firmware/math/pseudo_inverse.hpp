// Pseudo-inverse of a fixed-size Jacobian with a singularity guard.
//
// For a tall or square J (R >= C, full column rank) J+ = (J^T J)^-1 J^T, for a wide J
// J+ = J^T (J J^T)^-1. Near a singularity, when the smallest singular value sigma_min falls
// below sigma_floor, damping lambda^2 = sigma_floor^2 - sigma_min^2 is added to the Gram
// matrix (damped least squares), so the gain of the inverse stays below 1/sigma_floor instead
// of blowing up; the result reports that it was guarded.
#pragma once

#include "firmware/math/cholesky.hpp"
#include "firmware/math/symmetric_eigen.hpp"
#include "firmware/math/types.hpp"

#include <algorithm>
#include <cmath>

namespace antsm::math {

template <int R, int C>
struct PseudoInverse {
  Mat<double, C, R> inverse = Mat<double, C, R>::Zero();
  double sigma_min = 0.0;  // smallest singular value of J
  bool singular = false;   // sigma_min < sigma_floor: damping was applied
  bool valid = false;      // false only for non-finite input; inverse is then zero
};

template <int R, int C>
PseudoInverse<R, C> pseudo_inverse(const Mat<double, R, C>& j, double sigma_floor) {
  constexpr int kGram = std::min(R, C);
  PseudoInverse<R, C> out;
  if (!j.allFinite()) {
    return out;
  }
  Mat<double, kGram, kGram> gram;
  if constexpr (R >= C) {
    gram = j.transpose() * j;
  } else {
    gram = j * j.transpose();
  }
  const double lambda_min = std::max(0.0, symmetric_eigenvalues<kGram>(gram).values(0));
  out.sigma_min = std::sqrt(lambda_min);
  const double floor2 = sigma_floor * sigma_floor;
  if (lambda_min < floor2) {
    out.singular = true;
    gram.diagonal().array() += floor2 - lambda_min;
  }
  const Cholesky<kGram> chol(gram);
  if (!chol.ok()) {
    // Only reachable with sigma_floor = 0 on an exactly singular J: report it as such.
    out.singular = true;
    return out;
  }
  if constexpr (R >= C) {
    out.inverse = chol.template solve<R>(j.transpose());
  } else {
    out.inverse = chol.template solve<C>(j).transpose();
  }
  out.valid = true;
  return out;
}

}  // namespace antsm::math

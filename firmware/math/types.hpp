// Fixed-size linear-algebra vocabulary of the firmware. Every matrix and vector here has
// compile-time dimensions, so no operation on them can reach the heap.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products

#include <cstdint>

namespace antsm {

template <typename S, int N>
using Vec = Eigen::Matrix<S, N, 1>;

template <typename S, int R, int C>
using Mat = Eigen::Matrix<S, R, C>;

using Vec3 = Vec<double, 3>;
using Vec4 = Vec<double, 4>;
using Vec6 = Vec<double, 6>;
using Vec7 = Vec<double, 7>;
using Mat3 = Mat<double, 3, 3>;
using Mat4 = Mat<double, 4, 4>;

// A quaternion in the thesis's order: xi = [eta, eps1, eps2, eps3]^T (scalar part first).
// Deliberately a plain 4-vector: the thesis adds, subtracts and averages quaternions
// ((4.12), (4.13)), which are not unit quaternions any more.
template <typename S>
using Quat = Vec<S, 4>;
using Quatd = Quat<double>;

// Time on every node is an integer count of nanoseconds from the node's epoch: exact
// sums over millions of periods, and the same arithmetic on host and target.
using TimeNs = std::int64_t;

inline constexpr TimeNs kNsPerSecond = 1'000'000'000;

constexpr double to_seconds(TimeNs t) {
  return static_cast<double>(t) * 1e-9;
}

}  // namespace antsm

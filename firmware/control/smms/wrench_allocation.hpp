// Optimal wrench allocation of Lemma 7.1 for N grasping arms (index 0 the leader):
//   (7.25)  min h^T W h  s.t.  h_O = G h,   W = blockdiag(I_6 / zeta_i),  sum zeta_i = 1
//   (7.26)  h = G^+ h_O + C_lambda [S(Delta) ...] h_O,   Delta = sum zeta_i r_i
// with G of (7.19) (grasp.hpp; r_i = r_i^W) and h_i = [f_i; t_i] the wrench arm i applies to the
// object. Solved in closed form from the KKT conditions, h = W^-1 G^T (G W^-1 G^T)^-1 h_O, whose
// block inverse with K_Delta = [I_3 + sum zeta_i S^T(r_i) S(r_i) - S^T(Delta) S(Delta)]^-1 gives
//   t' = t_O - Delta x f_O     (the object torque about the virtual centre O' = O + Delta)
//   h_i = [zeta_i f_O + zeta_i (S(Delta) - S(r_i)) K_Delta t' ; zeta_i K_Delta t'].
// The torque compensation coefficients lambda_i (sum 1) of (7.26) replace zeta_i in the torque
// part, with Delta_lambda = sum lambda_i r_i, S_lambda_i = S(Delta_lambda) - S(r_i), K_lambda:
//   h_i = [zeta_i f_O + lambda_i S_lambda_i K_lambda t' ; lambda_i K_lambda t'],
// which reproduces h_O exactly for any zeta, lambda (sum lambda_i S_lambda_i = 0 and
// sum lambda_i S(r_i) S_lambda_i = K_lambda^-1 - I) and is the optimum of (7.25) when lambda =
// zeta. Delta x f_O is the additional torque of an unequal force split (tau_Delta of §7.3.2).
// Seed typos corrected: the printed G^+ has +zeta_i S(r_i) K_Delta where -S(r_i) = S^T(r_i)
// belongs (with +S it is no right inverse of (7.19): G G^+ != I for r_i != 0), and its C_lambda
// [S(Delta) K_Delta; S(Delta)] h_O does not conform (6N x 6 times 6 x 3 times R^6); the form
// above is the one whose resultant is h_O. Lemma 7.1 sums zeta_i over i = 1..n: all N grasping
// arms (leader included) carry load, as §7.3's zeta_1 + zeta_2 = 1 for the leader and follower.
// Delta = 0 and zeta_i = 1/N give the equal split G^T (G G^T)^-1 h_O of (7.24), Remark 7.4.
#pragma once

#include "firmware/control/smms/grasp.hpp"
#include "firmware/control/smms/task_motion.hpp"
#include "firmware/math/ldlt.hpp"
#include "firmware/math/skew.hpp"

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>

namespace antsm::control::smms {

template <int N>
struct AllocationConfig {
  PerArm<double, N> zeta{};    // distribution coefficients, > 0, sum 1
  PerArm<double, N> lambda{};  // torque compensation coefficients, >= 0, sum 1

  static AllocationConfig equal() {
    AllocationConfig c;
    c.zeta.fill(1.0 / N);
    c.lambda.fill(1.0 / N);
    return c;
  }
};

template <int N>
struct AllocationOutput {
  PerArm<Vec6, N> wrench = filled<Vec6, N>(Vec6::Zero());  // h_i, world axes, at grasp point i
  Vec3 displacement = Vec3::Zero();                        // Delta = sum zeta_i r_i, m
  Vec3 displacement_lambda = Vec3::Zero();                 // Delta_lambda, m
  Vec3 additional_torque = Vec3::Zero();                   // Delta x f_O, N m
  Vec6 resultant = Vec6::Zero();                           // G h: equals h_O
  StepStatus status = StepStatus::kOk;
};

namespace detail {

// sum c_i S^T(r_i) S(r_i) - S^T(d) S(d) + I with d = sum c_i r_i: the inverse of K_Delta or
// K_lambda; equal to I + sum c_i S^T(r_i - d) S(r_i - d) >= I, so always invertible.
template <int N>
Vec3 weighted_offset(const PerArm<double, N>& c, const PerArm<Vec3, N>& r) {
  Vec3 d = Vec3::Zero();
  for (int i = 0; i < N; ++i) {
    d += c[static_cast<std::size_t>(i)] * r[static_cast<std::size_t>(i)];
  }
  return d;
}

template <int N>
Mat3 allocation_gram(const PerArm<double, N>& c, const PerArm<Vec3, N>& r, const Vec3& d) {
  Mat3 k_inv = Mat3::Identity();
  for (int i = 0; i < N; ++i) {
    const Mat3 s = math::skew<double>(r[static_cast<std::size_t>(i)] - d);
    k_inv += c[static_cast<std::size_t>(i)] * s.transpose() * s;
  }
  return k_inv;
}

template <int N>
bool coefficients_ok(const PerArm<double, N>& c, bool strictly_positive) {
  double sum = 0.0;
  for (const double v : c) {
    if (!std::isfinite(v) || v < 0.0 || (strictly_positive && !(v > 0.0))) {
      return false;
    }
    sum += v;
  }
  return std::abs(sum - 1.0) <= 1e-9;
}

}  // namespace detail

template <int N>
class WrenchAllocation {
 public:
  using Stacked = Vec<double, 6 * N>;

  // nullopt unless every zeta_i > 0, lambda_i >= 0 and each set sums to 1 (within 1e-9).
  static std::optional<WrenchAllocation> create(const AllocationConfig<N>& c) {
    if (!detail::coefficients_ok<N>(c.zeta, true) || !detail::coefficients_ok<N>(c.lambda, false)) {
      return std::nullopt;
    }
    return WrenchAllocation(c);
  }

  // (7.26) for the world offsets r_i^W (world_offsets()) and the object wrench h_O (7.15).
  // Non-finite input: all wrenches zero (no load feedforward), status and counter.
  AllocationOutput<N> allocate(const PerArm<Vec3, N>& r, const Vec6& h_o) {
    AllocationOutput<N> out;
    bool finite = h_o.allFinite();
    for (const Vec3& ri : r) {
      finite = finite && ri.allFinite();
    }
    if (!finite) {
      out.status = StepStatus::kRejectedNonFinite;
      ++rejected_;
      return out;
    }
    out.displacement = detail::weighted_offset<N>(config_.zeta, r);
    out.displacement_lambda = detail::weighted_offset<N>(config_.lambda, r);
    const math::Ldlt<3> k_lambda(
        detail::allocation_gram<N>(config_.lambda, r, out.displacement_lambda));
    const Vec3 f_o = h_o.head<3>();
    out.additional_torque = out.displacement.cross(f_o);
    const Vec3 t_virtual = h_o.tail<3>() - out.additional_torque;  // t' about O'
    const Vec3 k_t = k_lambda.solve(t_virtual);                    // K_lambda t'
    for (int i = 0; i < N; ++i) {
      const auto u = static_cast<std::size_t>(i);
      const Mat3 s_lambda = math::skew<double>(out.displacement_lambda - r[u]);  // S_lambda_i
      out.wrench[u] << config_.zeta[u] * f_o + config_.lambda[u] * s_lambda * k_t,
          config_.lambda[u] * k_t;  // (7.26)
    }
    out.resultant = grasp_matrix<N>(r) * stack(out.wrench);
    return out;
  }

  static Stacked stack(const PerArm<Vec6, N>& h) {
    Stacked s;
    for (int i = 0; i < N; ++i) {
      s.template segment<6>(6 * i) = h[static_cast<std::size_t>(i)];
    }
    return s;
  }

  const AllocationConfig<N>& config() const { return config_; }
  std::uint32_t rejected() const { return rejected_; }

 private:
  explicit WrenchAllocation(const AllocationConfig<N>& c) : config_(c) {}

  AllocationConfig<N> config_;
  std::uint32_t rejected_ = 0;
};

// The internal (squeezing) part of a stacked allocation h: h - h*(G h), with h* the optimum of
// (7.25) for the same zeta (lambda = zeta) and resultant G h. It lies in the null space of G (it
// moves nothing), is zero for the optimal allocation and non-zero for any added squeeze; its
// weighted size h_int^T W h_int is returned in `metric` (N^2, mixing N and N m as (7.25) does).
template <int N>
struct AllocationInternalWrench {
  Vec<double, 6 * N> wrench = Vec<double, 6 * N>::Zero();
  double metric = 0.0;
  bool valid = false;
};

template <int N>
AllocationInternalWrench<N> allocation_internal_wrench(const PerArm<double, N>& zeta,
                                                       const PerArm<Vec3, N>& r,
                                                       const Vec<double, 6 * N>& h) {
  AllocationInternalWrench<N> out;
  AllocationConfig<N> c;
  c.zeta = zeta;
  c.lambda = zeta;
  auto optimal = WrenchAllocation<N>::create(c);
  if (!optimal || !h.allFinite()) {
    return out;
  }
  const Vec6 h_o = grasp_matrix<N>(r) * h;
  const AllocationOutput<N> best = optimal->allocate(r, h_o);
  if (best.status != StepStatus::kOk) {
    return out;
  }
  out.wrench = h - WrenchAllocation<N>::stack(best.wrench);
  for (int i = 0; i < N; ++i) {
    out.metric +=
        out.wrench.template segment<6>(6 * i).squaredNorm() / zeta[static_cast<std::size_t>(i)];
  }
  out.valid = true;
  return out;
}

}  // namespace antsm::control::smms

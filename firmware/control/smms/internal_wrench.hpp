// Internal wrench on the object from the grasp tracking errors (§7.2.2), the point-contact-with-
// friction (PCWF) model of [112]: each end effector is tied to its grasp point by a spring of
// stiffness K_f (N/m, translation) and K_t (N m/rad, rotation), with the displacements, in world
// axes, d_i = [p_i^W - p_i^d,W; e^a(xi_i^W, xi_i^d,W)] (pose_error.hpp).
//   (7.37) as printed: h_int = 1/2 [K_f (sum_{i=0..n} (p_i - p_i^d))^2 ;
//                                   K_t ((eta_0 eps_0 - eta_0^d eps_0^d) - sum_{i>=1} (...))^2]
// The printed form mixes its rows: a common displacement of every grasp (the object simply moves)
// gives a force through the sum, a pure squeeze (d_0 = -d_1) gives none, the torque row takes
// leader-minus-followers instead, and squaring makes N/m m^2 an energy. The consistent form of
// the same spring model: the rigid object settles at the mean displacement d_bar = (1/N) sum d_i
// (equal springs), and the internal (self-cancelling) wrench at contact i is
//   h_int,i = diag(K_f I_3, K_t I_3) (d_i - d_bar),   sum_i h_int,i = 0,
// which for N = 2 is h_int,0 = 1/2 K (d_0 - d_1): the 1/2 and the leader-minus-follower rows of
// (7.37). It is zero for any common motion and grows with a squeeze; that is the form used
// (`wrench`, with `magnitude` its largest component over the contacts); `printed` is kept for
// comparison. The orientation displacement is e^a of (7.9), not the difference of eta eps
// (that differs from it beyond first order and depends on the absolute orientation).
#pragma once

#include "firmware/control/smms/pose_error.hpp"
#include "firmware/control/smms/task_motion.hpp"

#include <array>
#include <cstddef>

namespace antsm::control::smms {

struct ContactStiffness {
  double force_n_per_m = 150.0;     // K_stiff^f (§7.3)
  double torque_nm_per_rad = 10.0;  // K_stiff^t (§7.3)
};

template <int N>
struct InternalWrench {
  PerArm<Vec6, N> wrench = filled<Vec6, N>(Vec6::Zero());  // h_int,i, world axes
  Vec6 magnitude = Vec6::Zero();                           // max_i |h_int,i| per component
  Vec6 printed = Vec6::Zero();  // (7.37) as printed, element-wise squares
  bool valid = false;           // false for a non-finite pose (everything zero then)
};

// actual[i], desired[i]: world poses [p; xi] of end effector i and of its grasp target
// (7.16)-(7.17).
template <int N>
InternalWrench<N> internal_wrench(const ContactStiffness& k, const PerArm<Vec7, N>& actual,
                                  const PerArm<Vec7, N>& desired) {
  InternalWrench<N> out;
  PerArm<Vec6, N> d = filled<Vec6, N>(Vec6::Zero());
  Vec6 mean = Vec6::Zero();
  Vec3 p_sum = Vec3::Zero();
  Vec3 printed_torque = Vec3::Zero();
  for (int i = 0; i < N; ++i) {
    const auto u = static_cast<std::size_t>(i);
    if (!actual[u].allFinite() || !desired[u].allFinite()) {
      return out;
    }
    d[u] = pose_error(actual[u], desired[u]);
    mean += d[u] / static_cast<double>(N);
    p_sum += actual[u].template head<3>() - desired[u].template head<3>();
    const Vec3 x_xi =
        actual[u](3) * actual[u].template tail<3>() - desired[u](3) * desired[u].template tail<3>();
    printed_torque += i == 0 ? x_xi : Vec3(-x_xi);
  }
  Vec6 gain;
  gain << Vec3::Constant(k.force_n_per_m), Vec3::Constant(k.torque_nm_per_rad);
  for (int i = 0; i < N; ++i) {
    const auto u = static_cast<std::size_t>(i);
    out.wrench[u] = gain.cwiseProduct(d[u] - mean);
    out.magnitude = out.magnitude.cwiseMax(out.wrench[u].cwiseAbs());
  }
  out.printed << 0.5 * k.force_n_per_m * p_sum.cwiseProduct(p_sum),
      0.5 * k.torque_nm_per_rad * printed_torque.cwiseProduct(printed_torque);  // (7.37)
  out.valid = true;
  return out;
}

}  // namespace antsm::control::smms

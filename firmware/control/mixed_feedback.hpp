// The feedback signals of §4.2.1 and §5.2.1 for follower i, over its neighbours j (weights
// a_ij) and the leader (weight b_i), in task space of dimension K: 3 (translational p) or 7
// (full pose [p; xi], §4.2.2).
//
//   kNoSelfDelay   (4.3), Case I:   e_p = sum a (x_i(t) - x_j(t - T_ij)),         e_v likewise
//   kExactSelfDelay (4.4), Case II: e_p = sum a (x_i(t - T_ij) - x_j(t - T_ij)),  e_v likewise
//   kMixed    (4.6)-(4.7), Case III: self-delayed position, current velocity:
//             e_p = sum a (x_i(t - T_ij) - x_j(t - T_ij)),  e_v = sum a (x_i_dot(t) - x_j_dot(t -
//             T_ij))
//   kMixedInexact (5.3)-(5.4): as kMixed with the nominal delay T_bar for the self-delay.
// T_ij is each packet's own age (its sender time stamp), so "exact" self-delay is exact even
// under time-varying delays. For the mixed types the self-delayed velocity error is returned
// normalised so that (4.16) holds: e_p_dot = e_v - W e_c_dot, W = sum a_ij + b_i:
//   translational (4.9): e_c_dot = (1/W) sum a (p_i_dot(t) - p_i_dot(t - T_ij));
//   angular (4.12)-(4.14): e_c_dot = (1/W) sum a d/dt{[xi_i(t) - xi_i(t - T_ij)] (x) xi_j*(t -
//   T_ij)}.
// The angular errors follow (4.10)-(4.11): e_p uses the Lemma 3.2 alignment of
// xi_i (x) xi_j*, e_v its time derivative (3.18) written by the product rule
// xi_i_dot (x) xi_j* + xi_i (x) xi_j_dot*. Seed typos corrected here: (4.11) misplaces the
// bracket of (3.18) and names w_i where w_j(t - T) belongs; (4.13) writes xi_i* for xi_i and
// replaces the per-neighbour xi_j* by an unweighted sum (the weighted form above is the one
// for which (4.16) holds; it equals the thesis's average for a single neighbour).
#pragma once

#include "firmware/control/agent_state.hpp"
#include "firmware/control/pose_history.hpp"
#include "firmware/math/quaternion.hpp"

#include <cstdint>

namespace antsm::control {

enum class FeedbackType : std::uint8_t { kNoSelfDelay, kExactSelfDelay, kMixed, kMixedInexact };

template <int K>
struct FeedbackSignals {
  Vec<double, K> e_p = Vec<double, K>::Zero();
  Vec<double, K> e_v = Vec<double, K>::Zero();
  Vec<double, K> e_c_dot = Vec<double, K>::Zero();
  Vec<double, K> neighbour_accel = Vec<double, K>::Zero();  // sum a x_j_ddot + b x_0_ddot
  double weight = 0.0;                                      // W over the senders with data
  // Chapter 5 terms of the compensatory bounds (5.7), (5.12), (5.14):
  double self_rate_change_l1 = 0.0;       // ||x_i_dot(t) - x_i_dot(t - T_bar)||_1
  double neighbour_rate_l1 = 0.0;         // sum a ||x_j_dot||_1 + b ||x_0_dot||_1
  double neighbour_accel_l1 = 0.0;        // sum a ||x_j_ddot_hat||_1 + b ||x_0_ddot||_1
  double acceleration_error_bound = 0.0;  // B_ae (5.12): sum a ||M_j^+||_1 Theta_j Phi_j
  bool history_short = false;             // a self-delay reached past the pose history
};

namespace detail {

struct OwnSamples {
  Vec7 pose_now;
  Vec7 rate_now;
  Vec7 pose_delayed;
  Vec7 rate_delayed;
};

template <int K>
void add_sender(FeedbackSignals<K>& f, FeedbackType type, const NeighbourSample& n,
                const OwnSamples& own, bool is_leader) {
  const double w = n.weight;
  const AgentState& x = n.state;
  const bool self_delay_position = type != FeedbackType::kNoSelfDelay;
  const bool self_delay_velocity = type == FeedbackType::kExactSelfDelay;
  const bool mixed = type == FeedbackType::kMixed || type == FeedbackType::kMixedInexact;
  const Vec7& p_own = self_delay_position ? own.pose_delayed : own.pose_now;
  // The pose paired with the velocity in e_v: delayed for Case II, current otherwise.
  const Vec7& pv_own = self_delay_velocity ? own.pose_delayed : own.pose_now;
  const Vec7& v_own = self_delay_velocity ? own.rate_delayed : own.rate_now;
  f.e_p.template head<3>() += w * (p_own.head<3>() - x.position());
  f.e_v.template head<3>() += w * (v_own.head<3>() - x.velocity());
  if (mixed) {
    f.e_c_dot.template head<3>() += w * (own.rate_now.head<3>() - own.rate_delayed.head<3>());
  }
  f.neighbour_accel.template head<3>() += w * x.acceleration();
  if constexpr (K == 7) {
    const Quatd xj_conj = math::conjugate<double>(x.orientation());
    const Quatd xj_dot_conj = math::conjugate<double>(x.orientation_rate());
    const Quatd e = math::quat_product<double>(Quatd(p_own.tail<4>()), xj_conj);
    f.e_p.template tail<4>() += w * math::alignment_error<double>(e);
    f.e_v.template tail<4>() +=
        w * (math::quat_product<double>(Quatd(v_own.tail<4>()), xj_conj) +
             math::quat_product<double>(Quatd(pv_own.tail<4>()), xj_dot_conj));
    if (mixed) {
      const Quatd d_xi = own.pose_now.tail<4>() - own.pose_delayed.tail<4>();
      const Quatd d_xi_dot = own.rate_now.tail<4>() - own.rate_delayed.tail<4>();
      f.e_c_dot.template tail<4>() += w * (math::quat_product<double>(d_xi_dot, xj_conj) +
                                           math::quat_product<double>(d_xi, xj_dot_conj));
    }
    f.neighbour_accel.template tail<4>() += w * x.orientation_accel();
  }
  const auto rate_k = x.pose_rate.template head<K>();
  const auto accel_k = x.pose_accel.template head<K>();
  f.neighbour_rate_l1 += w * rate_k.template lpNorm<1>();
  f.neighbour_accel_l1 += w * accel_k.template lpNorm<1>();
  if (!is_leader) {
    f.acceleration_error_bound += w * x.inertia_pinv_norm * x.theta_hat * x.regressor;
  }
  f.weight += w;
}

}  // namespace detail

// self: this agent's current pose and rate; history: its recorded past (the current sample
// included); nominal_delay: T_bar for kMixedInexact and for the B_sd term of (5.7).
template <int K, std::size_t Capacity, int N>
FeedbackSignals<K> mixed_feedback(FeedbackType type, TimeNs nominal_delay, const AgentState& self,
                                  const PoseHistory<Capacity>& history,
                                  const FollowerInput<N>& in) {
  static_assert(K == 3 || K == 7, "task space is translational (3) or the full pose (7)");
  FeedbackSignals<K> f;
  detail::OwnSamples own{self.pose, self.pose_rate, self.pose, self.pose_rate};
  Vec7 pose_nominal = self.pose;
  Vec7 rate_nominal = self.pose_rate;
  if (!history.at(in.now - nominal_delay, pose_nominal, rate_nominal)) {
    f.history_short = true;
  }
  const auto visit = [&](const NeighbourSample& n, bool is_leader) {
    if (!n.valid || !(n.weight > 0.0)) {
      return;
    }
    if (type == FeedbackType::kMixedInexact) {
      own.pose_delayed = pose_nominal;
      own.rate_delayed = rate_nominal;
    } else if (type != FeedbackType::kNoSelfDelay) {
      if (!history.at(n.sent, own.pose_delayed, own.rate_delayed)) {
        f.history_short = true;
      }
    }
    detail::add_sender<K>(f, type, n, own, is_leader);
  };
  for (int k = 0; k < in.neighbour_count && k < kMaxNeighbours; ++k) {
    visit(in.neighbours[static_cast<std::size_t>(k)], false);
  }
  visit(in.leader, true);
  if (f.weight > 0.0) {
    f.e_c_dot /= f.weight;
  }
  f.self_rate_change_l1 = (self.pose_rate.head<K>() - rate_nominal.head<K>()).template lpNorm<1>();
  return f;
}

}  // namespace antsm::control

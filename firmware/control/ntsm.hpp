// NTSM synchronisation law of §4.2.2 with the feedback types of §4.2.1 (mixed-type by
// default), in task space of dimension K (7: full pose with unit quaternions, 3: position):
//   sliding surface (4.17):  s = e_p + beta e_v^alpha
//   law (4.18):  u = C x_dot + g + W^-1 M { -e_v^(2-alpha) / (alpha beta)
//                    + (W / (alpha beta)) diag(e_v^(1-alpha)) e_c_dot
//                    + sum_j a_ij x_j_ddot(t - T) + b_i x_0_ddot(t - T) - kappa sgn(s) },
//   tau = J^T u, clipped to the torque limits,
// where W = sum a_ij + b_i, the rational powers follow ntsm_power.hpp (the zero rule of
// (4.18) included) and sgn may be the saturation (4.22). With feedback without self-delay or
// with exact self-delay e_c_dot = 0 and the law reduces to the one for those signals.
// With estimated states (§4.3.4) the law (4.39) adds, inside the braces, the term
//   -W C_bar_x L M^M+ sgn(s)
// for the velocity-estimation error bound L >= ||p_hat_dot - p_dot||_1 and M^M+ >= ||M_x^+||_1
// (C_bar_x the task-space Coriolis matrix of Property 3.8); it is active when
// velocity_error_bound > 0. The neighbour weights are the Omega_j of neighbour_selection.hpp
// when the caller applies a selection to the input.
// Statically sized; no allocation; non-finite inputs command zero torque and are reported.
#pragma once

#include "firmware/control/agent_state.hpp"
#include "firmware/control/joint_pd.hpp"
#include "firmware/control/logistic_gain.hpp"
#include "firmware/control/mixed_feedback.hpp"
#include "firmware/control/pose_history.hpp"
#include "firmware/control/published_state.hpp"
#include "firmware/control/switching.hpp"
#include "firmware/control/task_space_law.hpp"
#include "firmware/control/torque_limit.hpp"
#include "firmware/math/ntsm_power.hpp"
#include "firmware/model/task_space_dynamics.hpp"

#include <utility>

namespace antsm::control {

struct NtsmConfig {
  FeedbackType feedback = FeedbackType::kMixed;
  math::NtsmExponent alpha = *math::NtsmExponent::from_ratio(7, 5);
  double beta = 1.0;
  SwitchingGain kappa{};
  Switching switching{};
  TimeNs nominal_delay = 0;           // T_bar, for FeedbackType::kMixedInexact
  double velocity_error_bound = 0.0;  // L of (4.39), m/s (0: the term is off)
};

template <int K, int N>
struct NtsmOutput {
  Vec<double, N> tau = Vec<double, N>::Zero();
  Vec<double, K> s = Vec<double, K>::Zero();
  Vec<double, K> e_p = Vec<double, K>::Zero();
  Vec<double, K> e_v = Vec<double, K>::Zero();
  double kappa = 0.0;
  StepStatus status = StepStatus::kOk;
  bool singular = false;
  bool history_short = false;
  bool waiting = false;  // no neighbour or leader state received yet: gravity hold only
  AgentState published{};
};

template <model::ArmModel A, int K, std::size_t HistoryCapacity = 1024>
class Ntsm {
 public:
  static constexpr int kDof = A::kDof;
  using JointVector = typename A::JointVector;
  using Output = NtsmOutput<K, kDof>;

  Ntsm(A model, NtsmConfig config) : model_(std::move(model)), config_(config) {}

  Output step(const FollowerInput<kDof>& in) {
    Output out;
    if (!in.q.allFinite() || !in.qd.allFinite()) {
      out.status = StepStatus::kRejectedNonFinite;
      return out;
    }
    if (!started_) {
      started_ = true;
      t0_ = in.now;
    }
    const TaskJacobian<A, K> tj = task_jacobian<A, K>(model_, in.q, in.qd);
    const model::DynamicsTerms<kDof> dyn = model_.dynamics(in.q, in.qd);
    AgentState self;
    self.pose = tj.pose;
    self.pose_rate = tj.pose_rate;
    history_.record(in.now, self.pose, self.pose_rate);
    const FeedbackSignals<K> f =
        mixed_feedback<K>(config_.feedback, config_.nominal_delay, self, history_, in);
    out.history_short = f.history_short;
    out.kappa = config_.kappa.at(to_seconds(in.now - t0_));
    if (!(f.weight > 0.0)) {
      out.waiting = true;
      out.tau = dyn.gravity;
    } else {
      const double ab = config_.alpha.template alpha<double>() * config_.beta;
      const math::NtsmExponent& a = config_.alpha;
      out.e_p = f.e_p;
      out.e_v = f.e_v;
      out.s = f.e_p + config_.beta * a.pow_alpha(f.e_v);  // (4.17)
      Vec<double, K> acc = (-a.pow_two_minus_alpha(f.e_v) / ab +
                            (f.weight / ab) * a.pow_one_minus_alpha(f.e_v).cwiseProduct(f.e_c_dot) +
                            f.neighbour_accel - out.kappa * config_.switching(out.s)) /
                           f.weight;  // (4.18), the braces over W
      if (config_.velocity_error_bound > 0.0) {
        acc -= estimation_error_term(in, dyn, tj, out.s);  // (4.39): W (...) / W
      }
      const JointCommand<kDof> cmd = torque_for_task_acceleration<A, K>(dyn, tj, in.qd, acc);
      out.tau = cmd.tau;
      out.singular = cmd.singular;
    }
    finish(out, dyn, tj, in.qd);
    return out;
  }

  const NtsmConfig& config() const { return config_; }

 private:
  void finish(Output& out, const model::DynamicsTerms<kDof>& dyn, const TaskJacobian<A, K>& tj,
              const JointVector& qd) const {
    if (!out.tau.allFinite()) {
      out.tau.setZero();
      out.status = StepStatus::kRejectedNonFinite;
    } else if (clip_torque<kDof>(out.tau, model_.limits().torque_max)) {
      out.status = StepStatus::kSaturated;
    }
    out.published =
        published_state<A>(dyn, tj.pose, tj.pose_rate, tj.analytic, tj.analytic_dot, qd, out.tau);
  }

  // C_bar_x L M^M+ sgn(s) of (4.39).
  Vec<double, K> estimation_error_term(const FollowerInput<kDof>& in,
                                       const model::DynamicsTerms<kDof>& dyn,
                                       const TaskJacobian<A, K>& tj,
                                       const Vec<double, K>& s) const {
    const auto tsd = model::task_space_dynamics<K, kDof>(dyn.inertia, model_.coriolis(in.q, in.qd),
                                                         dyn.gravity, tj.j, tj.j_dot);
    const double m_pinv = task_inertia_pinv_norm<A, K>(dyn, tj);
    return config_.velocity_error_bound * m_pinv * (tsd.coriolis * config_.switching(s));
  }

  A model_;
  NtsmConfig config_;
  PoseHistory<HistoryCapacity> history_;
  TimeNs t0_ = 0;
  bool started_ = false;
};

}  // namespace antsm::control

// The law core of the sliding-mode laws of chapters 4-7: the start and the end of a step exist
// once here, and each law supplies only its own terms. As in moteus's BldcServoControl<Impl>
// the core is a template over the law (CRTP: the law derives from
// SlidingLawCore<Law, Space, Config, Input, Output>) and calls its hooks statically: no virtual
// call, no heap, every size fixed at compile time. Space is the task space (task_space.hpp for
// chapters 4-6, smms/pose_law.hpp's PoseSpace for chapter 7's twists). Each law keeps its own
// step(), which runs the core: the step's symbol stays the law's.
//
// A step:
//   start  non-finite inputs: zero torque, kRejectedNonFinite, counted in rejected();
//          the time since the first step (kappa(t) of (5.19)-(5.20)) and the period (the
//          Euler step of Theta_hat); kinematics and the nominal dynamics; the own pose into
//          the history; the law's feedback signals; kappa(t); for the adaptive laws Phi (3.29)
//          and M_bar^M+ = ||J M_bar^-1 J^T||_1;
//   hold   while no sender has been heard from (W = 0) the law's hold (gravity by default);
//   law    the law's braces give the task acceleration a of u = C_bar x_dot + g_bar + M_bar a
//          + f, tau = J^T u (task_space_law.hpp); then the law's adaptive law;
//   end    a non-finite torque becomes zero with kRejectedNonFinite, a finite one is clipped to
//          the device limits (kSaturated); the published state (5.8) from the torque acting on
//          the arm, with Theta_hat, Phi and M_bar^M+ for the neighbours' B_ae (5.12).
// The hooks of a law (private; the law befriends the core):
//   Space::Vector braces(const Step&, const Feedback&, Output&): its errors and surface into
//       the output; returns a, the braces of its law (over W where the law has one)
//   void adapt(const Feedback&, const Output&, double dt): the adaptive laws' update of
//       Theta_hat, through integrate_estimate()
// and where the defaults below do not fit: finite_input, feedback (the signals, with W as
// .weight), wrench (the f of u), hold, acting_torque (for (5.8)) and finish (after the
// published state).
#pragma once

#include "firmware/control/adaptive_estimate.hpp"
#include "firmware/control/joint_pd.hpp"
#include "firmware/control/ntsm_terms.hpp"
#include "firmware/control/pose_history.hpp"
#include "firmware/control/sliding_gains.hpp"
#include "firmware/control/sliding_output.hpp"
#include "firmware/control/task_space_law.hpp"
#include "firmware/control/torque_limit.hpp"

#include <concepts>
#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <utility>

namespace antsm::control {

// The feedback of a law with a single sender of weight 1: W = 1 once it has been heard from (a
// local reference always is), 0 before.
struct SingleSender {
  double weight = 1.0;
};

template <typename Impl, typename Space, typename Config, typename In, typename Out,
          std::size_t HistoryCapacity = 0>
class SlidingLawCore {
 public:
  using Input = In;
  using Output = Out;
  using Arm = typename Space::Arm;
  static constexpr int kDof = Arm::kDof;
  using JointVector = typename Arm::JointVector;
  static constexpr bool kAdaptive = std::derived_from<Config, AdaptiveGains>;

  // Public so that the laws inherit it: an inherited constructor keeps its access here.
  // NOLINTNEXTLINE(bugprone-crtp-constructor-accessibility)
  SlidingLawCore(Arm model, const Config& config)
      : model_(std::move(model)), config_(config), estimate_(estimate_of(config)) {}

  const Config& config() const { return config_; }
  double theta_hat() const requires kAdaptive { return estimate_.value(); }
  const PoseHistory<HistoryCapacity>& history() const requires(HistoryCapacity > 0) {
    return history_;
  }
  std::uint32_t rejected() const { return rejected_; }

 protected:
  using Jacobian = typename Space::Jacobian;
  using Dynamics = model::DynamicsTerms<kDof>;

  // What the hooks see of the step.
  struct Step {
    const Input& in;
    const Jacobian& jac;
    const Dynamics& dyn;
    double dt_s;  // since the previous step (0 on the first and for a repeated time)
  };

  const Arm& model() const { return model_; }

  // Chapter 5's law reports, and publishes for its neighbours' B_ae (5.12), the estimate
  // after this step's update (and nothing on a rejected step); chapters 6 and 7 report the
  // estimate this step's law used.
  static constexpr bool reports_updated_estimate() {
    if constexpr (requires { Impl::kReportsUpdatedEstimate; }) {
      return Impl::kReportsUpdatedEstimate;
    } else {
      return false;
    }
  }

  // Forced inline: it is the body of each law's step(), which keeps the law's name in the
  // images (the target checks attribute stack and time to it) and sees the law's terms whole.
  [[gnu::always_inline]] Output run(const Input& in) {
    Output out;
    if constexpr (kAdaptive && !reports_updated_estimate()) {
      out.theta_hat = estimate_.value();
    }
    if (!impl().finite_input(in)) {
      out.status = StepStatus::kRejectedNonFinite;
      ++rejected_;
      return out;
    }
    const Clock clock = tick(in.now);
    const Jacobian jac = Space::jacobian(model_, in.q, in.qd);
    const Dynamics dyn = model_.dynamics(in.q, in.qd);
    if constexpr (HistoryCapacity > 0) {
      Space::record(history_, in.now, jac);
    }
    const Step step{in, jac, dyn, clock.dt_s};
    const auto f = impl().feedback(step, out);
    out.kappa = config_.kappa.at(clock.since_start_s);
    if constexpr (kAdaptive) {
      out.regressor = Space::regressor(jac);
      out.inertia_pinv_norm = Space::inertia_pinv_norm(dyn, jac);
    }
    JointCommand<kDof> cmd;
    if (!(f.weight > 0.0)) {
      if constexpr (requires { out.waiting; }) {
        out.waiting = true;
      }
      cmd = impl().hold(step);
    } else {
      const typename Space::Vector a = impl().braces(step, f, out);
      cmd = Space::torque(dyn, jac, in.qd, a, impl().wrench(in));
      if constexpr (kAdaptive) {
        impl().adapt(f, out, clock.dt_s);
      }
    }
    limit_torque(out, cmd);
    publish(out, step);
    return out;
  }

  // The estimated-uncertainty gain W M_bar^M+ Theta_hat Phi of (5.16), (6.12), (6.18), (7.11),
  // (7.30), (7.35) (W = 1 for a single sender).
  double uncertainty_gain(double weight, const Output& out) const requires kAdaptive {
    return weight * out.inertia_pinv_norm * estimate_.value() * out.regressor;
  }

  // Theta_hat_dot = alpha beta W ||s^T diag(e_dot^(alpha-1))||_1 M_bar^M+ Phi over the period:
  // (5.17), Theorem 6.1, (6.19), (7.12), (7.31), (7.36).
  void integrate_estimate(double weight, const typename Space::Vector& s,
                          const typename Space::Vector& e_dot, const Output& out,
                          double dt) requires kAdaptive {
    estimate_.integrate(adaptation_rate<Space::kDim>(config_.alpha, config_.beta, weight, s, e_dot,
                                                     out.inertia_pinv_norm, out.regressor),
                        dt);
  }

  // Defaults of the optional hooks; the default check of the input is the joint state's.
  static bool finite_input(const Input& in) { return in.q.allFinite() && in.qd.allFinite(); }
  static SingleSender feedback(const Step& /*step*/, Output& /*out*/) { return {}; }
  static NoWrench wrench(const Input& /*in*/) { return {}; }
  static JointCommand<kDof> hold(const Step& step) {
    JointCommand<kDof> c;
    c.tau = step.dyn.gravity;
    return c;
  }
  static JointVector acting_torque(const Step& /*step*/, const JointVector& tau) { return tau; }
  static void finish(const Step& /*step*/, Output& /*out*/) {}

 private:
  struct NoEstimate {
    explicit NoEstimate(const Config& /*config*/) {}
  };
  using Estimate = std::conditional_t<kAdaptive, AdaptiveEstimate, NoEstimate>;
  struct NoHistory {};
  using History =
      std::conditional_t<(HistoryCapacity > 0), PoseHistory<HistoryCapacity>, NoHistory>;

  static Estimate estimate_of(const Config& c) {
    if constexpr (kAdaptive) {
      return AdaptiveEstimate(c.theta0, c.theta_max);
    } else {
      return NoEstimate(c);
    }
  }

  struct Clock {
    double since_start_s = 0.0;
    double dt_s = 0.0;
  };

  Impl& impl() { return static_cast<Impl&>(*this); }

  // The period only matters to the adaptive laws; the others keep no previous time.
  Clock tick(TimeNs now) {
    Clock c;
    if constexpr (kAdaptive) {
      c.dt_s = started_ && now > last_ ? to_seconds(now - last_) : 0.0;
      last_ = now;
    }
    if (!started_) {
      started_ = true;
      t0_ = now;
    }
    c.since_start_s = to_seconds(now - t0_);
    return c;
  }

  void limit_torque(Output& out, const JointCommand<kDof>& cmd) const {
    out.tau = cmd.tau;
    out.singular = cmd.singular;
    if (!out.tau.allFinite()) {
      out.tau.setZero();
      out.status = StepStatus::kRejectedNonFinite;
    } else if (clip_torque<kDof>(out.tau, model_.limits().torque_max)) {
      out.status = StepStatus::kSaturated;
    }
  }

  void publish(Output& out, const Step& step) {
    if constexpr (kAdaptive && reports_updated_estimate()) {
      out.theta_hat = estimate_.value();
    }
    out.published =
        Space::publish(step.dyn, step.jac, step.in.qd, impl().acting_torque(step, out.tau));
    if constexpr (kAdaptive && requires { out.published.theta_hat; }) {
      out.published.theta_hat = out.theta_hat;
      out.published.regressor = out.regressor;
      out.published.inertia_pinv_norm = out.inertia_pinv_norm;
    }
    impl().finish(step, out);
  }

  Arm model_;
  Config config_;
  [[no_unique_address]] Estimate estimate_;
  [[no_unique_address]] History history_;
  TimeNs t0_ = 0;
  TimeNs last_ = 0;
  std::uint32_t rejected_ = 0;
  bool started_ = false;
};

}  // namespace antsm::control

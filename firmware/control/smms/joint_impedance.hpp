// Target impedance of the master in joint space (§7.2.1), after Hogan:
//   (7.3)  q_r_dot = q_d_dot + M_r (q_d - q_r) + C_r J^T(q_r) (h_h - h_hat_0)
// with q_d the desired joint trajectory, h_h the human wrench and h_hat_0 the leader's
// environmental wrench predicted by (7.7) (wrench_estimation.hpp); J the 6 x m geometric
// Jacobian at q_r. The reference of the master law follows by forward kinematics:
//   x_r = FK(q_r),  x_r_dot = J(q_r) q_r_dot,  x_r_ddot = J q_r_ddot + J_dot q_r_dot,
//   q_r_ddot = q_d_ddot + M_r (q_d_dot - q_r_dot) + C_r J_dot^T (h_h - h_hat_0)
// (the derivative of (7.3) with the wrenches held over the period: their rates are not known).
// Seed typo corrected: (7.3) prints the rate h_dot_0 where the text and Fig. 7.1 use the
// estimate h_hat_0 (as (6.9)). M_r (1/s) and C_r (rad/(N m s)) are m x m gains here (Remark 7.1,
// 3 x 3): (7.3) is first order, so M_r is a convergence rate, not an inertia; M_r must be
// symmetric positive definite (q_r -> q_d when the wrenches balance).
// Integration: RK4 over the time since the last call with the previous inputs held, q_d
// advanced linearly by q_d_dot. Non-finite inputs are rejected (status, counter): the reference
// keeps integrating with the last finite inputs.
#pragma once

#include "firmware/control/joint_pd.hpp"
#include "firmware/control/smms/task_motion.hpp"
#include "firmware/math/ldlt.hpp"
#include "firmware/math/rk4.hpp"
#include "firmware/model/arm_model.hpp"

#include <cmath>
#include <cstdint>
#include <optional>
#include <utility>

namespace antsm::control::smms {

template <int N>
struct JointImpedanceConfig {
  Mat<double, N, N> rate_gain = Mat<double, N, N>::Identity();   // M_r, 1/s (§7.3: diag 15 15 21)
  Mat<double, N, N> admittance = Mat<double, N, N>::Identity();  // C_r (§7.3: I)
};

template <int N>
struct JointImpedanceInput {
  TimeNs now = 0;
  Vec<double, N> q_d = Vec<double, N>::Zero();
  Vec<double, N> qd_d = Vec<double, N>::Zero();
  Vec<double, N> qdd_d = Vec<double, N>::Zero();
  Vec6 h_h = Vec6::Zero();    // human wrench [N; N m], master base axes
  Vec6 h_hat = Vec6::Zero();  // predicted leader wrench (7.7)
};

template <int N>
struct JointImpedanceOutput {
  Vec<double, N> q_r = Vec<double, N>::Zero();
  Vec<double, N> qd_r = Vec<double, N>::Zero();
  TaskMotion reference{};  // x_r, x_r_dot, x_r_ddot
  StepStatus status = StepStatus::kOk;
};

template <model::ArmModel A>
class JointImpedance {
 public:
  static constexpr int kDof = A::kDof;
  using Vector = Vec<double, kDof>;
  using Config = JointImpedanceConfig<kDof>;
  using Input = JointImpedanceInput<kDof>;
  using Output = JointImpedanceOutput<kDof>;
  static constexpr int kMaxSubsteps = 1000;
  static constexpr TimeNs kMaxSubstep = 1'000'000;

  // nullopt unless M_r is symmetric positive definite, C_r and q_r(0) finite.
  static std::optional<JointImpedance> create(A arm, const Config& c, const Vector& q_r0) {
    const bool symmetric = (c.rate_gain - c.rate_gain.transpose()).cwiseAbs().maxCoeff() <=
                           1e-12 * c.rate_gain.cwiseAbs().maxCoeff();
    if (!math::Ldlt<kDof>(c.rate_gain).ok() || !symmetric || !c.admittance.allFinite() ||
        !q_r0.allFinite()) {
      return std::nullopt;
    }
    return JointImpedance(std::move(arm), c, q_r0);
  }

  Output step(const Input& in) {
    Output out;
    if (started_ && in.now > last_) {
      integrate(to_seconds(in.now - last_));
    }
    if (!started_ || in.now > last_) {
      started_ = true;
      last_ = in.now;
    }
    if (in.q_d.allFinite() && in.qd_d.allFinite() && in.qdd_d.allFinite() && in.h_h.allFinite() &&
        in.h_hat.allFinite()) {
      held_ = in;
    } else {
      out.status = StepStatus::kRejectedNonFinite;
      ++rejected_;
    }
    const Vector qd_r = rate(q_r_, held_.q_d, held_.qd_d);  // (7.3)
    const Mat<double, 6, kDof> j = arm_.geometric_jacobian(q_r_);
    const Mat<double, 6, kDof> j_dot = arm_.geometric_jacobian_derivative(q_r_, qd_r);
    const Vector qdd_r = held_.qdd_d + config_.rate_gain * (held_.qd_d - qd_r) +
                         config_.admittance * j_dot.transpose() * (held_.h_h - held_.h_hat);
    out.q_r = q_r_;
    out.qd_r = qd_r;
    out.reference.pose = arm_.forward_kinematics(q_r_).stacked();
    out.reference.twist = j * qd_r;
    out.reference.accel = j * qdd_r + j_dot * qd_r;
    return out;
  }

  void reset(const Vector& q_r0) {
    q_r_ = q_r0;
    held_ = Input{};
    held_.q_d = q_r0;
    started_ = false;
  }

  std::uint32_t rejected() const { return rejected_; }
  const Config& config() const { return config_; }

 private:
  JointImpedance(A arm, Config c, const Vector& q_r0)
      : arm_(std::move(arm)), config_(std::move(c)) {
    reset(q_r0);
  }

  // (7.3) at q_r with the held wrenches.
  Vector rate(const Vector& q_r, const Vector& q_d, const Vector& qd_d) const {
    return qd_d + config_.rate_gain * (q_d - q_r) +
           config_.admittance * arm_.geometric_jacobian(q_r).transpose() *
               (held_.h_h - held_.h_hat);
  }

  void integrate(double dt) {
    const double wanted = std::ceil(dt / to_seconds(kMaxSubstep));
    const int n =
        wanted >= kMaxSubsteps ? kMaxSubsteps : (wanted >= 1.0 ? static_cast<int>(wanted) : 1);
    const double h = dt / static_cast<double>(n);
    for (int i = 0; i < n; ++i) {
      const double t0 = static_cast<double>(i) * h;
      const auto f = [this, t0](double t, const Vector& q) {
        const double tau = t0 + t;  // time since the held sample
        return Vector(
            rate(q, Vector(held_.q_d + tau * held_.qd_d), Vector(held_.qd_d + tau * held_.qdd_d)));
      };
      q_r_ = math::rk4_step(f, 0.0, q_r_, h);
    }
    held_.q_d += dt * held_.qd_d;  // the held desired trajectory keeps moving until replaced
    held_.qd_d += dt * held_.qdd_d;
  }

  A arm_;
  Config config_;
  Vector q_r_ = Vector::Zero();
  Input held_{};
  TimeNs last_ = 0;
  std::uint32_t rejected_ = 0;
  bool started_ = false;
};

}  // namespace antsm::control::smms

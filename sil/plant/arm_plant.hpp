// Simulated manipulator for the SIL: joint-space dynamics (3.25) of the "true" arm,
//   M(q) qdd + C(q, qd) qd + G(q) + tau_f + tau_stick + tau_d = tau + tau_ext + tau_stop,
// with the true model = nominal scaled by the configured uncertainty (model_uncertainty.hpp),
// friction (3.27), LuGre stick-slip (stiction.hpp), a held disturbance tau_d, external
// task-space forces and torques tau_ext = J_p^T (f_human - f_environment) + J_o^T t_ext with the
// environment (6.3) evaluated inside the integrator, an optional payload (a point mass held
// at the end effector, set_payload), joint limits as stiff one-sided spring-dampers, and the
// commanded torque clipped to the device limits. Fixed-step RK4 over [q; qd] under a
// zero-order-held command; the step is a scenario parameter. The LuGre bristle states z are
// held through each RK4 step and then advanced by their exact exponential relaxation at the
// step's mean velocity (operator splitting): the bristle ODE is far too stiff for RK4 at
// sliding speeds, the mechanical part is not.
#pragma once

#include "firmware/math/ldlt.hpp"
#include "firmware/math/rk4.hpp"
#include "firmware/model/arm_model.hpp"
#include "firmware/model/friction.hpp"
#include "firmware/model/joint_dynamics.hpp"
#include "firmware/model/model_uncertainty.hpp"
#include "sil/plant/environment.hpp"
#include "sil/plant/stiction.hpp"

#include <array>
#include <cmath>
#include <cstdint>

namespace antsm::sil {

enum class FrictionMapping : std::uint8_t {
  kNone,        // no (3.27) friction
  kJointSpace,  // tau_f = phi(qd), gamma in N m
  kThesis,      // tau_f = J^T J phi(qd), the thesis's task-space form of (3.27)
};

struct HardStopSpec {
  bool enabled = true;
  double stiffness = 50.0;  // N m / rad beyond the limit
  double damping = 1.0;     // N m s / rad, only while moving further into the stop
};

template <model::ArmModel A>
class ArmPlant {
 public:
  static constexpr int kDof = A::kDof;
  using JointVector = typename A::JointVector;
  using True = model::ScaledArm<A>;

  struct Config {
    A nominal{};
    model::DynamicsScale true_scale{};
    model::FrictionCoefficients friction{};
    FrictionMapping friction_mapping = FrictionMapping::kNone;
    std::array<StictionJoint, static_cast<std::size_t>(kDof)> stiction{};
    HardStopSpec hard_stops{};
    EnvironmentSpec environment{};
    double physics_step_s = 1e-4;
    JointVector q0 = JointVector::Zero();
    JointVector qd0 = JointVector::Zero();
  };

  explicit ArmPlant(const Config& c)
      : truth_(c.nominal, c.true_scale),
        friction_(c.friction),
        mapping_(c.friction_mapping),
        stops_(c.hard_stops),
        environment_(c.environment),
        h_(c.physics_step_s),
        limits_(c.nominal.limits()) {
    const auto m0 = truth_.inertia(c.q0);
    for (int k = 0; k < kDof; ++k) {
      lugre_[static_cast<std::size_t>(k)] =
          LuGre(c.stiction[static_cast<std::size_t>(k)], m0(k, k));
    }
    x_ << c.q0, c.qd0;
  }

  // Held inputs for the next advance(): a joint disturbance and a task-space force applied
  // to the end effector from outside (the human force on a master).
  void set_disturbance(const JointVector& tau_d) { disturbance_ = tau_d; }
  void set_external_force(const Vec3& f) { external_force_ = f; }
  // A task-space torque on the end effector from outside (a grasped object's load), acting
  // through the rotational rows of the geometric Jacobian, base axes.
  void set_external_torque(const Vec3& t) { external_torque_ = t; }
  // A point mass rigidly held at the end effector (a grasped object's share, kg) under the
  // gravity acceleration g (base axes, m/s^2): it adds m J_p^T J_p to M(q), m J_p^T J_p_dot qd
  // to the Coriolis term and -m J_p^T g to G(q), inside the integrator (an explicit, lagged
  // payload force would be unstable once the payload outweighs the arm's effective mass).
  void set_payload(double mass_kg, const Vec3& gravity_mps2) {
    payload_kg_ = std::isfinite(mass_kg) && mass_kg > 0.0 ? mass_kg : 0.0;
    payload_gravity_ = gravity_mps2;
  }
  // The force the payload exerts on the end effector at the state (q, qd, qdd), base axes:
  // m (g - p_ddot), what a wrist sensor between them reads.
  Vec3 payload_force(const JointVector& qdd) const {
    const JointVector qv = q();
    const Mat<double, 6, kDof> j = truth_.geometric_jacobian(qv);
    const Mat<double, 6, kDof> jd = truth_.geometric_jacobian_derivative(qv, qd());
    const Vec3 a = j.template topRows<3>() * qdd + jd.template topRows<3>() * qd();
    return payload_kg_ * (payload_gravity_ - a);
  }
  // The joint accelerations at the current state under the held inputs.
  JointVector acceleration() const { return rate(x_).template tail<kDof>(); }

  // Advances by duration_s (a whole number of physics steps) with the commanded torque held.
  // Returns false if the state became non-finite; the plant then stops where it was.
  bool advance(const JointVector& tau_command, double duration_s) {
    applied_ = tau_command.cwiseMax(-limits_.torque_max).cwiseMin(limits_.torque_max);
    if (!applied_.allFinite()) {
      applied_.setZero();
    }
    const auto steps = std::lround(duration_s / h_);
    for (long k = 0; k < steps && !diverged_; ++k) {
      const State next =
          math::rk4_step([this](double, const State& s) { return rate(s); }, t_, x_, h_);
      if (!next.allFinite()) {
        diverged_ = true;
        break;
      }
      for (int j = 0; j < kDof; ++j) {
        const LuGre& l = lugre_[static_cast<std::size_t>(j)];
        if (l.enabled()) {
          z_(j) = l.relax(z_(j), (next(j) - x_(j)) / h_, h_);
        }
      }
      x_ = next;
      t_ += h_;
    }
    return !diverged_;
  }

  // Adds a process-noise increment to the joint angles (the Brownian position noise of
  // §4.3.5, drawn by the caller once per control period).
  void perturb_position(const JointVector& dq) {
    if (dq.allFinite()) {
      x_.template head<kDof>() += dq;
    }
  }

  JointVector q() const { return x_.template head<kDof>(); }
  JointVector qd() const { return x_.template tail<kDof>(); }
  const JointVector& bristle_deflection() const { return z_; }
  const JointVector& applied_torque() const { return applied_; }
  const True& true_model() const { return truth_; }
  const model::JointLimits<kDof>& limits() const { return limits_; }
  const HardStopSpec& hard_stops() const { return stops_; }
  double time_s() const { return t_; }
  bool diverged() const { return diverged_; }

  // The environment force f_e of (6.3) at the current state (for logging and force sensing).
  Vec3 environment_force_now() const {
    const JointVector qv = q();
    const Vec3 x = truth_.forward_kinematics(qv).p;
    const Vec3 xd = truth_.geometric_jacobian(qv).template topRows<3>() * qd();
    return environment_force(environment_, x, xd);
  }

  // (3.27) friction torque of this plant at (q, qd).
  JointVector friction_at(const JointVector& q, const JointVector& qd) const {
    switch (mapping_) {
      case FrictionMapping::kJointSpace:
        return model::friction_torque<kDof>(friction_, qd);
      case FrictionMapping::kThesis: {
        const Mat<double, 3, kDof> jp = truth_.geometric_jacobian(q).template topRows<3>();
        return model::thesis_friction_torque<kDof>(friction_, jp, qd);
      }
      case FrictionMapping::kNone:
        break;
    }
    return JointVector::Zero();
  }

 private:
  using State = Vec<double, 2 * kDof>;

  JointVector hard_stop_torque(const JointVector& q, const JointVector& qd) const {
    JointVector tau = JointVector::Zero();
    if (!stops_.enabled) {
      return tau;
    }
    for (int k = 0; k < kDof; ++k) {
      if (q(k) > limits_.position_max(k)) {
        tau(k) = -stops_.stiffness * (q(k) - limits_.position_max(k)) -
                 (qd(k) > 0.0 ? stops_.damping * qd(k) : 0.0);
      } else if (q(k) < limits_.position_min(k)) {
        tau(k) = stops_.stiffness * (limits_.position_min(k) - q(k)) -
                 (qd(k) < 0.0 ? stops_.damping * qd(k) : 0.0);
      }
    }
    return tau;
  }

  JointVector with_payload(const JointVector& q, const JointVector& qd,
                           const JointVector& tau) const {
    const model::DynamicsTerms<kDof> d = truth_.dynamics(q, qd);
    const Mat<double, 3, kDof> jp = truth_.geometric_jacobian(q).template topRows<3>();
    const Vec3 jd_qd = truth_.geometric_jacobian_derivative(q, qd).template topRows<3>() * qd;
    const math::Ldlt<kDof> m(d.inertia + payload_kg_ * jp.transpose() * jp);
    if (!m.ok()) {
      return JointVector::Zero();
    }
    return m.solve(tau - d.coriolis_qd - d.gravity +
                   payload_kg_ * jp.transpose() * (payload_gravity_ - jd_qd));
  }

  State rate(const State& s) const {
    const JointVector q = s.template head<kDof>();
    const JointVector qd = s.template tail<kDof>();
    JointVector tau = applied_ - friction_at(q, qd) - disturbance_ + hard_stop_torque(q, qd);
    for (int k = 0; k < kDof; ++k) {
      const LuGre& l = lugre_[static_cast<std::size_t>(k)];
      if (l.enabled()) {
        tau(k) -= l.evaluate(z_(k), qd(k)).torque;
      }
    }
    if (environment_.enabled || external_force_.squaredNorm() > 0.0 ||
        external_torque_.squaredNorm() > 0.0) {
      const Mat<double, 6, kDof> j = truth_.geometric_jacobian(q);
      const Mat<double, 3, kDof> jp = j.template topRows<3>();
      const Vec3 x = truth_.forward_kinematics(q).p;
      tau += jp.transpose() * (external_force_ - environment_force(environment_, x, jp * qd)) +
             j.template bottomRows<3>().transpose() * external_torque_;
    }
    JointVector qdd;
    if (payload_kg_ > 0.0) {
      qdd = with_payload(q, qd, tau);
    } else {
      model::forward_dynamics(truth_, q, qd, tau, qdd);
    }
    State d;
    d << qd, qdd;
    return d;
  }

  True truth_;
  model::FrictionCoefficients friction_;
  FrictionMapping mapping_;
  HardStopSpec stops_;
  EnvironmentSpec environment_;
  double h_;
  model::JointLimits<kDof> limits_;
  std::array<LuGre, static_cast<std::size_t>(kDof)> lugre_{};
  State x_ = State::Zero();
  JointVector z_ = JointVector::Zero();
  JointVector applied_ = JointVector::Zero();
  JointVector disturbance_ = JointVector::Zero();
  Vec3 external_force_ = Vec3::Zero();
  Vec3 external_torque_ = Vec3::Zero();
  double payload_kg_ = 0.0;
  Vec3 payload_gravity_ = Vec3::Zero();
  double t_ = 0.0;
  bool diverged_ = false;
};

}  // namespace antsm::sil

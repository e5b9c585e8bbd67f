// Simulated manipulator for the SIL: joint-space dynamics (3.25) of the "true" arm
// (nominal model scaled by the configured uncertainty, model_uncertainty.hpp), friction
// (3.27), torque saturation at the device limits, integrated by fixed-step RK4 sub-steps
// under a zero-order-held torque.
#pragma once

#include "firmware/math/rk4.hpp"
#include "firmware/model/arm_model.hpp"
#include "firmware/model/friction.hpp"
#include "firmware/model/joint_dynamics.hpp"
#include "firmware/model/model_uncertainty.hpp"

#include <cmath>
#include <cstdint>

namespace antsm::sil {

enum class FrictionMapping : std::uint8_t {
  kNone,        // frictionless
  kJointSpace,  // tau_f = phi(qd), gamma in N m
  kThesis,      // tau_f = J^T J phi(qd), the thesis's task-space form of (3.27)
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
    double physics_step_s = 1e-4;
    JointVector q0 = JointVector::Zero();
    JointVector qd0 = JointVector::Zero();
  };

  explicit ArmPlant(const Config& c)
      : truth_(c.nominal, c.true_scale),
        friction_(c.friction),
        mapping_(c.friction_mapping),
        h_(c.physics_step_s),
        limits_(c.nominal.limits()) {
    x_ << c.q0, c.qd0;
  }

  // Advances by duration_s (a whole number of physics steps) with the commanded torque held.
  // Returns false if the state became non-finite (the plant then stops moving).
  bool advance(const JointVector& tau_command, double duration_s) {
    applied_ = tau_command.cwiseMax(-limits_.torque_max).cwiseMin(limits_.torque_max);
    const auto steps = static_cast<long>(std::lround(duration_s / h_));
    for (long k = 0; k < steps; ++k) {
      x_ = math::rk4_step([this](double, const State& s) { return rate(s); }, t_, x_, h_);
      t_ += h_;
    }
    if (!x_.allFinite()) {
      diverged_ = true;
      return false;
    }
    return true;
  }

  JointVector q() const { return x_.template head<kDof>(); }
  JointVector qd() const { return x_.template tail<kDof>(); }
  const JointVector& applied_torque() const { return applied_; }
  const True& true_model() const { return truth_; }
  double time_s() const { return t_; }
  bool diverged() const { return diverged_; }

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

  State rate(const State& s) const {
    const JointVector q = s.template head<kDof>();
    const JointVector qd = s.template tail<kDof>();
    JointVector qdd;
    model::forward_dynamics(truth_, q, qd, JointVector(applied_ - friction_at(q, qd)), qdd);
    State d;
    d << qd, qdd;
    return d;
  }

  True truth_;
  model::FrictionCoefficients friction_;
  FrictionMapping mapping_;
  double h_;
  model::JointLimits<kDof> limits_;
  State x_ = State::Zero();
  JointVector applied_ = JointVector::Zero();
  double t_ = 0.0;
  bool diverged_ = false;
};

}  // namespace antsm::sil

// Nominal-plus-uncertainty split of the dynamics (3.28)-(3.29).
//
// The thesis states uncertainty as a fraction f of the true value: "Delta M = 1/2 M"
// (§5.4.1), "20% uncertainty" (§7.3). With Delta = f * true the nominal model a controller
// knows is (1 - f) * true, so a plant built from nominal parameters scales each matrix by
// 1 / (1 - f). ScaledArm applies such per-matrix factors to any ArmModel; kinematics are
// untouched (lengths are measured, masses and inertias are estimated).
#pragma once

#include "firmware/model/arm_model.hpp"

#include <optional>

namespace antsm::model {

struct DynamicsScale {
  double inertia = 1.0;
  double coriolis = 1.0;
  double gravity = 1.0;
};

// Scale of the true model relative to the nominal one for uncertainty fractions in [0, 1).
inline std::optional<DynamicsScale> true_scale_from_fractions(double f_inertia, double f_coriolis,
                                                              double f_gravity) {
  const auto ok = [](double f) { return f >= 0.0 && f < 1.0; };
  if (!ok(f_inertia) || !ok(f_coriolis) || !ok(f_gravity)) {
    return std::nullopt;
  }
  return DynamicsScale{1.0 / (1.0 - f_inertia), 1.0 / (1.0 - f_coriolis), 1.0 / (1.0 - f_gravity)};
}

template <ArmModel A>
class ScaledArm {
 public:
  static constexpr int kDof = A::kDof;
  using JointVector = typename A::JointVector;
  using JointMatrix = typename A::JointMatrix;
  using Jacobian = Mat<double, 6, kDof>;

  ScaledArm(const A& base, const DynamicsScale& scale) : base_(base), scale_(scale) {}

  const A& base() const { return base_; }
  const DynamicsScale& scale() const { return scale_; }

  DhTable<kDof> dh_table() const { return base_.dh_table(); }
  Pose forward_kinematics(const JointVector& q) const { return base_.forward_kinematics(q); }
  Jacobian geometric_jacobian(const JointVector& q) const { return base_.geometric_jacobian(q); }
  Jacobian geometric_jacobian_derivative(const JointVector& q, const JointVector& qd) const {
    return base_.geometric_jacobian_derivative(q, qd);
  }
  JointMatrix inertia(const JointVector& q) const { return scale_.inertia * base_.inertia(q); }
  JointMatrix coriolis(const JointVector& q, const JointVector& qd) const {
    return scale_.coriolis * base_.coriolis(q, qd);
  }
  JointVector gravity(const JointVector& q) const { return scale_.gravity * base_.gravity(q); }
  DynamicsTerms<kDof> dynamics(const JointVector& q, const JointVector& qd) const {
    DynamicsTerms<kDof> t = base_.dynamics(q, qd);
    t.inertia *= scale_.inertia;
    t.coriolis_qd *= scale_.coriolis;
    t.gravity *= scale_.gravity;
    return t;
  }
  double potential_energy(const JointVector& q) const {
    return scale_.gravity * base_.potential_energy(q);
  }
  JointLimits<kDof> limits() const { return base_.limits(); }

 private:
  A base_;
  DynamicsScale scale_;
};

// Phi_i of (3.29): 1 + ||x||_1 + ||x_dot||_1^2, the regressor of the bound ||rho|| <= Theta Phi.
template <int K>
double uncertainty_regressor(const Vec<double, K>& x, const Vec<double, K>& x_dot) {
  const double v = x_dot.template lpNorm<1>();
  return 1.0 + x.template lpNorm<1>() + v * v;
}

}  // namespace antsm::model

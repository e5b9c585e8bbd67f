// Joint-space Euler-Lagrange dynamics (3.25):
//   M(q) qdd + C(q, qd) qd + G(q) + tau_n = tau - tau_e,
// with the net applied torque tau_net = tau - tau_e - tau_n passed in by the caller.
#pragma once

#include "firmware/model/arm_model.hpp"

#include "firmware/math/ldlt.hpp"

namespace antsm::model {

// qdd = M^-1 (tau_net - C qd - G), M symmetric positive definite (LDL^T). A model whose
// M is not positive definite at q (corrupt parameters) yields a zero acceleration and false.
template <ArmModel A>
bool forward_dynamics(const A& arm, const typename A::JointVector& q,
                      const typename A::JointVector& qd, const typename A::JointVector& tau_net,
                      typename A::JointVector& qdd) {
  const DynamicsTerms<A::kDof> d = arm.dynamics(q, qd);
  const math::Ldlt<A::kDof> ldlt(d.inertia);
  if (!ldlt.ok()) {
    qdd.setZero();
    return false;
  }
  qdd = ldlt.solve(tau_net - d.coriolis_qd - d.gravity);
  return true;
}

// Convenience form for callers that have already validated the model.
template <ArmModel A>
typename A::JointVector forward_dynamics(const A& arm, const typename A::JointVector& q,
                                         const typename A::JointVector& qd,
                                         const typename A::JointVector& tau_net) {
  typename A::JointVector qdd;
  forward_dynamics(arm, q, qd, tau_net, qdd);
  return qdd;
}

// tau = M qdd + C qd + G.
template <ArmModel A>
typename A::JointVector inverse_dynamics(const A& arm, const typename A::JointVector& q,
                                         const typename A::JointVector& qd,
                                         const typename A::JointVector& qdd) {
  const DynamicsTerms<A::kDof> d = arm.dynamics(q, qd);
  return d.inertia * qdd + d.coriolis_qd + d.gravity;
}

template <ArmModel A>
double kinetic_energy(const A& arm, const typename A::JointVector& q,
                      const typename A::JointVector& qd) {
  return 0.5 * qd.dot(arm.inertia(q) * qd);
}

template <ArmModel A>
double mechanical_energy(const A& arm, const typename A::JointVector& q,
                         const typename A::JointVector& qd) {
  return kinetic_energy(arm, q, qd) + arm.potential_energy(q);
}

}  // namespace antsm::model

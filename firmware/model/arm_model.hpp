// What a manipulator model provides, as a C++20 concept, so controllers and the plant take
// the model as a template parameter (no virtual call on the 1 kHz path).
#pragma once

#include "firmware/math/types.hpp"
#include "firmware/model/dh.hpp"
#include "firmware/model/pose.hpp"

#include <concepts>

namespace antsm::model {

// Mechanical limits of one arm (Table 3.4 for the Omni). Unlimited entries are +inf.
template <int N>
struct JointLimits {
  Vec<double, N> position_min;
  Vec<double, N> position_max;
  Vec<double, N> torque_max;       // |tau_k| <= torque_max(k)
  Vec<double, N> static_friction;  // breakaway torque; 0 where the thesis gives none
};

// M(q), C(q, qd) qd and G(q) of (3.25) evaluated together, sharing the trigonometry: what a
// forward-dynamics step or a model-based control law needs once per evaluation.
template <int N>
struct DynamicsTerms {
  Mat<double, N, N> inertia;
  Vec<double, N> coriolis_qd;  // C(q, qd) qd
  Vec<double, N> gravity;
};

template <typename A>
concept ArmModel = requires(const A& arm, const typename A::JointVector& q) {
  { A::kDof } -> std::convertible_to<int>;
  { arm.dh_table() } -> std::convertible_to<DhTable<A::kDof>>;
  { arm.forward_kinematics(q) } -> std::convertible_to<Pose>;
  { arm.geometric_jacobian(q) } -> std::convertible_to<Mat<double, 6, A::kDof>>;
  { arm.geometric_jacobian_derivative(q, q) } -> std::convertible_to<Mat<double, 6, A::kDof>>;
  { arm.inertia(q) } -> std::convertible_to<typename A::JointMatrix>;
  { arm.coriolis(q, q) } -> std::convertible_to<typename A::JointMatrix>;
  { arm.gravity(q) } -> std::convertible_to<typename A::JointVector>;
  { arm.dynamics(q, q) } -> std::convertible_to<DynamicsTerms<A::kDof>>;
  { arm.potential_energy(q) } -> std::convertible_to<double>;
  { arm.limits() } -> std::convertible_to<JointLimits<A::kDof>>;
};

// A model whose dynamics() comes in two halves: position_terms(q, t) fills t with everything
// that depends on q alone (M(q), G(q), the coefficients of C(q, .)), and coriolis_qd(t, qd)
// = C(q, qd) qd. dynamics(q, qd) is {t.inertia, coriolis_qd(t, qd), t.gravity} to the bit, so
// a caller that evaluates many velocities at one position (the sigma points of the joint
// estimator) may compute the first half once.
template <typename A>
concept SplitDynamics = ArmModel<A> &&
    requires(const A& arm, const typename A::JointVector& q, typename A::PositionTerms& t) {
  arm.position_terms(q, t);
  { t.inertia } -> std::convertible_to<typename A::JointMatrix>;
  { t.gravity } -> std::convertible_to<typename A::JointVector>;
  { arm.coriolis_qd(t, q) } -> std::convertible_to<typename A::JointVector>;
};

}  // namespace antsm::model

// Friction model (3.27): Coulomb, static, viscous and Stribeck effects as a function of the
// joint velocity, element-wise per joint:
//   phi(qd) = gamma1 [tanh(gamma2 qd) - tanh(gamma3 qd)] + gamma4 tanh(gamma5 qd) + gamma6 qd.
//
// The thesis applies it in task space as f_f = J phi(qd) (3.27), i.e. a joint torque
// tau_f = J^T f_f = J^T J phi(qd) on the arm (J the translational Jacobian). That is the form
// its simulations use (with gamma = (3, 6, 1, 2, 4, 1) on arms whose torque limit is 0.3 N m,
// only the J^T J weighting keeps it plausible), so thesis_friction_torque() reproduces it;
// friction_torque() is the plain joint-space reading with gamma in N m.
#pragma once

#include "firmware/math/tanh.hpp"
#include "firmware/math/types.hpp"

#include <cmath>

namespace antsm::model {

struct FrictionCoefficients {
  double gamma1 = 0.0;
  double gamma2 = 0.0;
  double gamma3 = 0.0;
  double gamma4 = 0.0;
  double gamma5 = 0.0;
  double gamma6 = 0.0;
};

// §5.4.1, §6.3: gamma = (3, 6, 1, 2, 4, 1).
inline constexpr FrictionCoefficients kThesisFriction{3.0, 6.0, 1.0, 2.0, 4.0, 1.0};

// tanh to an absolute 3e-16 (math/tanh.hpp): the torque is exact to rounding.
// Terms with a zero weight are skipped (no tanh evaluated).
inline double friction_torque(const FrictionCoefficients& c, double qd) {
  using math::tanh_abs_accurate;
  double tau = c.gamma6 * qd;
  if (c.gamma1 != 0.0) {
    tau += c.gamma1 * (tanh_abs_accurate(c.gamma2 * qd) - tanh_abs_accurate(c.gamma3 * qd));
  }
  if (c.gamma4 != 0.0) {
    tau += c.gamma4 * tanh_abs_accurate(c.gamma5 * qd);
  }
  return tau;
}

// phi(qd) element-wise: the joint-space reading.
template <int N>
Vec<double, N> friction_torque(const FrictionCoefficients& c, const Vec<double, N>& qd) {
  return qd.unaryExpr([&c](double v) { return friction_torque(c, v); });
}

// The thesis's task-space form seen at the joints: tau_f = J^T (J phi(qd)).
template <int N>
Vec<double, N> thesis_friction_torque(const FrictionCoefficients& c,
                                      const Mat<double, 3, N>& translational_jacobian,
                                      const Vec<double, N>& qd) {
  return translational_jacobian.transpose() * (translational_jacobian * friction_torque<N>(c, qd));
}

}  // namespace antsm::model

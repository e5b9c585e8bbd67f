// Task-space dynamics from the joint-space model by Property 3.8 [86]:
//   M_x = J^-T M J^-1,  C_x = J^-T C J^-1 - J^-T M J^-1 J_dot J^-1,  g_x = J^-T G,
// with J^-1 the pseudo-inverse J+ where J is not square (the 2-link arm in 3-D, the 7-row
// analytic Jacobian of the quaternion pose). Near a singularity J+ is damped (see
// pseudo_inverse.hpp) and the result says so: a controller must not trust it blindly.
#pragma once

#include "firmware/math/pseudo_inverse.hpp"
#include "firmware/math/types.hpp"

namespace antsm::model {

// Default singularity floor on sigma_min(J), in the Jacobian's units (m/rad for J_p).
inline constexpr double kDefaultSigmaFloor = 1e-3;

template <int K, int N>
struct TaskSpaceDynamics {
  Mat<double, K, K> inertia;
  Mat<double, K, K> coriolis;
  Vec<double, K> gravity;
  Mat<double, N, K> jacobian_pinv;  // J+
  double sigma_min = 0.0;
  bool singular = false;
};

template <int K, int N>
TaskSpaceDynamics<K, N> task_space_dynamics(const Mat<double, N, N>& m, const Mat<double, N, N>& c,
                                            const Vec<double, N>& g, const Mat<double, K, N>& j,
                                            const Mat<double, K, N>& j_dot,
                                            double sigma_floor = kDefaultSigmaFloor) {
  const auto pinv = math::pseudo_inverse<K, N>(j, sigma_floor);
  const Mat<double, N, K>& jp = pinv.inverse;
  TaskSpaceDynamics<K, N> out;
  out.inertia = jp.transpose() * m * jp;
  out.coriolis = jp.transpose() * c * jp - out.inertia * j_dot * jp;
  out.gravity = jp.transpose() * g;
  out.jacobian_pinv = jp;
  out.sigma_min = pinv.sigma_min;
  out.singular = pinv.singular;
  return out;
}

// A joint torque seen as a task-space force, f = J^-T tau, consistent with g = J^-T G above
// and with tau = J^T u (3.15). (Property 3.7 prints f = J tau, which is dimensionally the map
// for velocities, not forces.)
template <int K, int N>
Vec<double, K> task_space_force(const Mat<double, N, K>& jacobian_pinv, const Vec<double, N>& tau) {
  return jacobian_pinv.transpose() * tau;
}

}  // namespace antsm::model

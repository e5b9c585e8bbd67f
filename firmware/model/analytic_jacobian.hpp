// Analytical Jacobian for the quaternion pose x = [p; xi] (3.10)-(3.14):
//   J_o(q) = E J_o^a(q), E = 2 H(xi), E^-1 = 1/2 H^T(xi)  =>  J_o^a = 1/2 H^T(xi) J_o,
// so x_dot = J_a q_dot with J_a = [J_p ; 1/2 H^T(xi) J_o] in R^{7 x m}.
#pragma once

#include "firmware/math/quaternion.hpp"
#include "firmware/math/types.hpp"

namespace antsm::model {

template <int N>
Mat<double, 7, N> analytic_jacobian(const Mat<double, 6, N>& geometric, const Quatd& xi) {
  Mat<double, 7, N> ja;
  ja.template topRows<3>() = geometric.template topRows<3>();
  ja.template bottomRows<4>() =
      0.5 * math::h_matrix<double>(xi).transpose() * geometric.template bottomRows<3>();
  return ja;
}

// Time derivative of the analytic Jacobian, from J, J_dot and the quaternion rate:
//   d/dt [1/2 H^T J_o] = 1/2 (H_dot^T J_o + H^T J_o_dot), with H linear in xi.
template <int N>
Mat<double, 7, N> analytic_jacobian_derivative(const Mat<double, 6, N>& geometric,
                                               const Mat<double, 6, N>& geometric_dot,
                                               const Quatd& xi, const Quatd& xi_dot) {
  Mat<double, 7, N> d;
  d.template topRows<3>() = geometric_dot.template topRows<3>();
  d.template bottomRows<4>() =
      0.5 * (math::h_matrix<double>(xi_dot).transpose() * geometric.template bottomRows<3>() +
             math::h_matrix<double>(xi).transpose() * geometric_dot.template bottomRows<3>());
  return d;
}

}  // namespace antsm::model
